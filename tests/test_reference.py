"""pchip.reference: the mpmath ground truth against known cases."""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from pchip import paper, reference


def test_linear_segment_is_inverted_exactly():
    # Equal steps: m1 = m2 = d and PCHIP is the straight line 1 + t.
    t = reference.inverse_exact(0.0, 1.0, 2.0, 3.0, 1.5)
    assert t == mpmath.mpf("0.5")
    assert reference.pchip_exact(0.0, 1.0, 2.0, 3.0, 0.25) == mpmath.mpf("1.25")


def test_forward_exact_matches_rational_arithmetic():
    x = (0.0, 1.0, 3.0, 4.0)
    m1 = sp.Rational(2) / (1 + sp.Rational(1, 2))
    t = sp.Rational(3, 10)
    exact = ((2 * t**3 - 3 * t**2 + 1) * 1 + (-2 * t**3 + 3 * t**2) * 3
             + (t**3 - 2 * t**2 + t) * m1 + (t**3 - t**2) * m1)
    with mpmath.workdps(60):
        got = reference.pchip_exact(*x, mpmath.mpf(3) / 10, dps=60)
        assert abs(got - mpmath.mpf(sp.N(exact, 70))) < mpmath.mpf(10) ** -55


def test_inverse_exact_agrees_with_sympy_root():
    x0, x1, x2, x3 = 0.1, 0.7, 0.8, 0.35   # flat end at x2 (d1 d2 < 0)
    y = paper.pchip(x0, x1, x2, x3, 0.9)
    t = reference.inverse_exact(x0, x1, x2, x3, y)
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
    t60 = reference.inverse_exact(*x, dps=60)
    t90 = reference.inverse_exact(*x, dps=90)
    assert mpmath.mp.dps == before
    with mpmath.workdps(90):
        assert abs(t60 - t90) < mpmath.mpf(10) ** -40 * abs(t90)


def test_conventions():
    assert reference.inverse_exact(0.0, 1.0, 1.0, 2.0, 1.0) == mpmath.mpf("0.5")
    assert reference.inverse_exact(0.0, 1.0, 2.0, 3.0, -5.0) == 0
    assert reference.inverse_exact(0.0, 1.0, 2.0, 3.0, 5.0) == 1
    assert mpmath.isnan(reference.inverse_exact(0.0, 1.0, 2.0, 3.0, float("nan")))
    # decreasing segment
    t = reference.inverse_exact(3.0, 2.0, 1.0, 0.0, 1.5)
    assert t == mpmath.mpf("0.5")


def test_tiny_root_near_flat_end():
    # m1 = 0 (d0 d1 < 0): P(t) - x1 ~ B t^2, so y = x1 + 1e-30 has t ~ 1e-15.
    x0, x1, x2, x3 = 1.0, 0.0, 1.0, 2.0
    t = reference.inverse_exact(x0, x1, x2, x3, 1e-30)
    with mpmath.workdps(60):
        assert abs(reference.pchip_exact(x0, x1, x2, x3, t) - mpmath.mpf(1e-30)) < mpmath.mpf(10) ** -70
    assert 0 < t < 1e-14


def test_ulp_error():
    assert reference.ulp_error(0.5, mpmath.mpf("0.5")) == 0.0
    assert reference.ulp_error(np.nextafter(0.5, 1.0), mpmath.mpf("0.5")) == pytest.approx(1.0)
    assert math.isnan(reference.ulp_error(0.5, mpmath.mpf("nan")))
