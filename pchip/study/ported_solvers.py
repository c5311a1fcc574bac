"""Our own ports of the inverse solvers real software uses to find t in [0, 1] on a cubic.

The study compares the paper's inverse with what browsers and Blender do when
they must invert a cubic segment x(t) = y.  The solvers here are scalar Python
functions (floats in, float out): they are branchy, and the study calls them on
some 24,000 cases, so a vectorised version would only hide the branches.

Every function follows one upstream source, read for this port (the code is
ours, written from those readings; each docstring says where the reading had
to choose):

* :func:`webkit_classic_solve_curve_x`: ``WebCore::UnitBezier::solveCurveX``
  of WebKit's ``Source/WebCore/platform/graphics/UnitBezier.h`` as it stood
  from 2008 until the spline-sample rewrite (8 Newton steps from t = x, then
  bisection on [0, 1]), which Blink inherited at its 2013 fork and which
  many libraries copied.
* :func:`chromium_solve_curve_x`: today's Chromium
  ``gfx::CubicBezier::SolveCurveX`` (``ui/gfx/geometry/cubic_bezier.cc``):
  11 precomputed samples give the start and the bisection bracket, at most 4
  Newton steps.
* :func:`webkit_solve_curve_x`: today's WebKit ``UnitBezier::solveCurveX``,
  Chromium's algorithm with its brackets initialised and a bisection
  tolerance of max(1e-10, epsilon).
* :func:`blender_findzero` and :func:`blender_solve_cubic`: Blender's F-curve
  evaluation (``source/blender/blenkernel/intern/fcurve.cc``, ``findzero``
  and ``solve_cubic``; ``sqrt3d`` from ``BLI_math_base``): the closed-form
  cubic (Cardano / trigonometric), roots stored as C ``float``.

Arithmetic model.  Every operation is one IEEE double (or, where Blender uses
``float``, one binary32) operation, rounded on its own, in the C source's
order: the evaluation of x86-64 builds (``FLT_EVAL_METHOD == 0``, no fused
multiply-add).  Builds that contract ``a*b + c`` into an FMA (clang's default
``-ffp-contract=on`` on arm64, for instance) can differ in the last bits.
Where C would produce an infinity or a NaN, so do these ports: Python's
``ZeroDivisionError``, ``ValueError`` and ``OverflowError`` are mapped back to
the IEEE results, so a port never raises where the C code returns.

The transcendental functions Blender calls (exp, log, acos, cos) come from a
``libm`` argument, :data:`CORRECTLY_ROUNDED_LIBM` (MPFR through ``gmpy2``) for
results that are the same on every machine, or the ``math`` module (the
platform's C library, as Blender would call it).

Tracing.  Each solver takes an optional ``trace`` callable, called as
``trace(event, *values)`` at each step (documented per function), so a test
or a study can see which branch ran and how many iterations it took.
"""
from __future__ import annotations

import math
import sys
import types

import gmpy2
import numpy as np

__all__ = [
    "UnitBezier",
    "CUBIC_BEZIER_SPLINE_SAMPLES",
    "webkit_classic_solve_curve_x",
    "chromium_solve_curve_x",
    "webkit_solve_curve_x",
    "BLENDER_SMALL",
    "BLENDER_ROOT_LOW",
    "BLENDER_ROOT_HIGH",
    "blender_sqrt3d",
    "blender_solve_cubic",
    "blender_findzero",
    "CORRECTLY_ROUNDED_LIBM",
    "css_control_points",
    "css_target",
    "blender_control_points",
]

#: Samples of x(t) that Chromium and today's WebKit precompute (t = i / 10, i = 0..10).
CUBIC_BEZIER_SPLINE_SAMPLES = 11


# --------------------------------------------------------------------------
# IEEE helpers: what C returns where Python would raise.

def _div(a, b):
    """a / b with IEEE semantics (Python raises on a zero divisor; C returns inf or NaN)."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _sqrt(libm, v):
    try:
        return float(libm.sqrt(v))
    except ValueError:                      # v < 0: C's sqrt returns NaN
        return math.nan


def _exp(libm, v):
    try:
        return float(libm.exp(v))
    except OverflowError:                   # C's exp returns +inf
        return math.inf


def _log(libm, v):
    try:
        return float(libm.log(v))
    except ValueError:                      # C: log(+-0) = -inf, log(v < 0) = NaN
        return -math.inf if v == 0.0 else math.nan


def _acos(libm, v):
    try:
        return float(libm.acos(v))
    except ValueError:                      # |v| > 1: C's acos returns NaN
        return math.nan


def _cos(libm, v):
    try:
        return float(libm.cos(v))
    except ValueError:                      # cos(+-inf): C returns NaN
        return math.nan


# --------------------------------------------------------------------------
# The browsers' unit Bezier.

class UnitBezier:
    """The x component of a CSS ``cubic-bezier(p1x, p1y, p2x, p2y)``, as browsers compute it.

    The control points are (0, 0), (p1x, p1y), (p2x, p2y), (1, 1); the x
    polynomial's coefficients are computed in double exactly as WebKit's
    ``UnitBezier`` and Chromium's ``gfx::CubicBezier::InitCoefficients`` do::

        cx = 3.0 * p1x
        bx = 3.0 * (p2x - p1x) - cx
        ax = 1.0 - cx - bx

    Parameters
    ----------
    p1x, p2x : float
        The x coordinates of the two inner control points.

    Attributes
    ----------
    ax, bx, cx : float
        The coefficients of x(t) = ax t^3 + bx t^2 + cx t.
    """

    __slots__ = ("ax", "bx", "cx")

    def __init__(self, p1x, p2x):
        p1x, p2x = float(p1x), float(p2x)
        self.cx = 3.0 * p1x
        self.bx = 3.0 * (p2x - p1x) - self.cx
        self.ax = 1.0 - self.cx - self.bx

    def sample_curve_x(self, t):
        """x(t) by Horner's rule, ``((ax*t + bx)*t + cx)*t``.

        Parameters
        ----------
        t : float
            The parameter.

        Returns
        -------
        float
            x(t), each operation rounded to double.
        """
        return ((self.ax * t + self.bx) * t + self.cx) * t

    def sample_curve_derivative_x(self, t):
        """x'(t) as the browsers write it, ``(3.0*ax*t + 2.0*bx)*t + cx``.

        Parameters
        ----------
        t : float
            The parameter.

        Returns
        -------
        float
            x'(t), each operation rounded to double.
        """
        return (3.0 * self.ax * t + 2.0 * self.bx) * t + self.cx

    def spline_samples(self):
        """The 11 samples x(i * delta_t), delta_t = 1.0 / 10, that Chromium and WebKit precompute.

        Returns
        -------
        tuple of float
            ``sample_curve_x(i * delta_t)`` for i = 0, ..., 10 (``i * delta_t``
            rounded to double, so the fourth sample is at 0.30000000000000004).
        """
        delta_t = 1.0 / (CUBIC_BEZIER_SPLINE_SAMPLES - 1)
        return tuple(self.sample_curve_x(i * delta_t) for i in range(CUBIC_BEZIER_SPLINE_SAMPLES))


def _classic_midpoint(t0, t1):
    return (t1 - t0) * 0.5 + t0


def _chromium_midpoint(t0, t1):
    return (t1 + t0) * 0.5


_MIDPOINT_HI = sys.float_info.max / 2
_MIDPOINT_LO = sys.float_info.min * 2


def _std_midpoint(a, b):
    """C++20 ``std::midpoint`` for doubles (libstdc++ and libc++ agree)."""
    if abs(a) <= _MIDPOINT_HI and abs(b) <= _MIDPOINT_HI:
        return (a + b) / 2
    if abs(a) < _MIDPOINT_LO:
        return a + b / 2
    if abs(b) < _MIDPOINT_LO:
        return a / 2 + b
    return a / 2 + b / 2


def _bisection(curve, x, t0, t1, t2, tolerance, midpoint, trace):
    """The browsers' bisection loop, ``while (t0 < t1)``, from (t0, t1, t2); its last t2 on failure.

    Upstream has no iteration limit.  Where the loop reaches a fixed point
    (the new midpoint equals the t2 just tried: every later iteration would
    repeat it, so the C code never returns) we stop and return that t2, after
    a ``trace("stalled", t2)``.  That needs a tolerance below the rounding
    error of x(t) (about 1e-16), e.g. epsilon = 0.
    """
    while t0 < t1:
        x2 = curve.sample_curve_x(t2)
        if trace is not None:
            trace("bisection", t2, x2)
        if abs(x2 - x) < tolerance:
            return t2
        if x > x2:
            t0 = t2
        else:
            t1 = t2
        new = midpoint(t0, t1)
        if new == t2 and t0 < t1:
            if trace is not None:
                trace("stalled", t2)
            return t2
        t2 = new
    return t2


def webkit_classic_solve_curve_x(p1x, p2x, x, epsilon, *, trace=None):
    """Classic WebKit ``UnitBezier::solveCurveX``: 8 Newton steps from t = x, then bisection on [0, 1].

    The version in WebKit's ``UnitBezier.h`` from 2008 until the spline-sample
    rewrite (and in the many libraries copied from it):

    1. Newton from t2 = x, at most 8 steps: return t2 as soon as
       |x(t2) - x| < epsilon; stop when |x'(t2)| < 1e-6 (a fixed constant,
       not epsilon); else t2 -= (x(t2) - x) / x'(t2).
    2. Bisection: t0, t1, t2 = 0, 1, x (whatever Newton reached is dropped);
       return 0 if x < 0 and 1 if x > 1; while t0 < t1: return t2 when
       |x(t2) - x| < epsilon, else move t0 (x > x(t2)) or t1 to t2 and take
       t2 = (t1 - t0) * 0.5 + t0.

    Parameters
    ----------
    p1x, p2x : float
        The inner control points' x coordinates (see :class:`UnitBezier`).
    x : float
        The target x value (normally in [0, 1]).
    epsilon : float
        The tolerance on |x(t) - x|, for both phases.
    trace : callable, optional
        Called as ``trace("newton", t, x(t) - x)`` at each Newton evaluation,
        ``trace("bisection", t, x(t))`` at each bisection evaluation and
        ``trace("stalled", t)`` where upstream would loop forever.

    Returns
    -------
    float
        The t found; on failure (the bisection's interval closes without
        meeting epsilon), the last t2, as upstream's "Failure" return.  Where
        upstream's loop would never end (a bisection fixed point, possible
        only with epsilon below x(t)'s rounding error), the t2 it would repeat.
    """
    curve = UnitBezier(p1x, p2x)
    x, epsilon = float(x), float(epsilon)
    t2 = x
    for _ in range(8):
        x2 = curve.sample_curve_x(t2) - x
        if trace is not None:
            trace("newton", t2, x2)
        if abs(x2) < epsilon:
            return t2
        d2 = curve.sample_curve_derivative_x(t2)
        if abs(d2) < 1e-6:
            break
        t2 = t2 - x2 / d2                   # d2 != 0 here (|d2| >= 1e-6 or NaN)
    t0, t1, t2 = 0.0, 1.0, x
    if t2 < t0:
        return t0
    if t2 > t1:
        return t1
    return _bisection(curve, x, t0, t1, t2, epsilon, _classic_midpoint, trace)


#: Chromium's and WebKit's ``kBezierEpsilon``: the Newton tolerance cap and the derivative cut-off.
_BEZIER_EPSILON = 1e-7
#: WebKit's ``kBisectionEpsilon``: the least bisection tolerance.
_BISECTION_EPSILON = 1e-10
_MAX_NEWTON_ITERATIONS = 4


def _sampled_solve(curve, x, epsilon, bisection_tolerance, midpoint, trace):
    """The spline-sample solver shared by Chromium and today's WebKit."""
    samples = curve.spline_samples()
    delta_t = 1.0 / (CUBIC_BEZIER_SPLINE_SAMPLES - 1)
    t0 = 0.0
    t1 = 0.0
    t2 = x
    for i in range(1, CUBIC_BEZIER_SPLINE_SAMPLES):
        if x <= samples[i]:
            t1 = delta_t * i
            t0 = t1 - delta_t
            t2 = t0 + _div((t1 - t0) * (x - samples[i - 1]), samples[i] - samples[i - 1])
            break
    if trace is not None:
        trace("start", t0, t1, t2)
    newton_epsilon = epsilon if epsilon < _BEZIER_EPSILON else _BEZIER_EPSILON   # std::min
    x2 = 0.0
    for _ in range(_MAX_NEWTON_ITERATIONS):
        x2 = curve.sample_curve_x(t2) - x
        if trace is not None:
            trace("newton", t2, x2)
        if abs(x2) < newton_epsilon:
            return t2
        d2 = curve.sample_curve_derivative_x(t2)
        if abs(d2) < _BEZIER_EPSILON:
            break
        t2 = t2 - x2 / d2                   # d2 != 0 here
    if abs(x2) < epsilon:                   # x2: the residual of the last evaluation
        return t2
    return _bisection(curve, x, t0, t1, t2, bisection_tolerance, midpoint, trace)


def chromium_solve_curve_x(p1x, p2x, x, epsilon, *, trace=None):
    """Chromium's ``gfx::CubicBezier::SolveCurveX`` (``ui/gfx/geometry/cubic_bezier.cc``), today's version.

    1. Start: the samples s[i] = x(i * 0.1), i = 0..10; for the first i in
       1..10 with x <= s[i]: t1 = 0.1 * i, t0 = t1 - 0.1 and
       t2 = t0 + (t1 - t0) * (x - s[i-1]) / (s[i] - s[i-1]).
    2. Newton, at most 4 steps: return t2 when |x(t2) - x| < min(1e-7,
       epsilon); stop when |x'(t2)| < 1e-7; else t2 -= (x(t2) - x) / x'(t2).
       Afterwards return t2 if the last residual |x(t2_prev) - x| < epsilon
       (the residual is the last one *evaluated*, so after 4 full steps it
       belongs to the t2 before the last update, as upstream).
    3. Bisection inside [t0, t1], starting from Newton's last t2 (which may
       lie outside the bracket, as upstream), tolerance epsilon, midpoint
       ``(t1 + t0) * .5``.

    Where our reading had to choose: when no sample brackets x (x > s[10],
    which happens for x = 1 when s[10] = x(1.0) rounds below 1, or for a NaN
    x), Chromium leaves t0 and t1 uninitialised (undefined behaviour).  We
    take t0 = t1 = 0, as WebKit's copy of the same code initialises them:
    the bisection then does not run and the Newton iterate is returned.  The
    function's ``DCHECK``s (0 <= x <= 1, monotone curve) are not enforced,
    as in release builds.

    Parameters
    ----------
    p1x, p2x : float
        The inner control points' x coordinates (see :class:`UnitBezier`).
    x : float
        The target x value (in [0, 1] for Chromium's callers).
    epsilon : float
        The tolerance (Blink passes an epsilon derived from the animation's
        duration; ``CubicBezier::Solve`` uses 1e-7).
    trace : callable, optional
        Called as ``trace("start", t0, t1, t2)`` once, ``trace("newton", t,
        x(t) - x)``, ``trace("bisection", t, x(t))`` at each evaluation, and
        ``trace("stalled", t)`` where upstream would loop forever.

    Returns
    -------
    float
        The t found; on failure (the bisection's interval closes), the last
        t2, as upstream's "Failure" return; at a bisection fixed point (only
        with epsilon below x(t)'s rounding error) the t2 upstream would repeat.
    """
    curve = UnitBezier(p1x, p2x)
    x, epsilon = float(x), float(epsilon)
    return _sampled_solve(curve, x, epsilon, epsilon, _chromium_midpoint, trace)


def webkit_solve_curve_x(p1x, p2x, x, epsilon, *, trace=None):
    """Today's WebKit ``UnitBezier::solveCurveX`` (``Source/WebCore/platform/graphics/UnitBezier.h``).

    The algorithm of :func:`chromium_solve_curve_x` (the same samples,
    start, 4 Newton steps with tolerance min(1e-7, epsilon) and cut-off
    1e-7, and the "return t2 if |x2| < epsilon" check), with the
    differences we read upstream:

    * t0 = t1 = 0.0 and x2 = 0.0 are initialised (defined behaviour when no
      sample brackets x: no bisection, the Newton iterate is returned);
    * the bisection tolerance is ``std::max(kBisectionEpsilon = 1e-10,
      epsilon)``, so a small epsilon no longer drives the bisection below
      1e-10;
    * the bisection's midpoint is ``std::midpoint(t0, t1)``, which for
      |t0|, |t1| <= DBL_MAX / 2 is ``(t0 + t1) / 2``, the same double as
      Chromium's ``(t1 + t0) * .5`` (ported in full all the same).

    An intermediate WebKit version (spline samples, initialised brackets,
    bisection tolerance epsilon) equals :func:`chromium_solve_curve_x` as
    ported here.

    Parameters
    ----------
    p1x, p2x : float
        The inner control points' x coordinates (see :class:`UnitBezier`).
    x : float
        The target x value (in [0, 1] for WebKit's callers).
    epsilon : float
        The tolerance.
    trace : callable, optional
        As for :func:`chromium_solve_curve_x`.

    Returns
    -------
    float
        The t found; on failure, the last t2 (upstream's "Failure" return);
        at a bisection fixed point (not reachable with the 1e-10 floor in
        practice) the t2 upstream would repeat.
    """
    curve = UnitBezier(p1x, p2x)
    x, epsilon = float(x), float(epsilon)
    tolerance = epsilon if _BISECTION_EPSILON < epsilon else _BISECTION_EPSILON   # std::max
    return _sampled_solve(curve, x, epsilon, tolerance, _std_midpoint, trace)


# --------------------------------------------------------------------------
# Blender's F-curve root finder.

#: Blender's ``SMALL`` (a double macro, -1.0e-10): the lower acceptance bound before rounding.
BLENDER_SMALL = -1.0e-10
#: The lower bound as Blender compares it, ``float(SMALL)`` (-1.000000013351432e-10).
BLENDER_ROOT_LOW = float(np.float32(BLENDER_SMALL))
#: The upper bound as Blender compares it, the float literal ``1.000001f`` (1.0000009536743164).
BLENDER_ROOT_HIGH = float(np.float32(1.000001))

_PRECISIONS = ("float", "double")


def _check_precision(precision):
    if precision not in _PRECISIONS:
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
        return -_exp(libm, _log(libm, -d) / 3.0)
    return _exp(libm, _log(libm, d) / 3.0)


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
        float); default :mod:`math`.  Pass :data:`CORRECTLY_ROUNDED_LIBM` for
        results that do not depend on the machine.  Domain and range errors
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
            t = _sqrt(libm, d)
            offer(blender_sqrt3d(-q + t, libm) + blender_sqrt3d(-q - t, libm) - a)
            return roots
        if d == 0.0:
            branch("double_root")
            t = blender_sqrt3d(-q, libm)
            offer(2 * t - a)
            offer(-t - a)
            return roots
        branch("trigonometric")
        phi = _acos(libm, _div(-q, _sqrt(libm, -(p * p * p))))
        t = _sqrt(libm, -p)
        p = _cos(libm, phi / 3)
        q = _sqrt(libm, 3 - 3 * p * p)
        offer(2 * t * p - a)
        offer(-t * (p + q) - a)
        offer(-t * (p - q) - a)
        return roots
    a, b, c = c2, c1, c0
    if a != 0.0:
        p = b * b - 4 * a * c
        if p > 0:
            branch("quadratic")
            p = _sqrt(libm, p)
            offer(_div(-b - p, 2 * a))
            offer(_div(-b + p, 2 * a))
        elif p == 0:
            branch("quadratic_double_root")
            offer(_div(-b, 2 * a))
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
        key), e.g. from :func:`blender_control_points`.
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


# --------------------------------------------------------------------------
# A correctly rounded libm for the Blender port.

#: IEEE binary64 in MPFR: 53 bits, the double exponent range, subnormals.
_IEEE_DOUBLE = gmpy2.ieee(64)


def _correctly_rounded(name):
    function = getattr(gmpy2, name)

    def evaluate(v):
        # gmpy2.local_context is deprecated in gmpy2 2.3 (it warns); gmpy2.context
        # is its replacement and does the same: evaluate in this context, then restore.
        with gmpy2.context(_IEEE_DOUBLE):
            return float(function(gmpy2.mpfr(float(v))))

    evaluate.__name__ = name
    evaluate.__doc__ = f"The double nearest the exact {name}(v) (MPFR); NaN outside the domain."
    return evaluate


#: ``sqrt``, ``exp``, ``log``, ``acos``, ``cos`` correctly rounded to double (MPFR via gmpy2),
#: the same results on every machine; a ``libm`` for :func:`blender_solve_cubic` and
#: :func:`blender_findzero`.  Outside a domain they return NaN (log(0) = -inf), as C does.
CORRECTLY_ROUNDED_LIBM = types.SimpleNamespace(
    **{name: _correctly_rounded(name) for name in ("sqrt", "exp", "log", "acos", "cos")})


# --------------------------------------------------------------------------
# The study's mappings: a Hermite segment as the software sees it.

def css_control_points(x1, x2, m1, m2):
    """A monotone Hermite segment as a CSS ``cubic-bezier`` timing function: its (p1x, p2x).

    The segment P(t), t in [0, 1], from x1 to x2 with end derivatives m1, m2
    (with respect to t) is the Bezier with control values x1, x1 + m1/3,
    x2 - m2/3, x2.  Normalised to [0, 1], as a browser sees a timing
    function, its inner control points are p1x = m1 / (3 (x2 - x1)) and
    p2x = 1 - m2 / (3 (x2 - x1)); a target y maps to :func:`css_target`.

    Parameters
    ----------
    x1, x2 : float
        The segment's end values (x1 != x2).
    m1, m2 : float
        Its end derivatives with respect to t.

    Returns
    -------
    tuple of float
        ``(p1x, p2x)``, computed in double as ``m1 / (3.0 * (x2 - x1))`` and
        ``1.0 - m2 / (3.0 * (x2 - x1))``.

    Raises
    ------
    ValueError
        If x1 == x2 (a constant segment has no timing function).
    """
    x1, x2, m1, m2 = float(x1), float(x2), float(m1), float(m2)
    if x1 == x2:
        raise ValueError("css_control_points needs x1 != x2")
    h = 3.0 * (x2 - x1)
    return m1 / h, 1.0 - m2 / h


def css_target(x1, x2, y):
    """The target y of a segment from x1 to x2, normalised as its CSS timing function's input.

    Parameters
    ----------
    x1, x2 : float
        The segment's end values (x1 != x2).
    y : float
        The value whose parameter t is sought.

    Returns
    -------
    float
        ``(y - x1) / (x2 - x1)`` in double.

    Raises
    ------
    ValueError
        If x1 == x2.
    """
    x1, x2, y = float(x1), float(x2), float(y)
    if x1 == x2:
        raise ValueError("css_target needs x1 != x2")
    return (y - x1) / (x2 - x1)


def blender_control_points(x1, x2, m1, m2):
    """A Hermite segment as Blender's F-curve segment: the control values (q0, q1, q2, q3).

    Parameters
    ----------
    x1, x2 : float
        The segment's end values.
    m1, m2 : float
        Its end derivatives with respect to t in [0, 1].

    Returns
    -------
    tuple of float
        ``(x1, x1 + m1/3, x2 - m2/3, x2)`` in double (the key, its right
        handle, the next key's left handle, the next key), for
        :func:`blender_findzero`.
    """
    x1, x2, m1, m2 = float(x1), float(x2), float(m1), float(m2)
    return x1, x1 + m1 / 3.0, x2 - m2 / 3.0, x2
