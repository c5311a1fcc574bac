"""pchip.study.ground_truth: the mpmath ground truth against known cases."""
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp

from pchip import paper
from pchip.study import ground_truth


def test_linear_segment_is_inverted_exactly():
    # Equal steps: m1 = m2 = d and PCHIP is the straight line 1 + t.
    t = ground_truth.inverse_exact(0.0, 1.0, 2.0, 3.0, 1.5)
    assert t == mpmath.mpf("0.5")
    assert ground_truth.pchip_exact(0.0, 1.0, 2.0, 3.0, 0.25) == mpmath.mpf("1.25")


def test_forward_exact_matches_rational_arithmetic():
    x = (0.0, 1.0, 3.0, 4.0)
    m1 = sp.Rational(2) / (1 + sp.Rational(1, 2))
    t = sp.Rational(3, 10)
    exact = ((2 * t**3 - 3 * t**2 + 1) * 1 + (-2 * t**3 + 3 * t**2) * 3
             + (t**3 - 2 * t**2 + t) * m1 + (t**3 - t**2) * m1)
    with mpmath.workdps(60):
        got = ground_truth.pchip_exact(*x, mpmath.mpf(3) / 10, dps=60)
        assert abs(got - mpmath.mpf(sp.N(exact, 70))) < mpmath.mpf(10) ** -55


def test_inverse_exact_agrees_with_sympy_root():
    x0, x1, x2, x3 = 0.1, 0.7, 0.8, 0.35   # flat end at x2 (d1 d2 < 0)
    y = paper.pchip(x0, x1, x2, x3, 0.9)
    t = ground_truth.inverse_exact(x0, x1, x2, x3, y)
    X = [sp.Rational(v) for v in (x0, x1, x2, x3, y)]
    d0, d1 = X[1] - X[0], X[2] - X[1]
    m1 = 2 / (1 / d0 + 1 / d1)
    T = sp.symbols("T")
    P = ((2 * T**3 - 3 * T**2 + 1) * X[1] + (-2 * T**3 + 3 * T**2) * X[2]
         + (T**3 - 2 * T**2 + T) * m1 - X[4])
    root = sp.nsolve(P, T, 0.9, prec=60)
    with mpmath.workdps(60):
        assert abs(t - mpmath.mpf(str(root))) < mpmath.mpf(10) ** -45


def test_forty_digits_and_global_precision_untouched():
    before = mpmath.mp.dps
    x = (0.2, 0.5, 0.9, 1.7, 0.61)
    t60 = ground_truth.inverse_exact(*x, dps=60)
    t90 = ground_truth.inverse_exact(*x, dps=90)
    assert mpmath.mp.dps == before
    with mpmath.workdps(90):
        assert abs(t60 - t90) < mpmath.mpf(10) ** -40 * abs(t90)


def test_conventions():
    assert ground_truth.inverse_exact(0.0, 1.0, 1.0, 2.0, 1.0) == mpmath.mpf("0.5")
    assert ground_truth.inverse_exact(0.0, 1.0, 2.0, 3.0, -5.0) == 0
    assert ground_truth.inverse_exact(0.0, 1.0, 2.0, 3.0, 5.0) == 1
    assert mpmath.isnan(ground_truth.inverse_exact(0.0, 1.0, 2.0, 3.0, float("nan")))
    # decreasing segment
    t = ground_truth.inverse_exact(3.0, 2.0, 1.0, 0.0, 1.5)
    assert t == mpmath.mpf("0.5")


def test_tiny_root_near_flat_end():
    # m1 = 0 (d0 d1 < 0): P(t) - x1 ~ B t^2, so y = x1 + 1e-30 has t ~ 1e-15.
    x0, x1, x2, x3 = 1.0, 0.0, 1.0, 2.0
    t = ground_truth.inverse_exact(x0, x1, x2, x3, 1e-30)
    with mpmath.workdps(60):
        assert abs(ground_truth.pchip_exact(x0, x1, x2, x3, t) - mpmath.mpf(1e-30)) < mpmath.mpf(10) ** -70
    assert 0 < t < 1e-14


def test_ulp_error():
    assert ground_truth.ulp_error(0.5, mpmath.mpf("0.5")) == 0.0
    assert ground_truth.ulp_error(np.nextafter(0.5, 1.0), mpmath.mpf("0.5")) == pytest.approx(1.0)
    assert math.isnan(ground_truth.ulp_error(0.5, mpmath.mpf("nan")))


def _ulps_fraction(t, t_exact, spacing):
    """The expected error, independently: rational arithmetic on exact values."""
    return float(abs(Fraction(t) - t_exact) / spacing)


def test_ulp_error_is_not_rounded_to_an_integer():
    # fl(1/3) = 1/3 - 1/(3 * 2^54); 1/3 is in [1/4, 1/2): spacing 2^-54.
    with mpmath.workdps(60):
        third = mpmath.mpf(1) / 3
    before = mpmath.mp.dps
    got = ground_truth.ulp_error(1 / 3, third)
    assert mpmath.mp.dps == before
    expected = _ulps_fraction(1 / 3, Fraction(1, 3), Fraction(1, 2**54))
    assert expected == pytest.approx(1 / 3, rel=1e-15)
    assert got == pytest.approx(expected, rel=1e-14)
    # the same through ulp_errors, and for a decimal string parsed at the working precision
    assert ground_truth.ulp_errors(np.array([1 / 3]), np.array([third], dtype=object))[0] == pytest.approx(expected, rel=1e-14)
    assert ground_truth.ulp_error(0.1, "0.1") == pytest.approx(
        _ulps_fraction(0.1, Fraction(1, 10), Fraction(1, 2**56)), rel=1e-14)


def test_ulp_error_at_a_power_of_two():
    below = np.nextafter(1.0, 0.0)                 # 1 - 2^-53
    with mpmath.workdps(60):
        just_below = 1 - mpmath.ldexp(1, -60)      # in [1/2, 1): spacing 2^-53
        just_above = 1 + mpmath.ldexp(1, -60)      # in [1, 2): spacing 2^-52
    lo, hi = Fraction(1, 2**53), Fraction(1, 2**52)
    tb, ta = 1 - Fraction(1, 2**60), 1 + Fraction(1, 2**60)
    # t* just below 1 rounds to 1, but its binade is [1/2, 1): spacing below.
    assert ground_truth.ulp_error(1.0, just_below) == pytest.approx(_ulps_fraction(1.0, tb, lo), rel=1e-14)
    assert ground_truth.ulp_error(1.0, just_below) == pytest.approx(2.0**-7, rel=1e-14)
    assert ground_truth.ulp_error(below, just_below) == pytest.approx(_ulps_fraction(below, tb, lo), rel=1e-14)
    assert ground_truth.ulp_error(1.0, just_above) == pytest.approx(_ulps_fraction(1.0, ta, hi), rel=1e-14)
    # the double below 1 is not nearest t* = 1 + 2^-60: more than half an ulp
    assert ground_truth.ulp_error(below, just_above) == pytest.approx(_ulps_fraction(below, ta, hi), rel=1e-14)
    assert ground_truth.ulp_error(below, just_above) > 0.5
    # t* exactly 1 is in [1, 2): spacing above
    assert ground_truth.ulp_error(below, mpmath.mpf(1)) == 0.5
    assert ground_truth.ulp_error(1.0 + 2.0**-51, mpmath.mpf(1)) == 2.0
    assert ground_truth.ulp_error(2.0, mpmath.mpf(1)) == 2.0**52


def test_ulp_error_subnormal_and_zero():
    tiny = 2.0**-1074
    with mpmath.workdps(60):
        third_tiny = mpmath.ldexp(mpmath.mpf(1) / 3, -1074)    # 2^-1074 / 3, subnormal
        near_min_normal = mpmath.ldexp(1, -1022) + mpmath.ldexp(1, -1080)
        above_half_tiny = mpmath.ldexp(1, -1075) + mpmath.ldexp(1, -1100)
    spacing = Fraction(1, 2**1074)
    assert ground_truth.ulp_error(0.0, third_tiny) == pytest.approx(1 / 3, rel=1e-14)
    assert ground_truth.ulp_error(tiny, third_tiny) == pytest.approx(
        _ulps_fraction(tiny, Fraction(1, 3 * 2**1074), spacing), rel=1e-14)
    assert ground_truth.ulp_error(2.0**-1022, near_min_normal) == pytest.approx(2.0**-6, rel=1e-14)
    assert ground_truth.ulp_error(tiny, above_half_tiny) == 0.5 - 2.0**-26
    assert ground_truth.ulp_error(0.0, above_half_tiny) == 0.5 + 2.0**-26
    # t* = 0: spacing 2^-1074
    assert ground_truth.ulp_error(0.0, mpmath.mpf(0)) == 0.0
    assert ground_truth.ulp_error(tiny, mpmath.mpf(0)) == 1.0
    assert ground_truth.ulp_error(-3 * tiny, 0.0) == 3.0


def test_ulp_error_nan_and_inf():
    assert math.isnan(ground_truth.ulp_error(float("nan"), mpmath.mpf("0.5")))
    assert math.isnan(ground_truth.ulp_error(float("nan"), mpmath.mpf("nan")))
    assert math.isnan(ground_truth.ulp_error(0.5, mpmath.inf))
    assert ground_truth.ulp_error(float("inf"), mpmath.mpf("0.5")) == math.inf
    e = ground_truth.ulp_errors(np.array([0.5, np.nan, 0.5]),
                             np.array([mpmath.mpf("0.5"), mpmath.mpf("0.5"), mpmath.mpf("nan")], dtype=object))
    assert e[0] == 0.0 and np.isnan(e[1]) and np.isnan(e[2])


def test_ulp_errors_are_fractional_on_a_random_sample():
    rng = np.random.default_rng(11)
    x = rng.uniform(0.0, 1.0, size=(4, 200))
    y = paper.pchip(*x, rng.uniform(0.0, 1.0, 200))
    exact = ground_truth.inverse_exact_array(*x, y)
    t = np.array([float(v) for v in exact])            # rounded (to nearest, off the subnormals)
    before = mpmath.mp.dps
    e = ground_truth.ulp_errors(t, exact)
    assert mpmath.mp.dps == before
    assert e.shape == (200,)
    assert np.all(e <= 0.5)                            # rounded to nearest: within half an ulp
    assert np.mean(e != np.round(e)) > 0.9             # not integers
    assert len(np.unique(e)) > 150
    # against rational arithmetic on a few of them
    for i in range(0, 200, 37):
        te = exact[i]
        with mpmath.workdps(60):
            m, ex = mpmath.frexp(te)                   # te = m 2^ex, 1/2 <= m < 1
        q = Fraction(int(mpmath.ldexp(m, 300)), 2**300) * Fraction(2) ** int(ex)   # m has < 300 bits
        spacing = Fraction(2) ** (int(ex) - 1 - 52)
        assert e[i] == pytest.approx(_ulps_fraction(t[i], q, spacing), rel=1e-12, abs=1e-40)
