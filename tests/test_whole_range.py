"""The certified inverse over the whole double range, against the exact oracle.

``tests/fraction_oracle.py`` decides the exact residual's sign with integers and
Fractions; it shares no code with the solver.  ``accurate`` must return the
double nearest the exact root (ties to even); ``fast`` must be within 8 ulps
of it, in [0, 1] and never NaN.  The inputs span every finite double:
log-uniform magnitudes of both signs, sorted and unsorted keys, far-apart
neighbours, y within a few ulps of a key or at a log-uniform fraction of
the span, subnormals (``pchip.study.sampling.whole_range`` and
``tests/strategies.py``).
"""
import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fraction_oracle as oracle
import strategies
from pchip import Spline, inverse, paper, solver
from pchip._core import exact as exact_roots
from pchip import jax as pj
from pchip.backend import NUMPY
from pchip.study.sampling import adversarial, sample, whole_range

#: The tests of this file share module fixtures: under xdist's loadgroup (make check, make test)
#: one worker runs them all, so the fixtures are computed once.
pytestmark = pytest.mark.xdist_group("test_whole_range")

#: PCHIP_TEST_BUDGET scales the sample and the example budgets below (1 in
#: `make test`; the mutation run of the closing note used a smaller one).
BUDGET = float(os.environ.get("PCHIP_TEST_BUDGET", "1"))
#: The seeded sample of `make test`: its size and seed alone decide it.
SAMPLE_SIZE = int(100_000 * BUDGET)


def examples(n):
    return max(20, int(n * BUDGET))


@pytest.fixture(scope="module")
def sample_cases():
    return whole_range(SAMPLE_SIZE, np.random.default_rng(2026))


@pytest.fixture(scope="module")
def accurate_results(sample_cases):
    return inverse(*sample_cases)


def test_whole_range_sample_accurate_is_correctly_rounded(sample_cases, accurate_results):
    bad = [i for i, (c, t) in enumerate(zip(sample_cases.T.tolist(), accurate_results.tolist()))
           if not oracle.is_correctly_rounded(*c, t)]
    assert not bad, [tuple(sample_cases[:, i]) for i in bad[:5]]


def test_whole_range_sample_fast_within_8_ulps(sample_cases):
    t = inverse(*sample_cases, method="fast")
    assert np.all((t >= 0) & (t <= 1))               # never NaN, never outside
    bad = [i for i, (c, ti) in enumerate(zip(sample_cases.T.tolist(), t.tolist()))
           if not oracle.within_ulps(*c, ti, 8)]
    assert not bad, [tuple(sample_cases[:, i]) for i in bad[:5]]


def test_whole_range_sample_jax_accurate_is_numpy_bit_for_bit(sample_cases, accurate_results):
    assert np.array_equal(np.asarray(pj.inverse(*sample_cases)), accurate_results)


def _flushed_by_xla(c, t_exact):
    """Whether XLA's flush to zero touches this case in `fast` (pchip.jax's limits):
    a subnormal root (returned as 0), or a subnormal input, y - x1 or x2 - y in
    a segment that the solver does not rescale (max(|x1|, |x2|) >= 2^-960)."""
    x0, x1, x2, x3, y = c
    if 0 < t_exact < 2.0 ** -1022:
        return True
    if max(abs(x1), abs(x2)) < 2.0 ** -960:
        return False
    small = [v for v in (x0, x1, x2, x3, y, y - x1, x2 - y) if v != 0 and abs(v) < 2.0 ** -1022]
    return bool(small)


def test_whole_range_sample_jax_fast_within_8_ulps_outside_the_flush_limit(sample_cases,
                                                                           accurate_results):
    t = np.asarray(pj.inverse(*sample_cases, method="fast"))
    assert np.all((t >= 0) & (t <= 1))
    bad = [i for i, (c, ti, te) in enumerate(zip(sample_cases.T.tolist(), t.tolist(), accurate_results))
           if not _flushed_by_xla(c, te) and not oracle.within_ulps(*c, ti, 8)]
    assert not bad, [tuple(sample_cases[:, i]) for i in bad[:5]]


# --- hypothesis: whole-range properties with a larger budget ------------------

BACKENDS = {"numpy": inverse, "jax": lambda *a, method: float(pj.inverse(*a, method=method))}


@settings(max_examples=examples(1500))
@given(strategies.segments())
def test_accurate_is_correctly_rounded_everywhere(case):
    assert oracle.is_correctly_rounded(*case, inverse(*case))


@settings(max_examples=examples(1500))
@given(strategies.segments())
def test_fast_is_within_8_ulps_everywhere(case):
    t = inverse(*case, method="fast")
    assert 0.0 <= t <= 1.0 and oracle.within_ulps(*case, t, 8)


@settings(max_examples=examples(300))
@given(strategies.segments())
def test_jax_accurate_is_correctly_rounded_everywhere(case):
    assert oracle.is_correctly_rounded(*case, float(pj.inverse(*case)))


@settings(max_examples=examples(1000))
@given(strategies.hermite_segments(), st.sampled_from(["fast", "accurate"]))
def test_hermite_segments_with_tangents_up_to_3(case, method):
    with np.errstate(all="ignore"):
        t = solver.inverse_hermite_on(NUMPY, *(np.array([v]) for v in case), method=method)[0]
    if method == "accurate":
        assert oracle.is_correctly_rounded_hermite(*case, t)
        return
    assert 0.0 <= t <= 1.0 and oracle.within_ulps_hermite(*case, t, 8)


def _exact_scaling(values, k):
    """values * 2^k when every product is an exact double, else None."""
    try:
        out = [math.ldexp(v, k) for v in values]
        exact = all(math.ldexp(o, -k) == v for o, v in zip(out, values))
    except OverflowError:
        return None
    return out if exact else None


@st.composite
def _scaled_to_an_end(draw):
    """A segment and a power of two taking max(|x1|, |x2|) above 2^1000 or below
    2^-960: the solvers' rescaling branches, entered from either end."""
    case = draw(strategies.segments())
    big = max(abs(case[1]), abs(case[2]))
    if big == 0 or not math.isfinite(big):
        return case, 0
    e = math.frexp(big)[1]
    target = draw(st.one_of(st.integers(1001, 1024), st.integers(-1073, -961)))
    return case, target - e


@settings(max_examples=examples(1000))
@given(_scaled_to_an_end(), st.sampled_from(list(BACKENDS)))
def test_accurate_is_bit_identical_under_exact_power_of_two_scaling(scaled, backend):
    case, k = scaled
    moved = _exact_scaling(case, k)
    if moved is None:
        return
    # Correct rounding makes t a function of the exact root, which scaling keeps.
    assert BACKENDS[backend](*moved, method="accurate") == BACKENDS[backend](*case, method="accurate")


@settings(max_examples=examples(1000))
@given(_scaled_to_an_end())
def test_fast_is_within_8_ulps_after_scaling_to_either_end(scaled):
    case, k = scaled
    moved = _exact_scaling(case, k)
    if moved is None:
        return
    t = inverse(*moved, method="fast")
    assert 0.0 <= t <= 1.0 and oracle.within_ulps(*moved, t, 8)


# --- hand-worked cases -------------------------------------------------------

@pytest.mark.parametrize("method", ["fast", "accurate"])
@pytest.mark.parametrize("backend", list(BACKENDS))
def test_the_reported_failures(method, backend):
    solve = BACKENDS[backend]
    assert solve(-1e300, 0.0, 0.01, 0.02, 0.005, method=method) == pytest.approx(0.3522011287389576, rel=1e-15)
    assert solve(0.0, 0.01, 0.02, 1e300, 0.015, method=method) == pytest.approx(0.6477988712610423, rel=1e-15)
    # y - x1 tiny against the span: the exact root is a normal double.
    assert solve(0.0, 0.0, 1e300, 1e300, 1e-30, method=method) == pytest.approx(5.773502691896258e-166, rel=1e-15)
    if method == "accurate":
        assert solve(-1e300, 0.0, 0.01, 0.02, 0.005, method=method) == oracle.expected(
            -1e300, 0.0, 0.01, 0.02, 0.005)


def test_ties_round_to_even():
    # P(t) = 2t: y = 2^-1074 puts the root at 2^-1075, halfway between 0 and 2^-1074.
    assert inverse(-2.0, 0.0, 2.0, 4.0, 5e-324) == 0.0
    assert inverse(-2.0, 0.0, 2.0, 4.0, 1.5e-323) == 1e-323          # 1.5 ulps -> even 2
    assert inverse(-1.0, 0.0, 1.0, 2.0, 5e-324) == 5e-324            # P(t) = t: exact


# --- the scalar route, the certificate's reach, Spline.inverse ----------------

def _mixed_cases():
    rng = np.random.default_rng(8)
    x, t0 = sample("unordered", examples(3000), rng)
    return np.hstack([whole_range(examples(5000), rng), adversarial(), np.vstack([x, paper.pchip(*x, t0)])])


def test_python_floats_give_the_array_route_bits():
    cases = _mixed_cases()
    assert cases.shape[1] >= examples(8000) + 800
    for method in ("fast", "accurate"):
        arrays = inverse(*cases, method=method)
        scalars = np.array([inverse(*c, method=method) for c in cases.T.tolist()])
        assert np.array_equal(arrays.view(np.int64), scalars.view(np.int64)), method


def _count_fallbacks(monkeypatch):
    calls = []
    for name in ("pchip_roots", "hermite_roots"):
        real = getattr(exact_roots, name)
        monkeypatch.setattr(exact_roots, name, lambda *a, real=real: calls.append(a[0].size) or real(*a))
    return calls


def _far_neighbours(n, rng):
    """Moderate segments with one neighbour 1e280..1e307 away (either side)."""
    x1 = rng.uniform(-1, 1, n)
    x2 = x1 + rng.uniform(1e-3, 1, n)
    far = 10.0 ** rng.uniform(280, 307, n)
    x0 = np.where(rng.random(n) < 0.5, x1 - far, x1 - rng.uniform(0, 1, n))
    x3 = np.where(x0 < x1 - 2, x2 + rng.uniform(0, 1, n), x2 + far)
    return np.vstack([x0, x1, x2, x3, x1 + rng.random(n) * (x2 - x1)])


def test_the_certificate_decides_ordinary_data(monkeypatch):
    # The exact fallback is for near-ties and extreme magnitudes: on random
    # and adversarial data, far neighbours included, and on Spline segments
    # (the Hermite form), the double-double certificate decides everything.
    calls = _count_fallbacks(monkeypatch)
    rng = np.random.default_rng(3)
    for distribution in ("unordered", "increasing"):
        x, t0 = sample(distribution, 20_000, rng)
        inverse(*x, paper.pchip(*x, t0))
    inverse(*adversarial())
    inverse(*_far_neighbours(5000, rng))
    keys = np.cumsum(rng.uniform(0.01, 1.0, 200))
    for curve in (Spline(keys), Spline(keys, knots=np.cumsum(rng.uniform(0.1, 2.0, 200))),
                  Spline(keys[::-1]), Spline(keys, log=True)):
        curve.inverse(rng.uniform(keys[0] - 1, keys[-1] + 1, 5000))
    assert sum(calls) == 0


@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_hermite_conventions(method):
    def solve(*args):
        with np.errstate(all="ignore"):
            t = solver.inverse_hermite_on(NUMPY, *(np.array([v], dtype=float) for v in args), method=method)
        assert t.dtype == np.float64
        return float(t[0])
    assert solve(1.0, 1.0, 0.0, 0.0, 1.0) == 0.5                   # x1 == x2, as in the paper
    assert solve(1.0, 2.0, 1.0, 1.0, 0.5) == 0.0 and solve(1.0, 2.0, 1.0, 1.0, 3.0) == 1.0
    assert solve(2.0, 1.0, -1.0, -1.0, 3.0) == 0.0 and solve(2.0, 1.0, -1.0, -1.0, 0.0) == 1.0
    for nan_at in range(5):
        args = [1.0, 2.0, 1.0, 1.0, 1.5]
        args[nan_at] = math.nan
        assert math.isnan(solve(*args))
    assert solve(0.0, 2.0, 2.0, 2.0, 0.5) == 0.25                  # linear: t = y / 2


def test_the_fallback_settles_what_the_certificate_cannot(monkeypatch):
    calls = []
    real = exact_roots.pchip_roots
    monkeypatch.setattr(exact_roots, "pchip_roots", lambda *a: calls.append(a[0].size) or real(*a))
    assert inverse(-2.0, 0.0, 2.0, 4.0, 5e-324) == 0.0              # an exact tie
    assert sum(calls) == 1


def _monotone_curves():
    rng = np.random.default_rng(11)
    for _ in range(12):
        n = int(rng.integers(2, 9))
        steps = rng.uniform(0, 1, n - 1) * 10.0 ** rng.uniform(-300, 300, n - 1)
        steps[rng.random(n - 1) < 0.2] = 0.0
        keys = np.cumsum(np.concatenate([[rng.normal() * 10.0 ** rng.uniform(-5, 5)], steps]))
        if not np.all(np.isfinite(keys)) or keys[-1] == keys[0]:
            continue
        knots = np.cumsum(rng.uniform(0.01, 3.0, n))
        yield Spline(keys)
        yield Spline(-keys, knots=knots)
        if keys[0] > 0:
            yield Spline(keys, log=True)


def test_spline_inverse_is_correctly_rounded_segment_by_segment():
    rng = np.random.default_rng(12)
    checked = 0
    for curve in _monotone_curves():
        tables = curve.inverse_tables
        lo, hi = sorted((curve.values[0], curve.values[-1]))
        y = np.concatenate([rng.uniform(lo, hi, 60), curve.values])
        k, t = curve.locate(y)
        w = np.log(y) if curve.log else y
        for ki, ti, wi in zip(k.tolist(), t.tolist(), w.tolist()):
            if tables.keys[ki] == tables.keys[ki + 1]:
                continue                                   # a plateau: its first u
            assert oracle.is_correctly_rounded_hermite(
                tables.keys[ki], tables.keys[ki + 1], tables.m_left[ki], tables.m_right[ki], wi, ti)
            checked += 1
        u = curve.inverse(y)
        assert np.array_equal(u, np.where(np.isnan(t), np.nan, (
            tables.knots[k] + t if curve.uniform else tables.knots[k] + tables.steps[k] * t)))
    assert checked > 500


def test_fast_near_the_middle_with_large_neighbour_steps():
    # t* near 1/2 (ulp 2^-54) where p' is smallest (both tangent ratios near 2):
    # the double-evaluated Halley iterate alone was up to 12 ulps off here.
    rng = np.random.default_rng(21)
    n = 3000
    x1 = rng.uniform(-1, 1, n)
    x2 = x1 + rng.uniform(0.01, 5, n)
    x0, x3 = x1 - 10.0 ** rng.uniform(0, 10, n), x2 + 10.0 ** rng.uniform(0, 10, n)
    cases = np.vstack([x0, x1, x2, x3, x1 + rng.uniform(0.3, 0.7, n) * (x2 - x1)])
    cases = np.hstack([cases, np.array([
        [-30766599.897375472, -0.0017500498767066648, 0.08786659086056246, 5425904505.8624115,
         0.04299341621158793],
        [-100083489.04063194, 0.04070238959305572, 4.326280403357616, 568.7964156236769,
         2.176314673043268]]).T])
    for backend in BACKENDS:
        t = (inverse(*cases, method="fast") if backend == "numpy"
             else np.asarray(pj.inverse(*cases, method="fast")))
        bad = [c for c, ti in zip(cases.T.tolist(), t.tolist()) if not oracle.within_ulps(*c, ti, 8)]
        assert not bad, (backend, bad[:3])


def test_spline_fast_with_steep_knot_tangents():
    # Fritsch-Butland tangents reach 3 times the secant: the cases a new user
    # found (t off by 3e-3 and 2e-7) must now be within 8 ulps.
    for knots, y in (([0.0, 0.999, 1.0], 0.008990654532726636), ([0.0, 0.99, 1.0], 0.08765796289814491),
                     ([0.0, 1 - 1e-8, 1.0], 1e-6)):
        curve = Spline([0.0, 1.0, 2.0], knots=knots)
        k, t = curve.locate(y, method="fast")
        tables = curve.inverse_tables
        args = (tables.keys[k], tables.keys[k + 1], tables.m_left[k], tables.m_right[k], y)
        assert oracle.within_ulps_hermite(*(float(np.ravel(v)[0]) for v in args), float(t), 8)
    curve = Spline([0.0, 1.0, 2.0, 3.0], knots=[0.0, 1e-8, 1.0, 1.0 + 1e-8])
    assert curve.inverse(1.5000000001, method="fast") == curve.inverse(1.5000000001)


def test_hermite_fast_near_the_middle():
    # The same family as above in the Hermite form (Spline's), with both
    # tangent ratios just below 2: fast's polish is what keeps it within 8 ulps.
    rng = np.random.default_rng(22)
    n = 3000
    x1 = rng.uniform(-1, 1, n)
    x2 = x1 + rng.uniform(0.01, 5, n)
    d1 = x2 - x1
    m1, m2 = d1 * (2.0 - 10.0 ** rng.uniform(-12, -1, n)), d1 * (2.0 - 10.0 ** rng.uniform(-12, -1, n))
    y = x1 + rng.uniform(0.3, 0.7, n) * d1
    with np.errstate(all="ignore"):
        t = solver.inverse_hermite_on(NUMPY, x1, x2, m1, m2, y, method="fast")
    bad = [c for c, ti in zip(np.vstack([x1, x2, m1, m2, y]).T.tolist(), t.tolist())
           if not oracle.within_ulps_hermite(*c, ti, 8)]
    assert not bad, bad[:3]


def _curved_near_ties(rng, n=40):
    """Curved segments with y = P(m) rounded, m a midpoint between doubles next
    to the root of P = 0: keys -2^k, 2^k (the root near t = 1/2, where
    |P(m)| ~ 2^(k-53) and so ulp(y) ~ 2^-53 ulps of t times P'), so that the
    exact root of y lies within about 2^-54 ulps of m."""
    from fractions import Fraction
    for _ in range(n):
        k = int(rng.integers(-400, 400))
        x1, x2 = -(2.0 ** k), 2.0 ** k
        x0 = x1 - math.ldexp(rng.uniform(0.2, 5.0), k)
        x3 = x2 + math.ldexp(rng.uniform(0.2, 5.0), k)
        F = [Fraction(v) for v in (x0, x1, x2, x3)]
        d0, d1, d2 = F[1] - F[0], F[2] - F[1], F[3] - F[2]
        m1, m2 = 2 * d0 * d1 / (d0 + d1), 2 * d1 * d2 / (d1 + d2)
        A, B = m1 + m2 - 2 * d1, 3 * d1 - 2 * m1 - m2

        def P(t):
            return F[1] + t * (m1 + t * (B + t * A))

        lo, hi = 0.0, 1.0                 # bisect P = 0 on the doubles
        while math.nextafter(lo, 2.0) < hi:
            mid = 0.5 * (lo + hi)
            mid = mid if lo < mid < hi else math.nextafter(lo, 2.0)
            lo, hi = (mid, hi) if P(Fraction(mid)) < 0 else (lo, mid)
        for shift in range(-3, 4):
            a = lo
            for _ in range(abs(shift)):
                a = math.nextafter(a, 2.0 if shift > 0 else -1.0)
            midpoint = (Fraction(a) + Fraction(math.nextafter(a, 2.0))) / 2
            yield (x0, x1, x2, x3, float(P(midpoint)))


def _ties_and_near_ties():
    """Segments whose exact root is a midpoint between two doubles, or within
    j 2^-53 ulps of one: linear keys -2^k, 2^k (neighbours at +-3 2^k) give
    t* = 1/2 + y / 2^(k+1), so y = j 2^(k-53) (j odd, y > 0) or j 2^(k-54)
    (y < 0) is an exact tie, and the doubles next to y near-ties on either
    side of the midpoint; then :func:`_curved_near_ties`."""
    for k in (60, 200, -300):
        keys = [-3.0 * 2.0 ** k, -(2.0 ** k), 2.0 ** k, 3.0 * 2.0 ** k]
        for j in (1, 3, -1, -3, 12345, -777777, 2 ** 40 + 1):
            tie = math.ldexp(j, k - 53) if j > 0 else math.ldexp(j, k - 54)
            for y in (tie, math.nextafter(tie, math.inf), math.nextafter(tie, -math.inf)):
                yield (*keys, y)
                yield (*(-v for v in reversed(keys)), -y)
    yield from _curved_near_ties(np.random.default_rng(31))


@pytest.mark.parametrize("method_backend", ["numpy", "scalar", "jax"])
def test_ties_and_near_ties_are_rounded_exactly(method_backend):
    # The certificate must leave every such case to the exact fallback (the
    # double-double Newton step can land on either neighbour there), and the
    # fallback rounds ties to even.
    cases = np.array(list(_ties_and_near_ties())).T
    if method_backend == "numpy":
        got = inverse(*cases)
    elif method_backend == "scalar":
        got = np.array([inverse(*c) for c in cases.T.tolist()])
    else:
        got = np.asarray(pj.inverse(*cases))
    wrong = [(c, t) for c, t in zip(cases.T.tolist(), got.tolist()) if not oracle.is_correctly_rounded(*c, t)]
    assert not wrong, wrong[:3]
    assert sum(oracle.is_tie(*c) for c in cases.T.tolist()) == 21    # exact ties (the mirrored y > 0 lands on doubles)


def test_the_certificate_leaves_near_ties_to_the_fallback(monkeypatch):
    # Within about 2^-54 ulps of a midpoint no double-double residual can
    # decide the rounding: a certificate that decides one there has lost its
    # error bound.
    calls = _count_fallbacks(monkeypatch)
    cases = np.array(list(_curved_near_ties(np.random.default_rng(32)))).T
    inverse(*cases)
    assert sum(calls) == cases.shape[1]


# --- the exact fallback called directly: the solver's conventions on special values ---------

SPECIAL = [math.nan, -math.inf, math.inf, -0.0, 0.0, 5e-324, -5e-324, 0.25, 1.0, -2.0, 3.0, 1e308, -1e308]


def _same(a, b):
    return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1.0, a) == math.copysign(1.0, b))


def test_the_exact_fallback_follows_the_solvers_conventions_on_special_values():
    """``pchip.exact_roots`` is public: called with NaN, infinities, signed zeros, subnormals or a
    y outside the segment, its root is the solver's (whose conventions are its own code), on both
    grids, and an infinite neighbour gives the tangent's limit as in the solver."""
    rng = np.random.default_rng(33)
    rows = rng.choice(len(SPECIAL), size=(6000, 5))
    rows[:2000, 0] = rng.choice([1, 2], 2000)            # infinite neighbours, finite segments
    rows[:2000, 1:4] = rng.choice([5, 7, 8, 9, 10], (2000, 3))
    rows[:1000, 3] = rng.choice([1, 2], 1000)
    cases = np.array(SPECIAL)[rows].T
    with np.errstate(over="ignore"):
        cases32 = cases.astype(np.float32)
    want, want32 = inverse(*cases, method="accurate"), inverse(*cases32, method="accurate")
    for row, row32, t, t32 in zip(cases.T.tolist(), cases32.T.tolist(), want.tolist(), want32.tolist()):
        assert _same(exact_roots.pchip_root(*row), t), (row, t)
        assert _same(float(exact_roots.pchip_roots32(*(np.array([v]) for v in row32), np.array([0.5]))[0]),
                     t32), (row32, t32)
    # the array wrappers (built at import; built again here, so that the test sees their code as it is)
    start = np.full(cases.shape[1], 0.5)
    for grid, rows, expected in ((exact_roots.DOUBLE, cases, want), (exact_roots.SINGLE, cases32, want32)):
        got = exact_roots._vectorised(exact_roots.pchip_root, grid)(*rows, start)
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert np.array_equal(got, expected, equal_nan=True)
    # a Hermite segment: y at or beyond an end gives that end (0 or 1), equal ends 1/2, whatever the
    # tangents (but a NaN one); strictly inside, an infinite tangent gives NaN
    for x1, x2, y, end in ((0.0, 1.0, 0.5, None), (1.0, 0.0, 0.5, None), (0.0, 1.0, -1.0, 0.0),
                           (0.0, 1.0, 2.0, 1.0), (1.0, 0.0, 1.0, 0.0), (1.0, 0.0, -3.0, 1.0), (1.0, 1.0, 1.0, 0.5)):
        for m in (math.inf, -math.inf):
            assert _same(exact_roots.hermite_root(x1, x2, m, 0.0, y), math.nan if end is None else end)
            assert _same(exact_roots.hermite_root(x1, x2, 0.0, m, y), math.nan if end is None else end)
        assert math.isnan(exact_roots.hermite_root(x1, x2, math.nan, 0.0, y))
        assert math.isnan(exact_roots.hermite_root(x1, x2, 0.0, 0.0, math.nan))
    for p1x, p2x, x in ((0.25, 0.75, math.nan), (0.25, 0.75, -0.0), (0.25, 0.75, -1.0), (0.25, 0.75, 1.0),
                        (0.25, 0.75, 2.0), (math.nan, 0.5, 0.5), (0.5, math.nan, 0.5)):
        want = 0.0 if x <= 0 else (1.0 if x >= 1 else math.nan)
        assert _same(exact_roots.bezier_root(p1x, p2x, x), want), (p1x, p2x, x)


def _ulps_apart(a, b):
    """Distance in ulps between arrays of one float dtype (NaN to NaN: 0; NaN to a number: huge)."""
    from pchip._core.bits import ordered
    from pchip._core.formats import FLOAT32, FLOAT64
    fmt = FLOAT64 if a.dtype == np.float64 else FLOAT32
    apart = np.abs(ordered(a, fmt).astype(np.int64) - ordered(b, fmt).astype(np.int64))
    return np.where(np.isnan(a) & np.isnan(b), 0, np.where(np.isfinite(a) & np.isfinite(b), apart, 2 ** 62))


def test_fast_keeps_its_contract_beside_accurate_on_a_mixed_sample():
    """``fast`` within 8 ulps of ``accurate`` (float64 keys and Hermite segments) and 2 float32 ulps
    (float32 keys, NumPy and the float32 kernel), on the sample scripts/mutation_solver_effects.py
    found candidate mutants breaking that the smaller samples above let pass; ``accurate`` is
    certified, so it stands for the exact root here (the oracle checks it elsewhere)."""
    from pchip import inverse_hermite
    from pchip._core import inversions
    from pchip._core.backends.interpreted import NUMPY32
    rng = np.random.default_rng(2027)
    n = 4000
    keys = np.hstack([whole_range(n, rng), adversarial(rounds=10)])
    with np.errstate(all="ignore"):
        assert _ulps_apart(inverse(*keys, method="fast"), inverse(*keys)).max() <= 8
        x1 = rng.uniform(-4, 4, n)
        x2 = x1 + rng.uniform(1e-3, 4, n)
        d = x2 - x1
        segment = (x1, x2, d * rng.choice([0.0, 0.5, 1.0, 2.0, 2.9], n), d * rng.choice([0.0, 1.0, 2.5], n),
                   x1 + d * rng.random(n))
        assert _ulps_apart(inverse_hermite(*segment, method="fast"), inverse_hermite(*segment)).max() <= 8
        keys32 = np.sort(rng.uniform(-1, 1, (4, n)), axis=0).astype(np.float32)
        y32 = (keys32[1] + (keys32[2] - keys32[1]) * rng.random(n)).astype(np.float32)
        accurate32 = inverse(*keys32, y32)
        assert _ulps_apart(inverse(*keys32, y32, method="fast"), accurate32).max() <= 2
        for accurate in (True, False):
            kernel = inversions.pchip_encoded_direct(NUMPY32, *keys32, y32, accurate)
            decided = ~(kernel <= -1)
            assert decided.mean() > 0.99
            assert _ulps_apart(kernel[decided], accurate32[decided]).max() <= (0 if accurate else 2)
