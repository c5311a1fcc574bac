"""The ports of the browsers' and Blender's inverse solvers: hand-worked cases, one per branch.

Each test names the branch it forces and checks it through the solver's
``trace`` hook or through a value worked out by hand (or, for the regression
tables, by a C transcription of the upstream code compiled with
``gcc -O2 -ffp-contract=off`` on x86-64), so a port that took another branch,
another start or another tolerance would fail.
"""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from pchip.study import ports, solvers
from pchip.study.correctly_rounded import SCALAR_LIBM
from pchip.study.ports.blender import (
    BLENDER_ROOT_HIGH,
    BLENDER_ROOT_LOW,
    blender_findzero,
    blender_solve_cubic,
    blender_sqrt3d,
)
from pchip.study.ports.browsers import (
    UnitBezier,
    chromium_solve_curve_x,
    webkit_classic_solve_curve_x,
    webkit_solve_curve_x,
)
from pchip.study.segment_forms import blender_control_points, css_control_points, css_target

BROWSERS = [webkit_classic_solve_curve_x, chromium_solve_curve_x, webkit_solve_curve_x]
CR = SCALAR_LIBM


def traced(solver, *args, **kwargs):
    """(result, events) of a solver run with a recording trace."""
    events = []
    result = solver(*args, trace=lambda *e: events.append(e), **kwargs)
    return result, events


def kinds(events, kind):
    return [e for e in events if e[0] == kind]


# --------------------------------------------------------------------------
# The unit Bezier's coefficients and samples.

def test_unit_bezier_coefficients_as_the_browsers_compute_them():
    ease = UnitBezier(0.25, 0.25)
    assert (ease.ax, ease.bx, ease.cx) == (1.0, -0.75, 0.75)   # x(t) = t^3 - 0.75 t^2 + 0.75 t
    assert ease.sample_curve_x(0.5) == 0.3125
    assert ease.sample_curve_derivative_x(0.5) == 0.75 - 0.75 + 0.75
    # 3.0 * (1/3) rounds to 1.0 and 3.0 * (2/3 - 1/3) - 1.0 to 0: x(t) = t exactly.
    linear = UnitBezier(1 / 3, 2 / 3)
    assert (linear.ax, linear.bx, linear.cx) == (0.0, 0.0, 1.0)
    samples = linear.spline_samples()
    assert len(samples) == 11 and samples[3] == 0.30000000000000004 and samples[10] == 1.0


# --------------------------------------------------------------------------
# The browsers.

@pytest.mark.parametrize("x", [0.0, 0.123456789, 0.37, 1.0])
def test_classic_returns_x_at_the_first_newton_check_on_the_linear_curve(x):
    t, events = traced(webkit_classic_solve_curve_x, 1 / 3, 2 / 3, x, 1e-6)
    assert t == x and events == [("newton", x, 0.0)]


def test_sampled_solvers_start_from_the_bracket_on_the_linear_curve():
    # x = 0.37: the first sample >= x is s[4] = 0.4, so t1 = 0.4, t0 = 0.4 - 0.1.
    t0, t1 = 0.30000000000000004, 0.4
    start = t0 + (t1 - t0) * (0.37 - 0.30000000000000004) / (0.4 - 0.30000000000000004)
    assert abs(start - 0.37) <= 2 * math.ulp(0.37)
    for solver in (chromium_solve_curve_x, webkit_solve_curve_x):
        t, events = traced(solver, 1 / 3, 2 / 3, 0.37, 1e-6)
        assert events[0] == ("start", t0, t1, start)
        assert t == start and len(kinds(events, "newton")) == 1 and not kinds(events, "bisection")


def ease_root(x):
    """The exact curve's root of t^3 - 0.75 t^2 + 0.75 t = x (mpmath, 50 digits)."""
    with mpmath.workdps(50):
        return mpmath.findroot(lambda t: t**3 - mpmath.mpf("0.75") * t**2 + mpmath.mpf("0.75") * t - x,
                               mpmath.mpf("0.6"))


@pytest.mark.parametrize("solver", BROWSERS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("epsilon", [1e-3, 1e-6, 1e-7])
def test_ease_at_one_half_is_within_the_epsilon_implied_tolerance(solver, epsilon):
    # |x(t) - x| < epsilon and x'(t) >= 0.5625 on [0, 1] give |t - t*| < epsilon / 0.5625.
    root = ease_root(mpmath.mpf(0.5))
    with mpmath.workdps(50):                    # the only real root of the cubic (polyroots agrees)
        assert abs(root - mpmath.polyroots([1, -0.75, 0.75, -0.5])[0]) < mpmath.mpf(10) ** -40
    assert abs(float(root) - 0.6995724387063856) < 1e-15
    t = solver(0.25, 0.25, 0.5, epsilon)
    assert abs(t - float(root)) < epsilon / 0.5625 + 1e-15


def test_classic_derivative_cut_off_then_bisection_on_zero_one():
    # p1x = 1, p2x = 0: x(t) = 4t^3 - 6t^2 + 3t = 1/2 + 4 (t - 1/2)^3, flat at t = 1/2.
    # From t = x = 0.5001: |x(t) - x| ~ 1e-4 >= 1e-9, and x'(t) = 12e-8 < 1e-6: break.
    # Bisection then restarts from t2 = x on [0, 1]: 0.5001, (1 - 0.5001)/2 + 0.5001 = 0.75005,
    # x(0.75005) > x so t1 = 0.75005 and t2 = (0.75005 - 0.5001)/2 + 0.5001 = 0.625075, ...
    t, events = traced(webkit_classic_solve_curve_x, 1.0, 0.0, 0.5001, 1e-9)
    newton = kinds(events, "newton")
    assert len(newton) == 1 and newton[0][1] == 0.5001
    bisection = [e[1] for e in kinds(events, "bisection")]
    assert bisection[:3] == pytest.approx([0.5001, 0.75005, 0.625075], abs=1e-15)
    assert t == bisection[-1]
    curve = UnitBezier(1.0, 0.0)
    assert abs(curve.sample_curve_x(t) - 0.5001) < 1e-9
    root = 0.5 + (1e-4 / 4) ** (1 / 3)                  # x'(root) = 12 (root - 1/2)^2 ~ 0.0102
    assert abs(t - root) < 1e-9 / 0.0102 + 1e-12


@pytest.mark.parametrize("x,clamped", [(-0.5, 0.0), (1.5, 1.0)])
def test_classic_clamps_outside_zero_one_once_newton_fails(x, clamped):
    # epsilon = 0: no residual is < 0, so all 8 Newton steps run (x' = 1), then the clamp.
    t, events = traced(webkit_classic_solve_curve_x, 1 / 3, 2 / 3, x, 0.0)
    assert t == clamped and len(kinds(events, "newton")) == 8 and not kinds(events, "bisection")


@pytest.mark.parametrize("solver", BROWSERS, ids=lambda f: f.__name__)
def test_a_bisection_fixed_point_returns_where_upstream_would_loop_forever(solver):
    # epsilon = 0 (WebKit floors its bisection tolerance at 1e-10, so it returns normally).
    t, events = traced(solver, 1 / 3, 2 / 3, 0.3, 0.0)
    assert abs(t - 0.3) <= math.ulp(0.3)
    assert (events[-1] == ("stalled", t)) == (solver is not webkit_solve_curve_x)


def test_chromium_bracket_when_x_is_exactly_a_sample():
    # Smoothstep (p1x = 0, p2x = 1): x(t) = 3t^2 - 2t^3.  x = s[3] satisfies x <= s[3] first,
    # so the bracket is [0.3 - 0.1, 0.1 * 3]; one ulp above s[3] it is [0.1 * 3, 0.4].
    s3 = UnitBezier(0.0, 1.0).spline_samples()[3]
    t, events = traced(chromium_solve_curve_x, 0.0, 1.0, s3, 1e-7)
    assert events[0][:3] == ("start", 0.20000000000000004, 0.30000000000000004)
    assert t == 0.30000000000000004 and len(kinds(events, "newton")) == 1
    _, events = traced(chromium_solve_curve_x, 0.0, 1.0, math.nextafter(s3, 1.0), 1e-7)
    assert events[0][:3] == ("start", 0.30000000000000004, 0.4)


def test_no_sample_brackets_x_the_bisection_does_not_run():
    # p1x = 0.03, p2x = 0.7: s[10] = x(1.0) rounds to 1 - 2^-53, below x = 1.  Chromium
    # leaves t0, t1 uninitialised there; we take WebKit's t0 = t1 = 0.
    assert UnitBezier(0.03, 0.7).spline_samples()[10] == 0.9999999999999999
    for solver in (chromium_solve_curve_x, webkit_solve_curve_x):
        t, events = traced(solver, 0.03, 0.7, 1.0, 1e-7)
        assert events[0] == ("start", 0.0, 0.0, 1.0) and t == 1.0
        # epsilon = 0: 4 Newton steps (they step past 1) and no bisection.
        t, events = traced(solver, 0.03, 0.7, 1.0, 0.0)
        assert len(kinds(events, "newton")) == 4 and not kinds(events, "bisection")
        assert t == 1.0000000000000002


def test_sampled_derivative_cut_off_and_the_two_bisection_tolerances():
    # Smoothstep at x = 1e-9: s[1] = x(0.1) = 0.028, start t2 = 0.1 * 1e-9 / 0.028 ~ 3.57e-9,
    # where x'(t) = 6t - 6t^2 ~ 2.1e-8 < 1e-7 (cut-off) while |x(t) - x| ~ 1e-9 >= min(1e-7, eps).
    # Bisection in [0, 0.1] from that t2: Chromium to |x(t) - x| < 1e-12, WebKit to < 1e-10.
    curve = UnitBezier(0.0, 1.0)
    runs = {}
    for solver in (chromium_solve_curve_x, webkit_solve_curve_x):
        t, events = traced(solver, 0.0, 1.0, 1e-9, 1e-12)
        assert events[0] == ("start", 0.0, 0.1, 0.1 * 1e-9 / 0.027999999999999997)
        assert len(kinds(events, "newton")) == 1
        assert kinds(events, "bisection")[0][1] == events[0][3]       # bisection starts at Newton's t2
        runs[solver] = (t, events)
    (tc, ec), (tw, ew) = runs[chromium_solve_curve_x], runs[webkit_solve_curve_x]
    assert abs(curve.sample_curve_x(tc) - 1e-9) < 1e-12
    assert 1e-12 <= abs(curve.sample_curve_x(tw) - 1e-9) < 1e-10
    assert ew == ec[:len(ew)] and len(ew) < len(ec)       # the same bisection, stopped earlier
    root = math.sqrt(1e-9 / 3)                            # 3t^2 - 2t^3 = 1e-9, t^3 negligible
    assert abs(tc - root) < 1e-12 / (6 * root) + 1e-15


# (p1x, p2x, x, epsilon) -> (classic, chromium, webkit), from the C transcription (gcc, x86-64):
# the classic bisection, Chromium's bisection starting outside its bracket, WebKit's 1e-10 floor,
# and 4 full Newton steps followed by the |x2| < epsilon return.
C_TABLE = [
    (("0x1.7d55c80c789aep-2", "0x1.0p+0", "0x1.fffff5757f111p-1", "0x1.19799812dea11p-40"),
     ("0x1.ffca7496990eap-1", "0x1.ffca7495f848cp-1", "0x1.ffca73d654c08p-1")),
    (("0x0.0p+0", "0x1.17a6b42a4e400p-10", "0x1.2c7bc7fb4df0bp-22", "0x1.19799812dea11p-40"),
     ("0x1.713aeb29a78b6p-8", "0x1.713ab4de52584p-8", "0x1.71476233e13a1p-8")),
    (("0x1.4b9ad0f953a6ep-2", "0x0.0p+0", "0x1.2a633083b6411p-1", "0x1.19799812dea11p-40"),
     ("0x1.a57627483f594p-1", "0x1.a57627483f594p-1", "0x1.a57627483f594p-1")),
    (("0x1.999999999999ap-4", "0x1.0p+0", "0x1.999999999999ap-2", "0x1.0p-30"),
     ("0x1.9d190c13260bap-2", "0x1.9d190c1abf57cp-2", "0x1.9d190c1abf57cp-2")),
]


@pytest.mark.parametrize("args,expected", C_TABLE)
def test_browsers_match_a_compiled_c_transcription(args, expected):
    args = [float.fromhex(v) for v in args]
    got = [solver(*args) for solver in BROWSERS]
    assert got == [float.fromhex(v) for v in expected]


# --------------------------------------------------------------------------
# Blender.

def branch_of(*args, **kwargs):
    events = []
    roots = blender_solve_cubic(*args, trace=events.append, **kwargs)
    assert len(events) == 1
    return roots, events[0]


def test_blender_quadratic_branch_and_its_root_order():
    # 4t^2 - 4t + 0.75 = 4 (t - 1/4)(t - 3/4): p = 16 - 12 = 4, (4 - 2)/8 then (4 + 2)/8.
    assert branch_of(0.75, -4.0, 4.0, 0.0) == ([0.25, 0.75], "quadratic")
    # The same roots with a < 0: (-b - sqrt p)/(2a) is now the larger one, and comes first.
    assert branch_of(-0.75, 4.0, -4.0, 0.0) == ([0.75, 0.25], "quadratic")
    assert branch_of(0.25, -1.0, 1.0, 0.0) == ([0.5], "quadratic_double_root")    # (t - 1/2)^2
    assert branch_of(1.0, 0.0, 1.0, 0.0) == ([], "quadratic_none")                # t^2 + 1


def test_blender_linear_and_constant_branches():
    assert branch_of(-1.0, 2.0, 0.0, 0.0) == ([0.5], "linear")
    assert branch_of(-4.0, 2.0, 0.0, 0.0) == ([], "linear")          # root 2: rejected
    assert branch_of(0.0, 0.0, 0.0, 0.0) == ([0.0], "zero")
    assert branch_of(1.0, 0.0, 0.0, 0.0) == ([], "none")


@pytest.mark.parametrize("libm", [math, CR], ids=["math", "mpfr"])
def test_blender_double_root_branch(libm):
    # (t - 1/4)^2 (t + 1/2) = t^3 - 3/16 t + 1/32: a = 0, p = -1/16, q = 1/64, d = 1/4096 - 1/4096 = 0.
    # t = sqrt3d(-1/64) ~ -1/4: 2t - a = -1/2 (rejected), -t - a = 1/4.
    assert branch_of(0.03125, -0.1875, 0.0, 1.0, libm) == ([0.25], "double_root")
    # (t + 1/4)^2 (t - 1/2): q = -1/64, t ~ 1/4: 2t - a = 1/2 first, -t - a = -1/4 rejected.
    assert branch_of(-0.03125, -0.1875, 0.0, 1.0, libm) == ([0.5], "double_root")


def cubic_from_roots(r1, r2, r3):
    """(c0, c1, c2, c3) of (t - r1)(t - r2)(t - r3)."""
    return -r1 * r2 * r3, r1 * r2 + r1 * r3 + r2 * r3, -(r1 + r2 + r3), 1.0


@pytest.mark.parametrize("precision", ["float", "double"])
def test_blender_three_real_roots_come_largest_then_smallest_then_middle(precision):
    roots, branch = branch_of(*cubic_from_roots(0.2, 0.5, 0.9), CR, precision)
    assert branch == "trigonometric"
    assert roots == pytest.approx([0.9, 0.2, 0.5], abs=1e-7)
    # Roots -0.5, 0.3, 0.8: -0.5 (the second one tried) is rejected, and the first
    # accepted root, the one Blender evaluates at, is the largest, 0.8.
    roots, branch = branch_of(*cubic_from_roots(-0.5, 0.3, 0.8), CR, precision)
    assert roots == pytest.approx([0.8, 0.3], abs=1e-7)


def test_blender_cardano_branch():
    # (t - 1/2)(t^2 + 1): one real root.
    roots, branch = branch_of(-0.5, 1.0, -0.5, 1.0, CR)
    assert branch == "cardano" and roots == pytest.approx([0.5], abs=1e-7)


@pytest.mark.parametrize("precision", ["float", "double"])
def test_blender_acceptance_bounds(precision):
    # The bounds are C floats: float(SMALL) and 1.000001f.
    assert BLENDER_ROOT_LOW == float(np.float32(-1e-10)) == -1.000000013351432e-10
    assert Fraction(BLENDER_ROOT_HIGH) == Fraction(2**23 + 8, 2**23)       # 1 + 8 ulps of float
    assert blender_solve_cubic(5e-11, 1.0, 0.0, 0.0, precision=precision) == pytest.approx([-5e-11])
    assert blender_solve_cubic(2e-10, 1.0, 0.0, 0.0, precision=precision) == []
    assert blender_solve_cubic(-1.0000005, 1.0, 0.0, 0.0, precision=precision) == pytest.approx([1.0000005])
    assert blender_solve_cubic(-1.000002, 1.0, 0.0, 0.0, precision=precision) == []


def test_double_precision_keeps_the_root_unrounded():
    assert blender_solve_cubic(-1.0000005, 1.0, 0.0, 0.0, precision="double") == [1.0000005]
    assert blender_solve_cubic(-1.0000005, 1.0, 0.0, 0.0) == [float(np.float32(1.0000005))]


def test_float_and_double_precision_differ():
    # The root 1.000001 rounds to the float 1.000001f = the bound (accepted), but as a
    # double it lies 4.6e-8 above it (rejected).
    assert blender_solve_cubic(-1.000001, 1.0, 0.0, 0.0, precision="float") == [BLENDER_ROOT_HIGH]
    assert blender_solve_cubic(-1.000001, 1.0, 0.0, 0.0, precision="double") == []
    # findzero on the linear Bezier (0, 1/3, 2/3, 1) at x = 0.1.  In float: 3.0f * (q1 - q2)
    # = 3 * -0.33333334f rounds to -1.0f, so c3 = 0, c2 = 0, c1 = 1.0f, and the root is
    # float(0.1) = 0.10000000149011612 (linear branch).  In double: c3 = 1 + 3 (1/3 - 2/3) = 0
    # too and the root is 0.1.
    events = []
    assert blender_findzero(0.1, 0.0, 1 / 3, 2 / 3, 1.0, trace=events.append) == [0.10000000149011612]
    assert events == ["linear"]       # double arithmetic on the float inputs would give c3 = -3e-8
    assert blender_findzero(0.1, 0.0, 1 / 3, 2 / 3, 1.0, "double") == [0.1]


# (x, q0, q1, q2, q3) -> roots, from the C transcription (gcc, glibc; float precision), here
# with the correctly rounded libm.  One per branch, including a failure at the start key.
BLENDER_C_TABLE = [
    ((1.175, -0.952, 9.399000000000001, -0.9520000000000017, 10.248), ["0x1.4b299p-4"]),
    ((7.428, 6.078, 6.078, 14.703, 15.599), ["0x1.fd93e2p-3"]),
    ((0.028, 0.028, 0.028, 3.9643333333333333, 5.725), ["0x0p+0"]),
    ((-2.12, -8.35, -8.35, -2.119999999999999, -2.119999999999999), ["0x1p+0", "0x1.fffffep-1"]),
    ((-5.398, -5.409, -5.398, -5.398, -5.398), ["0x1p+0", "0x1p+0"]),
    ((2.267, 2.267, 2.267, 2.6016666666666666, 2.7279999999999998), []),
    ((-2.262, -2.342, -2.342, -2.312666666666667, -2.254), ["0x1.e82c26p-1"]),
]


@pytest.mark.parametrize("args,expected", BLENDER_C_TABLE)
def test_blender_findzero_matches_a_compiled_c_transcription(args, expected):
    assert blender_findzero(*args, libm=CR) == [float.fromhex(v) for v in expected]


class CountingLibm:
    """A libm that counts its calls and forwards them to the correctly rounded one."""

    def __init__(self, **overrides):
        self.calls = []
        for name in ("sqrt", "exp", "log", "acos", "cos"):
            function = overrides.get(name, getattr(CR, name))
            setattr(self, name, self.counted(name, function))

    def counted(self, name, function):
        def call(v):
            self.calls.append(name)
            return function(v)
        return call


def test_blender_takes_its_transcendental_functions_from_libm():
    libm = CountingLibm()
    blender_solve_cubic(-0.5, 1.0, -0.5, 1.0, libm)                      # Cardano: two sqrt3d
    assert sorted(libm.calls) == ["exp", "exp", "log", "log", "sqrt"]
    libm = CountingLibm()
    blender_solve_cubic(*cubic_from_roots(0.2, 0.5, 0.9), libm)          # trigonometric
    assert sorted(libm.calls) == ["acos", "cos", "sqrt", "sqrt", "sqrt"]
    # A libm that raises as math.acos(2.0) does: C's acos returns NaN, every root is rejected.
    def no_acos(v):
        raise ValueError("math domain error")
    assert blender_solve_cubic(*cubic_from_roots(0.2, 0.5, 0.9), CountingLibm(acos=no_acos)) == []
    assert blender_sqrt3d(-8.0, CR) == pytest.approx(-2.0, abs=1e-15) and blender_sqrt3d(0.0) == 0.0
    with pytest.raises(ValueError):
        blender_findzero(0.5, 0.0, 0.3, 0.7, 1.0, precision="half")


# --------------------------------------------------------------------------
# The study's mappings.

def hermite(x1, x2, m1, m2, t):
    return ((2 * t**3 - 3 * t**2 + 1) * x1 + (t**3 - 2 * t**2 + t) * m1
            + (-2 * t**3 + 3 * t**2) * x2 + (t**3 - t**2) * m2)


def test_css_control_points_reproduce_the_hermite_segment():
    assert css_control_points(2.0, 4.0, 1.0, 3.0) == (1 / 6, 0.5)
    assert css_target(2.0, 4.0, 3.0) == 0.5
    p1x, p2x = css_control_points(2.0, 4.0, 1.0, 3.0)
    curve = UnitBezier(p1x, p2x)
    for t in (0.0, 0.3, 0.5, 0.9, 1.0):
        assert 2.0 + 2.0 * curve.sample_curve_x(t) == pytest.approx(hermite(2.0, 4.0, 1.0, 3.0, t), abs=1e-14)
    with pytest.raises(ValueError):
        css_control_points(1.0, 1.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        css_target(1.0, 1.0, 1.0)


def test_blender_control_points_reproduce_the_hermite_segment():
    q = blender_control_points(2.0, 4.0, 1.0, 3.0)
    assert q == (2.0, 2.0 + 1 / 3, 3.0, 4.0)
    for t in (0.0, 0.3, 0.5, 0.9, 1.0):
        bezier = (q[0] * (1 - t)**3 + 3 * q[1] * t * (1 - t)**2 + 3 * q[2] * t**2 * (1 - t) + q[3] * t**3)
        assert bezier == pytest.approx(hermite(2.0, 4.0, 1.0, 3.0, t), abs=1e-14)


def test_every_solver_inverts_one_hermite_segment():
    x1, x2, m1, m2, y = 2.0, 4.0, 0.5, 1.5, 2.7          # a genuine cubic: c3 = m1 + m2 - 2 (x2 - x1) = -2
    with mpmath.workdps(40):
        root = float(mpmath.findroot(lambda t: hermite(x1, x2, m1, m2, t) - y, mpmath.mpf("0.5")))
    p1x, p2x = css_control_points(x1, x2, m1, m2)
    for solver in BROWSERS:
        assert solver(p1x, p2x, css_target(x1, x2, y), 1e-9) == pytest.approx(root, abs=1e-8)
    for precision, tolerance in (("float", 1e-7), ("double", 1e-14)):
        found = blender_findzero(y, *blender_control_points(x1, x2, m1, m2), precision, CR)
        assert found[0] == pytest.approx(root, abs=tolerance)


def test_blender_on_a_segment_whose_cubic_term_vanishes():
    # m1 + m2 = 2 (x2 - x1): P is a quadratic, but q1 = 2 + 1/3 is not exact.  In float,
    # c3 = 4 - 2 + 3.0f * (2.3333333f - 3) = -2.4e-7 and the trigonometric branch loses
    # about 1.5e-6 to cancellation; in double c3 = 2 + 3 * (-0.6666666666666665) = 4.4e-16,
    # and the Cardano branch returns a root outside the bounds: Blender finds none.
    x1, x2, m1, m2, y = 2.0, 4.0, 1.0, 3.0, 3.0
    root = (math.sqrt(5) - 1) / 2                    # P(t) = 2 + t + t^2 = 3
    assert hermite(x1, x2, m1, m2, root) == pytest.approx(y, abs=1e-15)
    q = blender_control_points(x1, x2, m1, m2)
    events = []
    found = blender_findzero(y, *q, "float", CR, trace=events.append)
    assert events == ["trigonometric"] and 1e-6 < abs(found[0] - root) < 2e-6
    events = []
    assert blender_findzero(y, *q, "double", CR, trace=events.append) == [] and events == ["cardano"]
    assert q[3] - q[0] + 3.0 * (q[1] - q[2]) == 4.440892098500626e-16


# --------------------------------------------------------------------------
# The one interface, and the registry the study's rows come from.

def test_the_registry_holds_the_study_rows_of_the_ports():
    portable = [n for n in solvers.PORTABLE_SOLVERS if n.startswith(("Blender", "WebKit", "Chromium"))]
    assert list(ports.SOLVERS) == portable
    for name, port in ports.SOLVERS.items():
        assert isinstance(port, ports.PortedSolver) and port.name == name and ports.solver(name) is port
        assert port.origin in ports.protocol.ORIGINS and port.kind in ports.protocol.KINDS and port.source
        assert (port.origin, port.kind) in (("browser", "bezier"), ("blender", "hermite"))
    with pytest.raises(ValueError, match="Blender solve_cubic, float"):
        ports.solver("Blender solve_cubic, half")


def test_each_port_solves_as_its_function():
    x1, x2, m1, m2, y = 2.0, 4.0, 0.5, 1.5, 2.7
    p1x, p2x = css_control_points(x1, x2, m1, m2)
    x = css_target(x1, x2, y)
    for function, name in ((webkit_classic_solve_curve_x, "WebKit/Chromium classic, eps 1e-12"),
                           (chromium_solve_curve_x, "Chromium gfx::CubicBezier, eps 1e-7"),
                           (webkit_solve_curve_x, "WebKit current, eps 1e-7")):
        port = ports.solver(name)
        assert port.solve(p1x, p2x, x) == function(p1x, p2x, x, port.epsilon)
        assert traced(port.solve, p1x, p2x, x) == traced(function, p1x, p2x, x, port.epsilon)
    for precision in ("float", "double"):
        port = ports.solver(f"Blender solve_cubic, {precision}")
        found = blender_findzero(y, *blender_control_points(x1, x2, m1, m2), precision, CR)
        assert port.solve(x1, x2, m1, m2, y) == found[0]
    # No root accepted: NaN, as the study records it.
    assert math.isnan(ports.solver("Blender solve_cubic, double").solve(2.0, 4.0, 1.0, 3.0, 3.0))
    with pytest.raises(ValueError):
        ports.blender.BlenderSolveCubic("half")
