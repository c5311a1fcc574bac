"""Array backends for the solver: the few primitives that differ between NumPy
arrays, Python floats and JAX (the JAX one lives in :mod:`pchip.jax`).

The solver (:mod:`pchip.solver`) is written once against a backend object
``be``: ``+ - * /`` and comparisons on the values themselves, everything else
through ``be``.  Each backend performs the same IEEE operations in the same
order, so NumPy arrays and Python floats give the same bits:

* :data:`NUMPY` -- NumPy arrays of one shape (IEEE subnormals, no fused
  multiply-add).
* :data:`SCALAR` -- Python floats, one inversion at a time: the paper's use
  (one inversion per frame), where NumPy's per-call overhead on one-element
  arrays would cost more than the arithmetic.  ``where`` is a conditional
  expression, so both branches are still evaluated, as in an array.
* :data:`NUMPY32` -- NumPy float32 arrays: the float32 kernel of
  :mod:`pchip._jax32` (the code GPUs and TPUs run) on the CPU without JAX,
  every operation a float32 one.  It runs that kernel's functions
  (``inversions.*_encoded_direct``) as they are, so the tests can hold the
  kernel's rule to the exact root where JAX is not running (``make mutation``).

A backend also says how undecided elements reach the exact fallback
(:meth:`host_fix`): NumPy and Python call it directly, JAX through
``jax.pure_callback`` (see :mod:`pchip.jax`).
"""
from __future__ import annotations

import math
import operator

import numpy as np

from .. import doubleword
from ..formats import FLOAT32, FLOAT64

__all__ = ["NumpyBackend", "ScalarBackend", "NumpyFloat32Backend", "NUMPY", "SCALAR", "NUMPY32"]


class _IEEEScaling:
    """Exact power-of-two scalings, for backends with IEEE subnormals (NumPy, Python)."""

    def rescale(self, x1, x2, *others):
        """Data above 2^1000 times 2^-64, below 2^-960 times 2^128 (exact), else as is.

        Returns the scaled (x1, x2, *others) and the mask of the scaled-down
        elements (where a tiny value may have lost bits).
        """
        big = self.maximum(self.abs(x1), self.abs(x2))
        down = big > 2.0 ** 1000
        factor = self.where(down, 2.0 ** -64, self.where(big < 2.0 ** -960, 2.0 ** 128, 1.0))
        return tuple(v * factor for v in (x1, x2) + others), down

    def normalise(self, x1, x2, *others):
        """Times 2^-e so that max(|x1|, |x2|) is in [1/2, 1), then oriented (x2 >= x1)."""
        big = self.maximum(self.abs(x1), self.abs(x2))
        _, e = self.frexp(self.where(self.isfinite(big), big, 1.0))
        scaled = tuple(self.ldexp(v, -e) for v in (x1, x2) + others)
        sign = self.where(scaled[1] < scaled[0], -1.0, 1.0)
        return tuple(sign * v for v in scaled)


class NumpyBackend(_IEEEScaling):
    """NumPy arrays (float64) of one common shape."""

    name = "numpy"
    fmt = FLOAT64
    xp = np
    where = staticmethod(np.where)
    clip = staticmethod(np.clip)
    abs = staticmethod(np.abs)
    sqrt = staticmethod(np.sqrt)
    maximum = staticmethod(np.maximum)
    minimum = staticmethod(np.minimum)
    isfinite = staticmethod(np.isfinite)
    isnan = staticmethod(np.isnan)
    isinf = staticmethod(np.isinf)
    nextafter = staticmethod(np.nextafter)
    logical_not = staticmethod(np.logical_not)
    log = staticmethod(np.log)

    @staticmethod
    def searchsorted(sorted_keys, v):
        return np.searchsorted(sorted_keys, v, side="left")

    @staticmethod
    def opaque(v):
        """``v`` hidden from a compiler's constant folding (only XLA needs it)."""
        return v

    split = staticmethod(doubleword.split)
    two_prod = staticmethod(doubleword.two_prod)

    @staticmethod
    def divide(a, b):
        return a / b

    @staticmethod
    def reciprocal(v):
        return 1.0 / v

    reciprocal_fused = reciprocal

    @staticmethod
    def frexp(v):
        """(m, e) with v = m 2^e, 1/2 <= |m| < 1 (0, inf and NaN: e = 0)."""
        m, e = np.frexp(v)
        return m, e.astype(np.int64)

    @staticmethod
    def ldexp(v, k):
        """v 2^k rounded once (to a subnormal or to inf where it must)."""
        return np.ldexp(v, k)

    @staticmethod
    def exponent_where(c, a, b):
        return np.where(c, a, b)


    @staticmethod
    def less(a, b):
        """a < b, exact for subnormals (in JAX too, where XLA flushes them)."""
        return a < b

    @staticmethod
    def less_equal(a, b):
        return a <= b

    @staticmethod
    def equal(a, b):
        return a == b

    @staticmethod
    def some(mask):
        """Whether any element is set: lets NumPy and Python skip a rare branch."""
        return bool(np.any(mask))

    @staticmethod
    def every(mask):
        """Whether all elements are set: lets NumPy and Python skip the solve."""
        return bool(np.all(mask))

    @staticmethod
    def host_fix(encoded, fix, args):
        """Settle the undecided inversions: ``encoded`` holds t where it is
        decided and -1 - t (t the candidate) where not; those elements are
        replaced by ``fix(*args, t)`` (see :func:`pchip.solver.inverse_on`)."""
        idx = np.flatnonzero(encoded < 0)
        if idx.size == 0:
            return encoded
        t = np.array(encoded, dtype=np.float64)
        flat = t.reshape(-1)
        flat[idx] = fix(*(np.broadcast_to(a, t.shape).reshape(-1)[idx] for a in args), -1.0 - flat[idx])
        return t


def _scalar_where(c, a, b):
    return a if c else b


def _scalar_clip(v, lo, hi):
    # NaN passes through, as in np.clip.
    return lo if v < lo else (hi if v > hi else v)


def _scalar_maximum(a, b):
    # NaN propagates from either side, as in np.maximum.
    return b if (a < b or b != b) else a


def _scalar_minimum(a, b):
    return b if (a > b or b != b) else a


def _scalar_divide(a, b):
    try:
        return a / b
    except ZeroDivisionError:
        if a != a or a == 0.0:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _scalar_sqrt(v):
    return math.sqrt(v) if v >= 0 else math.nan        # NaN below 0 (and for NaN), as np.sqrt


def _scalar_ldexp(v, k):
    try:
        return math.ldexp(v, k)
    except OverflowError:
        return math.copysign(math.inf, v)


class ScalarBackend(_IEEEScaling):
    """Python floats: one inversion per call, the same operations as NumPy's."""

    name = "scalar"
    fmt = FLOAT64
    where = staticmethod(_scalar_where)
    clip = staticmethod(_scalar_clip)
    abs = staticmethod(abs)
    sqrt = staticmethod(_scalar_sqrt)
    maximum = staticmethod(_scalar_maximum)
    minimum = staticmethod(_scalar_minimum)
    isfinite = staticmethod(math.isfinite)
    isnan = staticmethod(math.isnan)
    isinf = staticmethod(math.isinf)
    nextafter = staticmethod(math.nextafter)
    divide = staticmethod(_scalar_divide)
    frexp = staticmethod(math.frexp)
    ldexp = staticmethod(_scalar_ldexp)
    exponent_where = staticmethod(_scalar_where)
    logical_not = staticmethod(operator.not_)
    less = staticmethod(operator.lt)
    less_equal = staticmethod(operator.le)
    equal = staticmethod(operator.eq)
    opaque = staticmethod(NumpyBackend.opaque)
    split = staticmethod(doubleword.split)
    two_prod = staticmethod(doubleword.two_prod)
    searchsorted = staticmethod(NumpyBackend.searchsorted)

    @staticmethod
    def log(v):
        return math.log(v) if v > 0 else (-math.inf if v == 0 else math.nan)

    @staticmethod
    def reciprocal(v):
        return _scalar_divide(1.0, v)

    # The scalings' common cases, short-cut (v * 1.0 and ldexp(v, 0) are v).
    def rescale(self, x1, x2, *others):
        big = _scalar_maximum(abs(x1), abs(x2))
        if 2.0 ** -960 <= big <= 2.0 ** 1000:
            return (x1, x2) + others, False
        return _IEEEScaling.rescale(self, x1, x2, *others)

    def normalise(self, x1, x2, *others):
        big = _scalar_maximum(abs(x1), abs(x2))
        if not math.isfinite(big):
            big = 1.0
        e = math.frexp(big)[1]
        values = (x1, x2) + others
        if e:
            values = tuple(_scalar_ldexp(v, -e) for v in values)
        if values[1] < values[0]:
            return tuple(-v for v in values)
        return values

    reciprocal_fused = reciprocal


    some = staticmethod(bool)
    every = staticmethod(bool)

    @staticmethod
    def host_fix(encoded, fix, args):
        if not encoded < 0:
            return encoded
        return float(fix(*(np.array([a]) for a in args), np.array([-1.0 - encoded]))[0])


def _f32(v):
    return np.float32(v) if isinstance(v, float) else v


class NumpyFloat32Backend(NumpyBackend):
    """NumPy float32 arrays: the float32 JAX backend's contract with IEEE subnormals and no fusion.

    What differs from :class:`pchip._core.backends.jax.JaxFloat32Backend`: quotients and
    reciprocals are NumPy's correctly rounded ones (the contract allows an ulp or two; XLA's
    fusible reciprocal is its own), comparisons read the values (no flush to move them), and
    ``normalise`` scales by frexp/ldexp, keeping a subnormal where XLA would flush it to 0 (the
    float32 certificate's absolute bound covers the flush, so keeping more is within it).  So
    ``accurate`` decides the same correctly rounded float32 wherever both decide, and ``fast``
    may differ from JAX's by the candidate's ulp or two.
    """

    name = "numpy-float32"
    fmt = FLOAT32

    @staticmethod
    def where(c, a, b):
        """np.where, with Python numbers as float32 constants (two Python floats would make float64)."""
        return np.where(c, _f32(a), _f32(b))

    @staticmethod
    def split(a):
        """a = hi + lo, hi the leading 12 bits of a's significand (masked), lo the other 12 (exact)."""
        a = np.asarray(a, dtype=np.float32)
        hi = (a.view(np.int32) & np.int32(~0xFFF)).view(np.float32)
        return hi, a - hi

    def two_prod(self, a, b, b_split=None):
        """Dekker's product on the masked halves (NumPy contracts nothing into a multiply-add)."""
        return doubleword.two_prod_of(self, a * b, a, b, b_split)

    @staticmethod
    def reciprocal(v):
        return np.float32(1.0) / v

    reciprocal_fused = reciprocal

    @staticmethod
    def frexp(v):
        m, e = np.frexp(np.asarray(v, dtype=np.float32))
        return m, e.astype(np.int32)

    @staticmethod
    def ldexp(v, k):
        return np.ldexp(np.asarray(v, dtype=np.float32), np.asarray(k, dtype=np.int32))


NUMPY = NumpyBackend()
SCALAR = ScalarBackend()
NUMPY32 = NumpyFloat32Backend()
