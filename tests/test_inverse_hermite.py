"""pchip.inverse_hermite: monotone Hermite segments with given tangents, against the exact oracle."""
import math

import numpy as np
import pytest

import fraction_oracle as oracle
import pchip


def segments(rng, n):
    x1 = rng.normal(size=n) * 10.0 ** rng.uniform(-5, 5, n)
    d = rng.uniform(0.01, 2.0, n) * 10.0 ** rng.uniform(-5, 5, n) * rng.choice([-1.0, 1.0], n)
    x2 = x1 + d
    d = x2 - x1
    m1, m2 = rng.uniform(0, 3, n) * d, rng.uniform(0, 3, n) * d
    edge = rng.random(n) < 0.2                                   # the corners of the monotone box
    m1 = np.where(edge, rng.choice([0.0, 3.0], n) * d, m1)
    m2 = np.where(edge, rng.choice([0.0, 3.0], n) * d, m2)
    y = x1 + rng.uniform(0, 1, n) * (x2 - x1)
    return x1, x2, m1, m2, y


def test_accurate_is_correctly_rounded_and_fast_within_8_ulps():
    rng = np.random.default_rng(41)
    x1, x2, m1, m2, y = segments(rng, 3000)
    keep = [i for i in range(x1.size) if oracle.hermite_is_monotone(x1[i], x2[i], m1[i], m2[i])
            and abs(m1[i]) <= 3 * abs(x2[i] - x1[i]) and abs(m2[i]) <= 3 * abs(x2[i] - x1[i])]
    args = [a[keep] for a in (x1, x2, m1, m2, y)]
    accurate = pchip.inverse_hermite(*args)
    fast = pchip.inverse_hermite(*args, method="fast")
    rows = list(zip(*(a.tolist() for a in args)))
    assert not [c for c, t in zip(rows, accurate.tolist()) if not oracle.is_correctly_rounded_hermite(*c, t)]
    assert not [c for c, t in zip(rows, fast.tolist()) if not oracle.within_ulps_hermite(*c, t, 8)]
    scalars = [pchip.inverse_hermite(*c) for c in rows[:200]]
    assert scalars == accurate[:200].tolist()
    # JAX's accurate inverse gives the same (correctly rounded) doubles, under jit and vmap too.
    import jax
    import pchip.jax as pj
    with jax.enable_x64(True):
        direct = np.asarray(pj.inverse_hermite(*args))
        mapped = np.asarray(jax.jit(jax.vmap(lambda *a: pj.inverse_hermite_unjitted(*a, "accurate")))(*args))
    np.testing.assert_array_equal(direct, accurate)
    np.testing.assert_array_equal(mapped, accurate)


def test_conventions_and_broadcasting():
    assert pchip.inverse_hermite(1.0, 1.0, 0.0, 0.0, 1.0) == 0.5
    assert pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, -5.0) == 0.0
    assert pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, 5.0) == 1.0
    assert math.isnan(pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, math.nan))
    t = pchip.inverse_hermite(0.0, [[1.0], [2.0]], 0.0, 0.0, [0.5, 1.0])
    assert t.shape == (2, 2) and t[0, 0] == 0.5


@pytest.mark.parametrize("args, name", [
    ((0.0, 1.0, 3.5, 1.0, 0.5), "m1"),
    ((0.0, 1.0, 1.0, -0.1, 0.5), "m2"),
    ((0.0, -1.0, 1.0, -1.0, -0.5), "m1"),
    ((1.0, 1.0, 1.0, 0.0, 1.0), "m1"),
    ((0.0, 1.0, math.inf, 1.0, 0.5), "m1"),
])
def test_tangents_outside_the_monotone_box_are_refused(args, name):
    with pytest.raises(ValueError, match=name):
        pchip.inverse_hermite(*args)


def test_bad_arguments():
    with pytest.raises(TypeError, match="y"):
        pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, "0.5")
    with pytest.raises(ValueError, match="method"):
        pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, 0.5, method="exact")


def test_jax_checks_the_tangents_like_numpy_and_the_message_helps_with_3d():
    import jax
    import pchip.jax as pj
    with jax.enable_x64(True):
        with pytest.raises(ValueError, match="m1 must have the sign"):
            pj.inverse_hermite(0.0, 1.0, 10.0, 1.0, 0.5)
    d = 1.5293167975305146                      # fl(3 d) > 3 d
    with pytest.raises(ValueError, match="nextafter"):
        pchip.inverse_hermite(0.0, d, 3 * d, 0.0, 0.5)
