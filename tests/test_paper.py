"""The paper mirror (pchip.paper) against plain, independent evaluations."""
import cmath
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pchip import paper
from pchip.study.sampling import sample

finite = st.floats(-1e3, 1e3, allow_nan=False)
unit = st.floats(0.0, 1.0)


def plain_tangent(d_prev, d_next):
    if d_prev * d_next < 0 or abs(d_prev) < 1e-20 or abs(d_next) < 1e-20:
        return 0.0
    den = 1.0 / d_prev + 1.0 / d_next
    return 0.0 if abs(den) < 1e-20 else 2.0 / den


def plain_pchip(x0, x1, x2, x3, t):
    m1 = plain_tangent(x1 - x0, x2 - x1)
    m2 = plain_tangent(x2 - x1, x3 - x2)
    return ((2 * t**3 - 3 * t**2 + 1) * x1 + (-2 * t**3 + 3 * t**2) * x2
            + (t**3 - 2 * t**2 + t) * m1 + (t**3 - t**2) * m2)


def plain_roots(A, B, C, D):
    """Eqs. (17)-(25) with Python's cmath: t1, t2, t3."""
    a0 = 9 * A * B * C - 27 * A * A * D - 2 * B**3
    a1 = 3 * A * C - B * B
    a2 = 2 ** (1 / 3)
    u0 = 1 / (6 * a2 * A)
    u1 = 2 * u0 * a1 / a2
    u2 = -a1 * a2 / (3 * A)
    u3 = (a0 + cmath.sqrt(a0 * a0 + 4 * a1**3)) ** (1 / 3)
    u4 = -B / (3 * A)
    s3 = 1j * math.sqrt(3)
    return (2 * u0 * u3 + u2 / u3 + u4,
            -u0 * u3 * (1 + s3) + u1 / u3 * (1 - s3) + u4,
            -u0 * u3 * (1 - s3) + u1 / u3 * (1 + s3) + u4)


@given(finite, finite, finite, finite, unit)
def test_pchip_matches_plain_evaluation(x0, x1, x2, x3, t):
    expected = plain_pchip(x0, x1, x2, x3, t)
    assert paper.pchip(x0, x1, x2, x3, t) == pytest.approx(expected, rel=1e-12, abs=1e-9)


def test_pchip_interpolates_and_is_monotone_on_random_segments():
    rng = np.random.default_rng(0)
    x, _ = sample("unordered", 2000, rng)
    t = np.linspace(0, 1, 201)[:, None]
    y = paper.pchip(*x, t)
    assert np.array_equal(y[0], x[1]) and np.array_equal(y[-1], x[2])
    d = np.diff(y, axis=0) * np.sign(x[2] - x[1])
    assert (d >= -1e-15).all()


def test_tangent_rules():
    assert paper.regular_tangent(1.0, 3.0) == 2.0
    assert paper.harmonic_tangent(1.0, 3.0) == pytest.approx(1.5)
    assert paper.harmonic_tangent(1.0, -3.0) == pytest.approx(3.0)    # sign change: no constraint
    assert paper.monotone_tangent(1.0, -3.0) == 0.0                   # Eq. (4)
    assert paper.monotone_tangent(0.0, 1.0) == 0.0                    # |d| < 1e-20
    assert paper.harmonic_tangent(1.0, -1.0 + 1e-30) == 0.0           # |Delta| < 1e-20
    assert paper.monotone_tangent(3e20, 3e20) == 0.0                  # the quirk: |Delta| < 1e-20


def test_cubic_coefficients_match_equations():
    x0, x1, x2, x3, y = 0.0, 1.0, 3.0, 4.0, 2.0
    m1, m2 = 2 / (1 / 1 + 1 / 2), 2 / (1 / 2 + 1 / 1)
    A, B, C, D = paper.cubic_coefficients(x0, x1, x2, x3, y)
    assert (A, B, C, D) == pytest.approx((2 * (x1 - x2) + m1 + m2, 3 * (x2 - x1) - 2 * m1 - m2, m1, x1 - y))


def test_poly1_and_poly2_branches():
    assert paper.poly1(0.0, 1.0) == 0.5
    assert paper.poly1(2.0, -1.0) == 0.5
    assert paper.poly1(1.0, 1.0) == -1.0
    assert paper.poly2(1.0, 0.0, -0.25) == 0.5                 # t^2 = 1/4
    assert paper.poly2(1.0, 0.0, 1.0) == -1.0                  # complex
    assert paper.poly2(1.0, -1.0, 0.25) == 0.5                 # double root
    assert paper.poly2(0.0, 2.0, -1.0) == 0.5                  # -> Poly1
    assert paper.poly2(1.0, -3.0, 2.0) == 1.0                  # roots 1, 2


def test_poly3_root_codes_and_values():
    t, code = paper.poly3(1.0, -6.0, 11.0, -6.0, return_root=True)  # roots 1, 2, 3
    assert code in (1, 2, 3) and t == pytest.approx(1.0, abs=1e-7)
    t, code = paper.poly3(0.0, 1.0, 0.0, -0.25, return_root=True)
    assert (t, code) == (0.5, 0)
    t, code = paper.poly3(1.0, 0.0, 0.0, -27.0, return_root=True)   # root 3 only
    assert (t, code) == (-1.0, -1)


def test_poly3_matches_plain_cardano_on_random_cases():
    rng = np.random.default_rng(1)
    x, t0 = sample("unordered", 500, rng)
    y = paper.pchip(*x, t0)
    A, B, C, D = paper.cubic_coefficients(*x, y)
    t, code = paper.poly3(A, B, C, D, return_root=True)
    for i in range(t.size):
        roots = plain_roots(A[i], B[i], C[i], D[i])
        assert code[i] in (1, 2, 3)
        assert t[i] == pytest.approx(roots[code[i] - 1].real, abs=1e-9)


def test_b1_restored_from_eq22():
    # b0 < 0 (three real roots): u3 is the cube root of a0 + i sqrt(-b0).
    A, B, C, D = 1.0, -6.0, 11.0, -6.0
    a0 = 9 * A * B * C - 27 * A * A * D - 2 * B**3
    a1 = 3 * A * C - B * B
    assert a0 * a0 + 4 * a1**3 < 0
    t, _ = paper.poly3(A, B, C, D, return_root=True)
    assert min(abs(t - r) for r in (1.0, 2.0, 3.0)) < 1e-9


def test_inverse_round_trip_on_a_known_segment():
    y = paper.pchip(0.0, 1.0, 3.0, 4.0, 0.3)
    assert paper.inv_pchip_poly3(0.0, 1.0, 3.0, 4.0, y) == pytest.approx(0.3, abs=1e-15)
    assert paper.inv_pchip_newton(0.0, 1.0, 3.0, 4.0, y) == pytest.approx(0.3, abs=1e-15)


def test_flat_segment_gives_one_half():
    assert paper.inv_pchip_poly3(0.0, 2.0, 2.0, 5.0, 2.0) == 0.5
    assert paper.inv_pchip_newton(0.0, 2.0, 2.0, 5.0, 2.0) == 0.5


def test_clamped_outputs_and_nan():
    assert paper.inv_pchip_poly3(0.0, 1.0, 2.0, 3.0, 10.0) in (0.0, 1.0)
    assert 0.0 <= paper.inv_pchip_newton(0.0, 1.0, 2.0, 3.0, 10.0) <= 1.0
    assert math.isnan(paper.inv_pchip_newton(0.0, 1.0, 2.0, 3.0, float("nan")))


def test_arrays_and_scalars_agree_bit_for_bit():
    rng = np.random.default_rng(2)
    x, t0 = sample("unordered", 300, rng)
    y = paper.pchip(*x, t0)
    for f, last in ((paper.pchip, t0), (paper.inv_pchip_poly3, y), (paper.inv_pchip_newton, y)):
        arr = f(*x, last)
        for i in range(0, 300, 7):
            s = f(*x[:, i], last[i])
            assert isinstance(s, float) and s == arr[i]
    t, code = paper.poly3(*paper.cubic_coefficients(*x, y), return_root=True)
    s, c = paper.poly3(*paper.cubic_coefficients(*x[:, 5], y[5]), return_root=True)
    assert (s, c) == (t[5], code[5]) and isinstance(c, int)


def test_broadcasting():
    t = np.linspace(0, 1, 5)
    assert paper.pchip(0.0, 1.0, 2.0, 3.0, t).shape == (5,)
    assert paper.pchip(np.zeros((3, 1)), 1.0, 2.0, 3.0, t).shape == (3, 5)


def test_newton_converges_within_cap_on_random_cases():
    rng = np.random.default_rng(3)
    x, t0 = sample("increasing", 20000, rng)
    y = paper.pchip(*x, t0)
    t = paper.inv_pchip_newton(*x, y)
    assert np.max(np.abs(t - t0)) < 1e-7


@pytest.mark.parametrize("distribution, paper_t1, paper_t2, t3_range", [
    ("unordered", 4.0, 96.0, (0.0, 0.3)),
    ("increasing", 44.0, 56.0, (0.2, 0.7)),
])
def test_root_selection_percentages(distribution, paper_t1, paper_t2, t3_range):
    """Section III: which root Poly3 returns, on 1e5 cases of Eq. (26)."""
    from pchip.study.experiments import root_selection
    r = root_selection(distribution, 100_000, seed=11)
    assert abs(r["t1"] - paper_t1) < 1.0
    assert abs(r["t2"] - paper_t2) < 1.0
    assert t3_range[0] <= r["t3"] <= t3_range[1]
    assert r["t1"] + r["t2"] + r["t3"] == pytest.approx(100.0)
