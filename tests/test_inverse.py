"""pchip.inverse: the project's solver against the exact inverse (in ulps)."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pchip import inverse, paper, reference
from pchip.sampling import sample


def ulps(x, y, method):
    x = np.asarray(x, dtype=float)
    x0, x1, x2, x3 = x
    t = inverse(x0, x1, x2, x3, y, method=method)
    exact = reference.inverse_exact_array(x0, x1, x2, x3, y)
    return reference.ulp_errors(t, exact)


@pytest.mark.parametrize("distribution", ["unordered", "increasing"])
def test_random_cases(distribution):
    rng = np.random.default_rng(5)
    x, t0 = sample(distribution, 1500, rng)
    y = paper.pchip(*x, t0)
    acc = ulps(x, y, "accurate")
    assert acc.max() <= 1.0
    fast = ulps(x, y, "fast")
    assert np.median(fast) <= 1.0 and np.percentile(fast, 99) <= 8.0


def adversarial_cases():
    """(x0, x1, x2, x3, y) rows of the families where the paper's solvers fail."""
    rng = np.random.default_rng(9)
    rows = []
    for _ in range(40):
        x = np.sort(rng.random(4))
        x1, x2 = x[1], x[2]
        for y in (x1, x2, np.nextafter(x1, 2), np.nextafter(x2, -1),
                  x1 + 3 * np.spacing(x1), x2 - 3 * np.spacing(x2)):
            rows.append((x[0], x1, x2, x[3], y))
        # flat end tangents (d0 d1 < 0, d1 d2 < 0): y a few ulps from the ends
        for k in (1, 2, 5, 40):
            rows.append((x2, x1, x2, x1, x1 + k * np.spacing(x1)))
            rows.append((x2, x1, x2, x1, x2 - k * np.spacing(x2)))
        # tiny span far from zero
        base = 10.0 ** rng.uniform(3, 12)
        span = base * 1e-13
        rows.append((base - span, base, base + span, base + 3 * span, base + rng.random() * span))
        # very unequal neighbouring steps
        s0, s2 = 10.0 ** rng.uniform(-12, -3), 10.0 ** rng.uniform(3, 12)
        rows.append((0.5 - s0, 0.5, 1.5, 1.5 + s2, 0.5 + rng.random()))
        rows.append((0.5 - s2, 0.5, 1.5, 1.5 + s0, 0.5 + rng.random()))
        # decreasing segment
        rows.append((x[3], x[2], x[1], x[0], x[1] + rng.random() * (x[2] - x[1])))
        # subnormal and huge magnitudes
        for scale in (2.0 ** -1070, 1e-310, 1e300, 2.0 ** 1020):
            rows.append(tuple(v * scale for v in (x[0], x[1], x[2], x[3], x[1] + 0.3 * (x[2] - x[1]))))
    return np.array(rows).T


def test_accurate_is_within_one_ulp_on_adversarial_families():
    cases = adversarial_cases()
    err = ulps(cases[:4], cases[4], "accurate")
    assert err.max() <= 1.0, np.argmax(err)


def test_fast_is_bounded_on_adversarial_families():
    cases = adversarial_cases()
    t = inverse(*cases, method="fast")
    assert np.all((t >= 0) & (t <= 1))
    # bounded by the conditioning: the residual of the exact curve at t is
    # a few ulps of the data, i.e. t is the exact inverse of a nearby y.
    x0, x1, x2, x3, y = cases
    scale = np.maximum(np.abs(x1), np.abs(x2))
    res = np.array([float(reference.pchip_exact(*c[:4], ti) - reference._mpf(c[4]))
                    for c, ti in zip(cases.T, t)])
    assert np.all(np.abs(res) <= 64 * np.spacing(scale))


def test_paper_method_is_far_worse_on_the_same_families():
    # Documents why the project needs its own solver (not a pass/fail of ours).
    cases = adversarial_cases()
    t = paper.inv_pchip_poly3(*cases)
    exact = reference.inverse_exact_array(*cases)
    assert reference.ulp_errors(t, exact).max() > 1e6


@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_conventions(method):
    assert inverse(0.0, 1.0, 1.0, 2.0, 1.0, method=method) == 0.5
    assert inverse(0.0, 1.0, 2.0, 3.0, -4.0, method=method) == 0.0
    assert inverse(0.0, 1.0, 2.0, 3.0, 9.0, method=method) == 1.0
    assert inverse(3.0, 2.0, 1.0, 0.0, 9.0, method=method) == 0.0     # decreasing
    assert math.isnan(inverse(0.0, 1.0, 2.0, 3.0, math.nan, method=method))
    assert math.isnan(inverse(math.nan, 1.0, 2.0, 3.0, 1.5, method=method))
    assert inverse(0.0, 1.0, 2.0, 3.0, 1.5, method=method) == 0.5
    with pytest.raises(ValueError, match="method"):
        inverse(0.0, 1.0, 2.0, 3.0, 1.5, method="exact")


finite = st.floats(-1e300, 1e300, allow_nan=False, allow_subnormal=True)


@given(finite, finite, finite, finite, finite, st.sampled_from(["fast", "accurate"]))
def test_finite_input_gives_t_in_unit_interval(x0, x1, x2, x3, y, method):
    t = inverse(x0, x1, x2, x3, y, method=method)
    assert 0.0 <= t <= 1.0


# Magnitudes 0 or >= 1e-6 keep every scaled input a normal double.
moderate = st.floats(-8.0, 8.0).filter(lambda v: v == 0 or abs(v) >= 1e-6)


@given(st.lists(moderate, min_size=4, max_size=4), st.floats(0.0, 1.0),
       st.integers(-900, 900), st.sampled_from(["fast", "accurate"]))
def test_power_of_two_scaling_is_bit_identical(x, frac, k, method):
    x0, x1, x2, x3 = x
    y = x1 + frac * (x2 - x1)
    t = inverse(x0, x1, x2, x3, y, method=method)
    s = 2.0 ** k
    assert inverse(x0 * s, x1 * s, x2 * s, x3 * s, y * s, method=method) == t


def test_arrays_and_scalars_agree():
    rng = np.random.default_rng(4)
    x, t0 = sample("unordered", 200, rng)
    y = paper.pchip(*x, t0)
    for method in ("fast", "accurate"):
        arr = inverse(*x, y, method=method)
        assert all(inverse(*x[:, i], y[i], method=method) == arr[i] for i in range(0, 200, 9))
