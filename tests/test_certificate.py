"""The one certified core: its hard cases, and the compiled kernel's bits.

* The certificate's bound is derived and checked in ``tests/test_bound.py``.
* ``pchip/_core/hard_cases.json`` (written by ``scripts/make_hard_cases.py``
  from the independent oracle) is answered exactly on every route: the
  compiled ufuncs, the compiled scalar calls, interpreted NumPy and JAX.
* The compiled kernel gives the interpreted backend's bits, ``fast`` too.
"""
import json
import math
from importlib import resources

import numpy as np
import pytest

import pchip
from pchip import CubicBezier, solver
from pchip._core import compiled
from pchip.backend import NUMPY

import fraction_oracle as oracle

CASES = json.loads(resources.files("pchip._core").joinpath("hard_cases.json").read_text())


def columns(rows):
    values = np.array([[float.fromhex(v) for v in row] for row in rows])
    return [values[:, i] for i in range(values.shape[1] - 1)], values[:, -1]


def same_bits(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.array_equal(a, b) or np.array_equal(np.isnan(a), np.isnan(b)) and np.array_equal(
        a[~np.isnan(a)], b[~np.isnan(b)])


@pytest.fixture(params=["compiled", "interpreted"])
def route(request, monkeypatch):
    if request.param == "interpreted":
        monkeypatch.setattr(compiled, "AVAILABLE", False)
    return request.param


@pytest.mark.parametrize("family, invert, within_ulps, every", [
    ("pchip", pchip.inverse, oracle.within_ulps, 5),
    ("hermite", pchip.inverse_hermite, oracle.within_ulps_hermite, 3),
])
def test_hard_segment_cases(route, family, invert, within_ulps, every):
    """accurate: the oracle's answer on arrays and on Python floats; fast: within 8 ulps."""
    args, want = columns(CASES[family])
    assert same_bits(invert(*args), want)
    assert all(invert(*(float(a[i]) for a in args)) == want[i] for i in range(0, want.size, 7))
    fast = invert(*args, method="fast")
    assert all(within_ulps(*(float(a[i]) for a in args), float(fast[i]), 8) for i in range(0, want.size, every))


def test_hard_bezier_cases(route):
    (p1x, p2x, x), want = columns(CASES["bezier"])
    assert same_bits(CubicBezier(p1x, 0.0, p2x, 1.0).parameter(x), want)
    assert all(CubicBezier(p1x[i], 0.0, p2x[i], 1.0).parameter(x[i]) == want[i] for i in range(0, want.size, 5))


def test_hard_cases_in_jax():
    jax = pytest.importorskip("jax")
    import pchip.jax as pj
    with jax.enable_x64(True):
        args, want = columns(CASES["pchip"])
        assert same_bits(np.asarray(pj.inverse(*args)), want)
        args, want = columns(CASES["hermite"])
        assert same_bits(np.asarray(pj.inverse_hermite(*args)), want)
        (p1x, p2x, x), want = columns(CASES["bezier"])
        assert same_bits(np.asarray(pj.bezier_parameter(p1x, p2x, x)), want)


@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_the_compiled_kernel_gives_the_interpreted_bits(method):
    rng = np.random.default_rng(19)
    n = 20000
    keys = np.sort(rng.standard_normal((n, 4)) * 10.0 ** rng.uniform(-300, 300, (n, 1)), axis=1)
    keys[::7] = keys[::7, ::-1]                                   # decreasing segments too
    y = keys[:, 1] + (keys[:, 2] - keys[:, 1]) * rng.random(n) ** rng.integers(1, 40, n)
    with np.errstate(all="ignore"):
        interpreted = solver.inverse_on(NUMPY, *keys.T, y, method=method)
        d = keys[:, 2] - keys[:, 1]
        m1, m2 = d * rng.uniform(0, 3, n), d * rng.uniform(0, 3, n)
        interpreted_h = solver.inverse_hermite_on(NUMPY, keys[:, 1], keys[:, 2], m1, m2, y, method=method)
    ok = np.isfinite(d)
    assert same_bits(pchip.inverse(*keys.T, y, method=method), interpreted)
    assert same_bits(pchip.inverse_hermite(keys[ok, 1], keys[ok, 2], m1[ok], m2[ok], y[ok], method=method),
                     interpreted_h[ok])


# --- the defects a new user's attack found (issue 19) --------------------------

def test_fast_hermite_on_a_steep_subnormal_segment():
    args = (-1.93e-322, -1.83e-322, 3e-323, 3e-323, -1.9e-322)
    want = oracle.expected_hermite(*args)
    for method in ("fast", "accurate"):
        assert pchip.inverse_hermite(*args, method=method) == want == 0.5


def test_the_monotone_tangent_check_is_exact():
    d = 1.7579544029403025
    m = 5.273863208820908                 # fl(m / d) = 3, but m > 3 d exactly
    from fractions import Fraction
    assert Fraction(m) > 3 * (Fraction(d / 2) - Fraction(-d / 2)) and m / d == 3.0
    with pytest.raises(ValueError, match="at most 3 times"):
        pchip.inverse_hermite(-d / 2, d / 2, m, m, 0.0)
    with pytest.raises(ValueError, match="at most 3 times"):
        pchip.inverse_hermite([-d / 2], [d / 2], [m], [m], [0.0])
    m_ok = math.nextafter(m, 0.0)
    while Fraction(m_ok) > 3 * Fraction(d):
        m_ok = math.nextafter(m_ok, 0.0)
    assert pchip.inverse_hermite(-d / 2, d / 2, m_ok, m_ok, 0.0) == 0.5


def test_spline_refuses_tangents_that_overflow():
    with pytest.raises(ValueError, match="overflow"):
        pchip.Spline([-1.7e308, 0.0, 1.7e308], knots=[0.0, 1.0, 2.0])


def test_the_default_spline_is_scale_free():
    keys = np.array([0.0, 1.0, 3.0, 10.0, 11.0])
    u = pchip.Spline(keys).inverse(2.5)
    assert pchip.Spline(keys * 2.0 ** 70).inverse(2.5 * 2.0 ** 70) == u
    assert pchip.Spline(keys * 2.0 ** -70).inverse(2.5 * 2.0 ** -70) == u
    # the paper's absolute thresholds, on request, are not
    paper = pchip.Spline(keys * 2.0 ** 70, paper_thresholds=True)
    assert paper.inverse(2.5 * 2.0 ** 70) != u
    assert pchip.Spline(keys, paper_thresholds=True).inverse(2.5) == u


def test_jax_gradient_at_a_subnormal_and_a_nan_target():
    jax = pytest.importorskip("jax")
    import pchip.jax as pj
    with jax.enable_x64(True):
        def f(y):
            return pj.inverse(-1.0, 0.0, 1.0, 2.0, y)
        assert float(jax.grad(f)(1e-310)) == 1.0
        assert math.isnan(float(jax.grad(f)(math.nan)))
        assert float(jax.grad(f)(0.5)) == 1.0


def test_import_pchip_does_not_load_numba_and_the_cache_names_its_sources(tmp_path):
    import subprocess
    import sys
    code = ("import sys, pchip\n"
            "print('numba' in sys.modules)\n"
            "pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5)\n"
            "from pchip._core import compiled\n"
            "print('numba' in sys.modules, compiled.cache_folder().parent)\n")
    env = dict(__import__("os").environ, PCHIP_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    before, after = out.stdout.splitlines()
    assert before == "False" and after == f"True {tmp_path}"
    (folder,) = tmp_path.glob("kernels-*")
    assert (folder / "pchip_kernels.py").exists()


def test_without_numba_the_interpreted_backends_answer(monkeypatch):
    monkeypatch.setattr(compiled, "AVAILABLE", False)
    assert pchip.inverse(0.0, 0.0, 1.0, 3.0, 0.25) == pytest.approx(0.425128, abs=1e-6)
    assert pchip.Spline([0.0, 1.0, 4.0, 9.0]).inverse(2.21875) == 1.5
    assert CubicBezier(0.0, 0.0, 1.0, 1.0).parameter(0.5) == 0.5


def test_a_nan_query_does_not_hide_an_undecided_one():
    s = pchip.Spline([-2.0, 0.0, 2.0, 4.0], knots=[0.0, 1.0, 2.0, 3.0], ends="flat")
    tie = 5e-324
    u = s.inverse(np.array([math.nan, tie, 1.0]))
    assert math.isnan(u[0])
    assert u[1] == s.inverse(tie) == 1.0 + oracle.expected_hermite(0.0, 2.0, *s.inverse_tables.m_left[1:2],
                                                                   *s.inverse_tables.m_right[1:2], tie)


def test_jax_spline_reads_subnormal_keys_and_targets():
    jax = pytest.importorskip("jax")
    with jax.enable_x64(True):
        s = pchip.Spline([1e-310, 2e-310, 3e-310])
        y = np.array([1.5e-310, 2.5e-310])
        assert np.array_equal(np.asarray(s.inverse(y, backend="jax")), s.inverse(y))
        z = pchip.Spline([0.0, 5e-324, 1e-323, 1e-300])
        assert np.asarray(z.inverse(np.array([5e-324]), backend="jax"))[0] == z.inverse(5e-324) == 1.0
        lp = pchip.Spline([1e-320, 1e-300], log=True)
        assert float(np.asarray(lp.inverse(np.array(1e-315), backend="jax"))) == pytest.approx(lp.inverse(1e-315),
                                                                                               rel=1e-13)


def test_a_forked_child_after_a_parallel_call_runs_serially():
    """In a fresh interpreter (no JAX, whose threads make any fork risky): the parent
    uses the thread pool, then forked workers invert the same arrays."""
    import subprocess
    import sys
    code = """
import multiprocessing, numpy as np, pchip
from pchip._core import compiled
n = compiled.PARALLEL_MIN * 2
keys = np.sort(np.random.default_rng(3).random((4, n)), axis=0)
y = 0.5 * (keys[1] + keys[2])
want = pchip.inverse(*keys, y)
with multiprocessing.get_context("fork").Pool(2) as pool:
    got = pool.starmap(pchip.inverse, [(*keys, y)] * 2, chunksize=1)
print(all(np.array_equal(g, want) for g in got))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stdout.strip() == "True", out.stderr


def test_broadcast_views_reach_the_kernel_as_copies(recwarn):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert pchip.inverse(0.0, 1.0, 2.0, 3.0, np.array([1.5]))[0] == 0.5
        assert pchip.inverse(np.zeros((1, 3)), 1.0, 2.0, 3.0, np.array([1.5, 1.25, 1.75])).shape == (1, 3)
        CubicBezier(0.2, 0.0, 0.4, 1.0).parameter(np.array([0.3]))


def test_knots_whose_weights_overflow_are_refused():
    with pytest.raises(ValueError, match="knots"):
        pchip.Spline([0.0, 1.0, 2.0], knots=[-1.7e308, 0.0, 1.7e308])


def _whole_range_steps(rng, n):
    """Positive steps of log-uniform magnitude over the whole double range, subnormals included."""
    return np.ldexp(rng.uniform(0.5, 1.0, n), rng.integers(-1074, 1023, n))


def test_the_harmonic_rule_on_equal_opposite_and_zero_slopes():
    """Eq. (3)-(4) where random slopes never land: equal slopes give that slope, a sign change or a
    zero gives 0 (monotone), and without the monotone rule a mean whose denominator cancels is 0;
    with SciPy's weights too, against the exact weighted harmonic mean (Fractions)."""
    from fractions import Fraction
    from itertools import product

    from pchip._core import tangents

    slopes = [3.0, -3.0, 1e-300, -1e-300, 2.5e300, 0.0, 0.75]
    pairs = np.array(list(product(slopes, slopes))).T
    for weights, monotone in product([None, (1.0, 2.0), (2.0, 1.0)], [True, False]):
        w = None if weights is None else tuple(np.full(pairs.shape[1], v) for v in weights)
        got = tangents.harmonic(np, pairs[0], pairs[1], monotone=monotone, weights=w)
        wp, wn = (Fraction(1), Fraction(1)) if weights is None else (Fraction(weights[0]), Fraction(weights[1]))
        for (a, b), m in zip(pairs.T.tolist(), got.tolist()):
            fa, fb = Fraction(a), Fraction(b)
            if a == 0 or b == 0 or (monotone and (a > 0) != (b > 0)) or wp / fa + wn / fb == 0:
                assert m == 0, (a, b, weights, monotone, m)
                continue
            want = (wp + wn) / (wp / fa + wn / fb)
            if abs(want) > Fraction(np.finfo(float).max):
                continue
            assert abs(Fraction(m) - want) <= 4 * Fraction(2) ** -53 * abs(want), (a, b, weights, monotone, m)
            if a == b:
                assert m == a, (a, weights, m)


def test_the_tangent_rule_agrees_in_every_arithmetic():
    """The harmonic rule, written once in pchip._core.tangents in four
    arithmetics: each agrees with the exact 2 d1 d / (d1 + d) (Fractions)."""
    from fractions import Fraction

    from pchip._core import tangents

    rng = np.random.default_rng(190)
    seg, other = _whole_range_steps(rng, 3000), _whole_range_steps(rng, 3000)
    other[::7] *= -1.0                                   # sign changes: 0 in every arithmetic
    m = tangents.harmonic(np, seg, other)
    for i in range(seg.size):
        d1, d = Fraction(float(seg[i])), Fraction(float(other[i]))
        want = 2 * d1 * d / (d1 + d) if d > 0 else Fraction(0)
        N, Q = tangents.exact(int(d1 * 2 ** 1074), int(d * 2 ** 1074), False)
        assert Fraction(N, Q) / 2 ** 1074 == want
        # double: a few roundings (q/p, a + b r, p / .); the result may be subnormal
        assert abs(Fraction(float(m[i])) - want) <= 3 * Fraction(2) ** -52 * want + Fraction(2) ** -1074
        if d > 0 and 2.0 ** -900 < seg[i] < 2.0 ** 900 and 2.0 ** -900 < other[i] < 2.0 ** 900:
            scale = 2.0 ** -math.frexp(float(seg[i]))[1]           # the certificate's normalised keys
            g, o = float(seg[i]) * scale, float(other[i]) * scale
            if o < 2.0 ** -900:
                continue
            hi, lo = tangents.double_double(NUMPY, (g, 0.0), (o, 0.0))
            exact_scaled = want * Fraction(scale)
            assert abs(Fraction(float(hi)) + Fraction(float(lo)) - exact_scaled) <= Fraction(2) ** -100 * exact_scaled
            alpha, _ = tangents.ratios(NUMPY, o / g, 0.0)
            assert abs(Fraction(float(alpha)) - exact_scaled / Fraction(g)) <= 4 * Fraction(2) ** -52 * 2


def test_the_spline_and_jax_tangents_take_extreme_steps():
    """Steps below 5.6e-309, whose reciprocals overflow, give the harmonic mean, not 0 or NaN; so do
    steps near the largest double."""
    keys = np.array([0.0, 1e-310, 4e-310, 6e-310, 7e-310])
    steps = np.diff(keys)
    from fractions import Fraction
    want = [float(2 * Fraction(a) * Fraction(b) / (Fraction(a) + Fraction(b))) for a, b in zip(steps[:-1], steps[1:])]
    s = pchip.Spline(keys)
    assert np.allclose(s.inverse_tables.m_left[1:], want, rtol=0, atol=2 * 2.0 ** -1074)
    # Steps near the top of the range, where 2 p overflowed in JAX's old form (XLA flushes
    # subnormals to zero, so JAX's derivatives read tiny steps as 0, as documented).
    _jax = pytest.importorskip("pchip._jax")
    big = pchip.Spline([-1.7e308, 0.0, 1.7e308])
    m = np.asarray(_jax._tangent(np.array([1.7e308]), np.array([1.7e308])))      # the tests run JAX in 64-bit mode
    assert m[0] == big.inverse_tables.m_left[1] == 1.7e308
