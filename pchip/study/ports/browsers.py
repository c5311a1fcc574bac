"""Our ports of the browsers' CSS timing-function inverses: t in [0, 1] with x(t) = x.

A browser inverts the x component of a ``cubic-bezier(p1x, p1y, p2x, p2y)``
timing function (:class:`UnitBezier`).  Each function follows one upstream
source, read for this port (the code is ours, written from those readings;
each docstring says where the reading had to choose):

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

They are scalar Python functions (floats in, float out): they are branchy,
and the study calls them on some 24,000 cases, so a vectorised version would
only hide the branches.  :class:`WebKitClassic`, :class:`Chromium` and
:class:`WebKitCurrent` are the same solvers with a tolerance fixed, behind
the study's one interface (:class:`pchip.study.ports.protocol.PortedSolver`).

Arithmetic model.  Every operation is one IEEE double operation, rounded on
its own, in the C++ source's order: the evaluation of x86-64 builds
(``FLT_EVAL_METHOD == 0``, no fused multiply-add).  Builds that contract
``a*b + c`` into an FMA (clang's default ``-ffp-contract=on`` on arm64, for
instance) can differ in the last bits.  A division by zero gives C's
infinity or NaN (:func:`pchip.study.ports.ieee.divide`), never an exception.

Tracing.  Each function takes an optional ``trace`` callable, called as
``trace(event, *values)`` at each step (documented per function), so a test
or a study can see which branch ran and how many iterations it took.
"""
from __future__ import annotations

import sys

from . import ieee
from .protocol import PortedSolver

__all__ = [
    "UnitBezier",
    "CUBIC_BEZIER_SPLINE_SAMPLES",
    "webkit_classic_solve_curve_x",
    "chromium_solve_curve_x",
    "webkit_solve_curve_x",
    "BezierPort",
    "WebKitClassic",
    "Chromium",
    "WebKitCurrent",
]

#: Samples of x(t) that Chromium and today's WebKit precompute (t = i / 10, i = 0..10).
CUBIC_BEZIER_SPLINE_SAMPLES = 11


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
            t2 = t0 + ieee.divide((t1 - t0) * (x - samples[i - 1]), samples[i] - samples[i - 1])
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
# The same solvers behind the study's interface.

def _epsilon_text(epsilon):
    """1e-07 -> "1e-7", 1e-12 -> "1e-12": the study's row names."""
    return f"{epsilon:.0e}".replace("e-0", "e-")


class BezierPort(PortedSolver):
    """A browser's solver with its tolerance fixed: ``solve(p1x, p2x, x)``.

    Subclasses name the ported function (``function``), the upstream file
    (``source``) and the row label (``label``); the row name adds the
    tolerance, e.g. "Chromium gfx::CubicBezier, eps 1e-7".

    Parameters
    ----------
    epsilon : float
        The tolerance passed to the ported function.
    """

    origin = "browser"
    kind = "bezier"
    label: str

    def __init__(self, epsilon):
        self.epsilon = float(epsilon)
        self.name = f"{self.label}, eps {_epsilon_text(self.epsilon)}"

    @staticmethod
    def function(p1x, p2x, x, epsilon, *, trace=None):
        """The ported function (set by each subclass)."""
        raise NotImplementedError

    def solve(self, p1x, p2x, x, *, trace=None):
        """t with x(t) = x on the timing function (p1x, p2x), as the browser finds it.

        Parameters
        ----------
        p1x, p2x : float
            The inner control points' x coordinates (see :class:`UnitBezier`).
        x : float
            The target.
        trace : callable, optional
            As for the ported function.

        Returns
        -------
        float
            The ported function's t.
        """
        return self.function(p1x, p2x, x, self.epsilon, trace=trace)


class WebKitClassic(BezierPort):
    """:func:`webkit_classic_solve_curve_x` (also Chromium's until its rewrite)."""

    label = "WebKit/Chromium classic"
    source = "WebKit Source/WebCore/platform/graphics/UnitBezier.h (2008 version), UnitBezier::solveCurveX"
    function = staticmethod(webkit_classic_solve_curve_x)


class Chromium(BezierPort):
    """:func:`chromium_solve_curve_x`, today's Chromium."""

    label = "Chromium gfx::CubicBezier"
    source = "Chromium ui/gfx/geometry/cubic_bezier.cc, gfx::CubicBezier::SolveCurveX"
    function = staticmethod(chromium_solve_curve_x)


class WebKitCurrent(BezierPort):
    """:func:`webkit_solve_curve_x`, today's WebKit."""

    label = "WebKit current"
    source = "WebKit Source/WebCore/platform/graphics/UnitBezier.h (current), UnitBezier::solveCurveX"
    function = staticmethod(webkit_solve_curve_x)
