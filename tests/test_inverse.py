"""pchip.inverse and pchip.jax.inverse: the project's solver against the exact inverse (in ulps).

Every accuracy test runs on both backends: the JAX one divides differently
(pchip.fusible) and runs under XLA:CPU's flush-to-zero.
"""
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from pchip import inverse, paper
from pchip.study import ground_truth
from pchip import jax as pj
from pchip.study.sampling import adversarial, sample


def jax_inverse(*args, method="fast"):
    t = np.asarray(pj.inverse(*args, method=method))
    return float(t) if t.ndim == 0 else t


BACKENDS = {"numpy": inverse, "jax": jax_inverse}
backends = pytest.mark.parametrize("backend", list(BACKENDS))


def ulps(x, y, method, backend="numpy"):
    x = np.asarray(x, dtype=float)
    x0, x1, x2, x3 = x
    t = BACKENDS[backend](x0, x1, x2, x3, y, method=method)
    exact = ground_truth.inverse_exact_array(x0, x1, x2, x3, y)
    return ground_truth.ulp_errors(t, exact)


@backends
@pytest.mark.parametrize("distribution", ["unordered", "increasing"])
def test_random_cases(distribution, backend):
    rng = np.random.default_rng(5)
    x, t0 = sample(distribution, 1500, rng)
    y = paper.pchip(*x, t0)
    acc = ulps(x, y, "accurate", backend)
    assert acc.max() <= 1.0
    fast = ulps(x, y, "fast", backend)
    assert np.median(fast) <= 1.0 and np.percentile(fast, 99) <= 8.0


@backends
def test_accurate_is_within_one_ulp_on_adversarial_families(backend):
    cases = adversarial()
    err = ulps(cases[:4], cases[4], "accurate", backend)
    assert err.max() <= 1.0, np.argmax(err)


@backends
def test_fast_is_bounded_on_adversarial_families(backend):
    cases = adversarial()
    t = BACKENDS[backend](*cases, method="fast")
    assert np.all((t >= 0) & (t <= 1))
    # bounded by the conditioning: the residual of the exact curve at t is
    # a few ulps of the data, i.e. t is the exact inverse of a nearby y.
    x0, x1, x2, x3, y = cases
    scale = np.maximum(np.abs(x1), np.abs(x2))
    res = np.array([float(ground_truth.pchip_exact(*c[:4], ti) - ground_truth.as_mpf(c[4]))
                    for c, ti in zip(cases.T, t)])
    assert np.all(np.abs(res) <= 64 * np.spacing(scale))


def test_paper_method_is_far_worse_on_the_same_families():
    # Documents why the project needs its own solver (not a pass/fail of ours).
    cases = adversarial()
    t = paper.inv_pchip_poly3(*cases)
    exact = ground_truth.inverse_exact_array(*cases)
    assert ground_truth.ulp_errors(t, exact).max() > 1e6


@backends
@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_conventions(method, backend):
    inverse = BACKENDS[backend]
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


@given(finite, finite, finite, finite, finite, st.sampled_from(["fast", "accurate"]),
       st.sampled_from(list(BACKENDS)))
def test_finite_input_gives_t_in_unit_interval(x0, x1, x2, x3, y, method, backend):
    t = BACKENDS[backend](x0, x1, x2, x3, y, method=method)
    assert 0.0 <= t <= 1.0


# Magnitudes 0 or >= 1e-6 keep every scaled input a normal double.
moderate = st.floats(-8.0, 8.0).filter(lambda v: v == 0 or abs(v) >= 1e-6)


@given(st.lists(moderate, min_size=4, max_size=4), st.floats(0.0, 1.0),
       st.integers(-900, 900), st.sampled_from(["fast", "accurate"]), st.sampled_from(list(BACKENDS)))
def test_power_of_two_scaling_is_bit_identical(x, frac, k, method, backend):
    inverse = BACKENDS[backend]
    x0, x1, x2, x3 = x
    y = x1 + frac * (x2 - x1)
    t = inverse(x0, x1, x2, x3, y, method=method)
    s = 2.0 ** k
    assume(all((v * s) / s == v for v in (x0, x1, x2, x3, y)))   # y may be subnormal
    assert inverse(x0 * s, x1 * s, x2 * s, x3 * s, y * s, method=method) == t


def test_arrays_and_scalars_agree():
    rng = np.random.default_rng(4)
    x, t0 = sample("unordered", 200, rng)
    y = paper.pchip(*x, t0)
    for method in ("fast", "accurate"):
        arr = inverse(*x, y, method=method)
        assert all(inverse(*x[:, i], y[i], method=method) == arr[i] for i in range(0, 200, 9))


def test_method_is_keyword_only_with_one_default():
    import inspect

    from pchip import Spline
    for function in (inverse, pj.inverse, Spline.inverse):
        parameter = inspect.signature(function).parameters["method"]
        assert parameter.kind is inspect.Parameter.KEYWORD_ONLY and parameter.default == "accurate"
    with pytest.raises(TypeError):
        inverse(0.0, 1.0, 2.0, 3.0, 1.5, "fast")


@pytest.mark.parametrize("bad", [None, "1.5", b"1.5", 1.5 + 0j, np.complex128(1.5), [1.5, None],
                                 np.array(["a"]), object()])
@pytest.mark.parametrize("position", range(5))
def test_non_real_arguments_are_refused_by_name(bad, position):
    args = [0.0, 1.0, 2.0, 3.0, 1.5]
    args[position] = bad
    name = ("x0", "x1", "x2", "x3", "y")[position]
    with pytest.raises(TypeError, match=name):
        inverse(*args)


def test_an_integer_beyond_the_double_range_is_refused_by_name():
    with pytest.raises(ValueError, match="x2.*beyond the double range"):
        inverse(0.0, 1.0, 10 ** 400, 3.0, 1.5)


def test_real_scalars_of_every_kind_are_accepted():
    expected = inverse(0.0, 1.0, 2.0, 3.0, 1.25)
    for kind in (int, np.float32, np.float64, np.int64, np.longdouble):
        assert inverse(kind(0), kind(1), kind(2), kind(3), 1.25) == expected
    assert inverse(0, 1, 2, 3, np.array(1.25)) == expected        # 0-d arrays give floats too
    assert isinstance(inverse(0, 1, 2, 3, np.array(1.25)), float)
