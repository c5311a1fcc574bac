"""Correctly rounded libm for the study's portable numbers: arrays for the paper, scalars for Blender.

The paper's Poly3 (Fig. 10) calls the C library's pow, atan2, cos and sin.
NumPy evaluates these with code chosen by the CPU at run time (with AVX-512,
its own vectorised routines; without, others), which differ in the last bit
from machine to machine, and the analytic method's counts follow those bits.
The study's portable results therefore evaluate them *correctly rounded*:
the double nearest the exact value, which is one number on every machine.
This is also the cleanest reading of "the paper's C++ on an exact libm".

Ziv's strategy, as correctly rounded libraries (CRlibm, CORE-MATH) use it:

1. evaluate in ``np.longdouble`` (x87 80-bit on x86-64 Linux, binary128 on
   aarch64 Linux: the C library's ``atan2l``, ``cosl``, ``sinl``, ``powl``,
   not NumPy's SIMD code) and round to double;
2. that rounding is the correct one whenever the long double value lies
   farther from the nearest rounding boundary (the midpoint between two
   doubles) than its error.  We take the error as 16 ulps of the long double
   (``LONG_DOUBLE_ULPS``): glibc documents at most a few for these functions
   on x86-64 and aarch64, so the margin is wide;
3. every other element (about 1 in 100: near a midpoint, subnormal, not
   finite, or all of them where ``long double`` is no wider than double) is
   evaluated with MPFR (``gmpy2``, 53 bits, IEEE exponent range and
   subnormals), which is correctly rounded by construction.

:data:`BACKEND` is the NumPy backend with these four functions, for the paper
mirror's kernels (``paper.poly3.kernel(BACKEND, ...)``); everything else in
those kernels is IEEE arithmetic and square roots, the same bits everywhere.

:data:`SCALAR_LIBM` is the scalar counterpart for the ports, which call C's
libm one double at a time (Blender's ``solve_cubic``: sqrt, exp, log, acos,
cos): each call goes straight to MPFR, since a Python float per call gains
nothing from the long double screen above.
"""
from __future__ import annotations

import types

import gmpy2
import numpy as np

from ..backend import NumpyBackend

__all__ = ["LONG_DOUBLE_ULPS", "arctan2", "cos", "sin", "power", "BACKEND", "fallback_share",
           "SCALAR_LIBM"]

#: The long double evaluation's assumed error, in its own ulps (see step 2).
LONG_DOUBLE_ULPS = 16

_WIDE = np.longdouble
_WIDE_EPS = float(np.finfo(_WIDE).eps)
_USEFUL = np.finfo(_WIDE).nmant > np.finfo(np.float64).nmant
_CONTEXT = gmpy2.ieee(64)
_TINY = np.finfo(np.float64).smallest_normal

#: Elements evaluated / sent to MPFR since import, per function (for the cost report).
_COUNTS = {"arctan2": [0, 0], "cos": [0, 0], "sin": [0, 0], "power": [0, 0]}


def _evaluate(name, wide_function, mpfr_function, *args, exact=None):
    """``exact(*flat_args)``: a mask of elements whose long double value is exact (and a double)."""
    args = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in args))
    shape = args[0].shape
    flat = [a.reshape(-1) for a in args]
    with np.errstate(all="ignore"):
        if _USEFUL:
            wide = wide_function(*(a.astype(_WIDE) for a in flat))
            out = wide.astype(np.float64)
            # Half the gap to the nearer neighbour (the smaller one at a power of two).
            up, down = np.nextafter(out, np.inf), np.nextafter(out, -np.inf)
            half = 0.5 * np.minimum(up - out, out - down)
            miss = np.abs(wide - out.astype(_WIDE))           # exact: the two are close
            err = LONG_DOUBLE_ULPS * _WIDE_EPS * np.abs(wide)
            decided = (miss + err < half) & np.isfinite(out) & (np.abs(out) >= _TINY)
            decided |= (wide == 0) & np.all([a == 0 for a in flat], axis=0)   # exact zeros
            if exact is not None:
                decided |= exact(*flat)
        else:
            out = np.empty(flat[0].shape)
            decided = np.zeros(out.shape, dtype=bool)
    todo = np.flatnonzero(~decided)
    if todo.size:
        with gmpy2.context(_CONTEXT):
            values = zip(*(a[todo].tolist() for a in flat))
            out[todo] = [float(mpfr_function(*v)) for v in values]
    _COUNTS[name][0] += out.size
    _COUNTS[name][1] += todo.size
    return out.reshape(shape)


def _mpfr_power(x, y):
    return gmpy2.mpfr(x) ** gmpy2.mpfr(y)


def arctan2(y, x):
    """The correctly rounded atan2(y, x), elementwise."""
    # atan2(+-0, x > 0) is +-0 exactly (Poly3 asks it whenever b0 >= 0).
    return _evaluate("arctan2", np.arctan2, gmpy2.atan2, y, x, exact=lambda y, x: (y == 0) & (x > 0))


def cos(x):
    """The correctly rounded cos(x), elementwise."""
    return _evaluate("cos", np.cos, gmpy2.cos, x)


def sin(x):
    """The correctly rounded sin(x), elementwise."""
    return _evaluate("sin", np.sin, gmpy2.sin, x)


def power(x, y):
    """The correctly rounded x ** y, elementwise (C99 pow's special cases, as MPFR's)."""
    return _evaluate("power", np.power, _mpfr_power, x, y)


def fallback_share():
    """{function: (elements evaluated, share sent to MPFR)} since import."""
    return {k: (n, (m / n if n else 0.0)) for k, (n, m) in _COUNTS.items()}


class _Namespace(types.SimpleNamespace):
    """NumPy, with the four functions above in place of its own."""

    def __getattr__(self, name):
        return getattr(np, name)


class CorrectlyRoundedBackend(NumpyBackend):
    """The NumPy backend whose ``xp`` evaluates arctan2, cos, sin and power correctly rounded."""

    name = "numpy, correctly rounded libm"
    xp = _Namespace(arctan2=arctan2, cos=cos, sin=sin, power=power)


BACKEND = CorrectlyRoundedBackend()


def _scalar(name):
    """The correctly rounded scalar ``name`` (a gmpy2 function): one double in, one out."""
    function = getattr(gmpy2, name)

    def evaluate(v):
        # gmpy2.context (not the deprecated local_context): evaluate in IEEE double, then restore.
        with gmpy2.context(_CONTEXT):
            return float(function(gmpy2.mpfr(float(v))))

    evaluate.__name__ = name
    evaluate.__doc__ = f"The double nearest the exact {name}(v) (MPFR); NaN outside the domain."
    return evaluate


#: ``sqrt``, ``exp``, ``log``, ``acos``, ``cos`` on one double, correctly rounded (MPFR in
#: IEEE double: 53 bits, the double exponent range, subnormals), the same results on every
#: machine; the ``libm`` of :mod:`pchip.study.ports.blender`.  Outside a domain they return
#: NaN (log(0) = -inf) and on overflow inf, as C does, where :mod:`math` would raise.
SCALAR_LIBM = types.SimpleNamespace(**{name: _scalar(name) for name in ("sqrt", "exp", "log", "acos", "cos")})
