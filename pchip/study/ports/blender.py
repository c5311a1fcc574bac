"""Our port of Blender's F-curve root finder: the t where a Bezier segment's x reaches a value.

Blender evaluates an F-curve at a time x by solving the segment's Bezier
x(t) = x in closed form (Cardano / trigonometric), the roots stored as C
``float``: :func:`blender_findzero` and :func:`blender_solve_cubic` follow
``findzero`` and ``solve_cubic`` of
``source/blender/blenkernel/intern/fcurve.cc`` (``sqrt3d`` from
``BLI_math_base``), read for this port (the code is ours; each docstring
says where the reading had to choose).  :class:`BlenderSolveCubic` is the
same solver on a Hermite segment, behind the study's one interface
(:class:`pchip.study.ports.protocol.PortedSolver`).

Arithmetic model.  Every operation is one IEEE double (or, where Blender uses
``float``, one binary32) operation, rounded on its own, in the C source's
order: the evaluation of x86-64 builds (``FLT_EVAL_METHOD == 0``, no fused
multiply-add).  Where C would produce an infinity or a NaN, so does the port
(:mod:`pchip.study.ports.ieee`): it never raises where the C code returns.

The transcendental functions Blender calls (exp, log, acos, cos) come from a
``libm`` argument: :data:`pchip.study.correctly_rounded.SCALAR_LIBM` (MPFR
through ``gmpy2``) for results that are the same on every machine, or the
:mod:`math` module (the platform's C library, as Blender would call it).

Tracing.  The functions take an optional ``trace`` callable, called once as
``trace(branch)`` with the branch of the closed form that ran.
"""
from __future__ import annotations

import math

import numpy as np

from ..correctly_rounded import SCALAR_LIBM
from ..segment_forms import blender_control_points
from . import ieee
from .protocol import PortedSolver

__all__ = [
    "BLENDER_SMALL",
    "BLENDER_ROOT_LOW",
    "BLENDER_ROOT_HIGH",
    "PRECISIONS",
    "blender_sqrt3d",
    "blender_solve_cubic",
    "blender_findzero",
    "BlenderSolveCubic",
]

#: Blender's ``SMALL`` (a double macro, -1.0e-10): the lower acceptance bound before rounding.
BLENDER_SMALL = -1.0e-10
#: The lower bound as Blender compares it, ``float(SMALL)`` (-1.000000013351432e-10).
BLENDER_ROOT_LOW = float(np.float32(BLENDER_SMALL))
#: The upper bound as Blender compares it, the float literal ``1.000001f`` (1.0000009536743164).
BLENDER_ROOT_HIGH = float(np.float32(1.000001))

#: The two ways of storing a root (see :func:`blender_solve_cubic`).
PRECISIONS = ("float", "double")


def _check_precision(precision):
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be 'float' or 'double', not {precision!r}")


def _to_float32(v):
    with np.errstate(all="ignore"):
        return float(np.float32(v))


def blender_sqrt3d(d, libm=math):
    """Blender's ``sqrt3d``: the real cube root as exp(log|d| / 3), with the sign of d.

    ``0.0`` if d == 0, ``-exp(log(-d) / 3.0)`` if d < 0, ``exp(log(d) / 3.0)``
    otherwise (so a NaN stays NaN).

    Parameters
    ----------
    d : float
        The argument.
    libm : object, optional
        Provides ``exp`` and ``log`` (float to float); default :mod:`math`.

    Returns
    -------
    float
        The cube root (not correctly rounded even with a correctly rounded
        libm: the exp-log route loses a few ulps).
    """
    if d == 0.0:
        return 0.0
    if d < 0.0:
        return -ieee.exp(libm, ieee.log(libm, -d) / 3.0)
    return ieee.exp(libm, ieee.log(libm, d) / 3.0)


def blender_solve_cubic(c0, c1, c2, c3, libm=math, precision="float", *, trace=None):
    """Blender's ``solve_cubic``: the roots of c0 + c1 t + c2 t^2 + c3 t^3 in [-1e-10, 1.000001].

    From ``source/blender/blenkernel/intern/fcurve.cc`` as read on Blender's
    main branch (2.8x's ``findzero`` in ``fcurve.c``, before ``solve_cubic``
    was split out of it, has the same arithmetic).  The
    solve is in double, in the source's order of operations:

    * c3 != 0: a = c2/c3, b = c1/c3, c = c0/c3, a = a/3, p = b/3 - a*a,
      q = (2*a*a*a - a*b + c)/2, d = q*q + p*p*p; d > 0: one root,
      sqrt3d(-q + sqrt d) + sqrt3d(-q - sqrt d) - a (Cardano); d == 0:
      t = sqrt3d(-q), roots 2t - a and -t - a; otherwise (d < 0 or NaN):
      phi = acos(-q / sqrt(-(p*p*p))), t = sqrt(-p), p = cos(phi/3),
      q = sqrt(3 - 3*p*p), roots 2*t*p - a, -t*(p + q) - a, -t*(p - q) - a
      (the largest root first, then the smallest, then the middle one);
    * else a quadratic in (a, b, c) = (c2, c1, c0): p = b*b - 4*a*c;
      p > 0: (-b - sqrt p)/(2a), (-b + sqrt p)/(2a); p == 0: -b/(2a);
      a == 0: -c/b if b != 0; b == 0: the root 0 if c == 0.

    Each root is stored into ``float *o`` (rounded to binary32) and then
    accepted when ``o >= float(SMALL)`` and ``o <= 1.000001f``: both bounds
    are C floats, :data:`BLENDER_ROOT_LOW` and :data:`BLENDER_ROOT_HIGH`.
    Blender overwrites a rejected root with the next one, so its output is
    the accepted roots in the order tried, which is this list.

    Where our reading had to choose: ``precision="double"`` is the same code
    with the roots kept in double (``double *o``) and everything else
    unchanged, the bounds included (they are float constants in the source,
    promoted to double for the comparison).  The constant branch's root 0 is
    returned without a test, as upstream (0 passes it anyway).

    Parameters
    ----------
    c0, c1, c2, c3 : float
        The coefficients (doubles).
    libm : object, optional
        Provides ``sqrt``, ``exp``, ``log``, ``acos`` and ``cos`` (float to
        float); default :mod:`math`.  Pass
        :data:`~pchip.study.correctly_rounded.SCALAR_LIBM` for results that
        do not depend on the machine.  Domain and range errors
        the object raises (as :mod:`math` does) become C's NaN / infinity.
    precision : {"float", "double"}, optional
        How each root is stored before its acceptance test (see above).
    trace : callable, optional
        Called once as ``trace(branch)`` with ``branch`` one of
        ``"cardano"`` (d > 0), ``"double_root"`` (d == 0),
        ``"trigonometric"`` (d < 0 or NaN), ``"quadratic"`` (p > 0),
        ``"quadratic_double_root"`` (p == 0), ``"quadratic_none"``,
        ``"linear"``, ``"zero"`` (all coefficients 0) or ``"none"``.

    Returns
    -------
    list of float
        The accepted roots, in Blender's order (Blender evaluates at the
        first); an empty list where Blender's ``findzero`` returns 0 (the
        caller then gives up: F-curve evaluation returns 0).

    Raises
    ------
    ValueError
        If ``precision`` is neither "float" nor "double".
    """
    _check_precision(precision)
    store = _to_float32 if precision == "float" else float
    c0, c1, c2, c3 = float(c0), float(c1), float(c2), float(c3)
    roots = []

    def offer(value):
        o = store(value)
        if BLENDER_ROOT_LOW <= o <= BLENDER_ROOT_HIGH:
            roots.append(o)

    def branch(name):
        if trace is not None:
            trace(name)

    if c3 != 0.0:
        a = c2 / c3
        b = c1 / c3
        c = c0 / c3
        a = a / 3
        p = b / 3 - a * a
        q = (2 * a * a * a - a * b + c) / 2
        d = q * q + p * p * p
        if d > 0.0:
            branch("cardano")
            t = ieee.sqrt(libm, d)
            offer(blender_sqrt3d(-q + t, libm) + blender_sqrt3d(-q - t, libm) - a)
            return roots
        if d == 0.0:
            branch("double_root")
            t = blender_sqrt3d(-q, libm)
            offer(2 * t - a)
            offer(-t - a)
            return roots
        branch("trigonometric")
        phi = ieee.acos(libm, ieee.divide(-q, ieee.sqrt(libm, -(p * p * p))))
        t = ieee.sqrt(libm, -p)
        p = ieee.cos(libm, phi / 3)
        q = ieee.sqrt(libm, 3 - 3 * p * p)
        offer(2 * t * p - a)
        offer(-t * (p + q) - a)
        offer(-t * (p - q) - a)
        return roots
    a, b, c = c2, c1, c0
    if a != 0.0:
        p = b * b - 4 * a * c
        if p > 0:
            branch("quadratic")
            p = ieee.sqrt(libm, p)
            offer(ieee.divide(-b - p, 2 * a))
            offer(ieee.divide(-b + p, 2 * a))
        elif p == 0:
            branch("quadratic_double_root")
            offer(ieee.divide(-b, 2 * a))
        else:
            branch("quadratic_none")
        return roots
    if b != 0.0:
        branch("linear")
        offer(-c / b)
        return roots
    if c == 0.0:
        branch("zero")
        return [0.0]
    branch("none")
    return roots


def blender_findzero(x, q0, q1, q2, q3, precision="float", libm=math, *, trace=None):
    """Blender's ``findzero``: the t in [0, 1] where a Bezier segment's x reaches ``x``.

    Blender's ``findzero(float x, float q0, float q1, float q2, float q3,
    float *o)`` (``fcurve.cc``) forms the power-basis coefficients of
    B(t) - x, where B has the control values q0..q3, and calls
    :func:`blender_solve_cubic`::

        c0 = q0 - x
        c1 = 3.0f * (q1 - q0)
        c2 = 3.0f * (q0 - 2.0f * q1 + q2)
        c3 = q3 - q0 + 3.0f * (q1 - q2)

    The arguments are C floats and these expressions are float arithmetic
    (only their results are widened to double).  With ``precision="float"``
    we mirror that: the inputs are rounded to binary32 and each operation is a
    binary32 operation (NumPy ``float32`` scalars), left to right.  With
    ``precision="double"`` the same expressions are evaluated in double from
    the double inputs, and the roots are kept in double (see
    :func:`blender_solve_cubic`).

    Parameters
    ----------
    x : float
        The target (the F-curve's evaluation time).
    q0, q1, q2, q3 : float
        The Bezier control values along the same axis (key, handle, handle,
        key), e.g. from
        :func:`pchip.study.segment_forms.blender_control_points`.
    precision : {"float", "double"}, optional
        Blender's float arithmetic and float roots, or the same in double.
    libm : object, optional
        As for :func:`blender_solve_cubic`.
    trace : callable, optional
        Passed to :func:`blender_solve_cubic`.

    Returns
    -------
    list of float
        The accepted roots in Blender's order; Blender uses the first.  An
        empty list is Blender's failure (``findzero`` returns 0).

    Raises
    ------
    ValueError
        If ``precision`` is neither "float" nor "double".
    """
    _check_precision(precision)
    if precision == "float":
        f = np.float32
        with np.errstate(all="ignore"):
            x, q0, q1, q2, q3 = f(x), f(q0), f(q1), f(q2), f(q3)
            three, two = f(3.0), f(2.0)
            c0 = float(q0 - x)
            c1 = float(three * (q1 - q0))
            c2 = float(three * (q0 - two * q1 + q2))
            c3 = float(q3 - q0 + three * (q1 - q2))
    else:
        x, q0, q1, q2, q3 = float(x), float(q0), float(q1), float(q2), float(q3)
        c0 = q0 - x
        c1 = 3.0 * (q1 - q0)
        c2 = 3.0 * (q0 - 2.0 * q1 + q2)
        c3 = q3 - q0 + 3.0 * (q1 - q2)
    return blender_solve_cubic(c0, c1, c2, c3, libm, precision, trace=trace)


class BlenderSolveCubic(PortedSolver):
    """Blender's ``findzero`` on a Hermite segment: ``solve(x1, x2, m1, m2, y)``.

    The segment becomes Blender's control values
    (:func:`pchip.study.segment_forms.blender_control_points`), and the
    first root :func:`blender_findzero` accepts is the t Blender uses.

    Parameters
    ----------
    precision : {"float", "double"}
        Blender's float arithmetic and roots, or the same in double.
    libm : object, optional
        The transcendental functions (see :func:`blender_solve_cubic`);
        default :data:`~pchip.study.correctly_rounded.SCALAR_LIBM`, the same
        bits on every machine.

    Raises
    ------
    ValueError
        If ``precision`` is neither "float" nor "double".
    """

    origin = "blender"
    kind = "hermite"
    source = ("Blender source/blender/blenkernel/intern/fcurve.cc, findzero and solve_cubic "
              "(sqrt3d from BLI_math_base)")

    def __init__(self, precision, libm=SCALAR_LIBM):
        _check_precision(precision)
        self.precision, self.libm = precision, libm
        self.name = f"Blender solve_cubic, {precision}"

    def solve(self, x1, x2, m1, m2, y, *, trace=None):
        """t with P(t) = y on the Hermite segment (x1, x2, m1, m2), as Blender finds it.

        Parameters
        ----------
        x1, x2 : float
            The segment's end values.
        m1, m2 : float
            Its end derivatives with respect to t in [0, 1].
        y : float
            The target.
        trace : callable, optional
            Passed to :func:`blender_solve_cubic`.

        Returns
        -------
        float
            Blender's root (its first accepted one); NaN where it accepts
            none (Blender's F-curve evaluation then gives up).
        """
        roots = blender_findzero(y, *blender_control_points(x1, x2, m1, m2), precision=self.precision,
                                 libm=self.libm, trace=trace)
        return roots[0] if roots else math.nan
