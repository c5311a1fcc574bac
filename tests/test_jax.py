"""pchip.jax: the same solver in JAX, jit/vmap, and its implicit derivatives."""
import mpmath
import numpy as np
import pytest

import jax
import jax.numpy as jnp

from pchip import Spline, inverse, paper
from pchip.study import ground_truth
from pchip import jax as pj
from pchip.study.sampling import sample


def test_x64_is_enabled():
    assert jnp.asarray(1.0).dtype == jnp.float64


@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_matches_numpy(method):
    x, t0 = sample("unordered", 5000, np.random.default_rng(0))
    y = paper.pchip(*x, t0)
    a = np.asarray(pj.inverse(*x, y, method=method))
    b = inverse(*x, y, method=method)
    if method == "accurate":
        assert np.array_equal(a, b)        # both certified: the same double
    else:
        assert np.max(np.abs(a - b) / np.spacing(b)) <= 16   # XLA's FMA contraction


def test_accurate_jax_against_mpmath():
    x, t0 = sample("increasing", 300, np.random.default_rng(1))
    y = paper.pchip(*x, t0)
    t = np.asarray(pj.inverse(*x, y, method="accurate"))
    exact = ground_truth.inverse_exact_array(*x, y)
    assert ground_truth.ulp_errors(t, exact).max() <= 1.0


def test_conventions_and_vmap():
    assert float(pj.inverse(0.0, 1.0, 1.0, 2.0, 1.0)) == 0.5
    assert np.isnan(float(pj.inverse(0.0, 1.0, 2.0, 3.0, np.nan)))
    f = jax.vmap(lambda y: pj.inverse(0.0, 1.0, 3.0, 4.0, y))
    assert f(jnp.linspace(0.0, 5.0, 7)).shape == (7,)


def test_gradients_against_finite_differences():
    x = np.array([0.2, 0.9, 1.7, 2.1])
    y = 1.3
    g = jax.grad(lambda *a: pj.inverse(*a, method="accurate"), argnums=(0, 1, 2, 3, 4))(*x, y)
    h = 1e-6
    for i in range(5):
        args = list(x) + [y]
        up, down = list(args), list(args)
        up[i] += h
        down[i] -= h
        fd = (inverse(*up, method="accurate") - inverse(*down, method="accurate")) / (2 * h)
        assert float(g[i]) == pytest.approx(fd, rel=1e-6, abs=1e-9)


def test_dt_dy_against_mpmath():
    x = (0.1, 0.5, 1.4, 1.6)
    y = 0.8
    g = float(jax.grad(lambda yy: pj.inverse(*x, yy, method="accurate"))(y))
    with mpmath.workdps(50):
        t = ground_truth.inverse_exact(*x, y)
        slope = ground_truth.derivative_exact(*x, t)     # dt/dy = 1 / P'(t*)
        expected = float(1 / slope)
    assert g == pytest.approx(expected, rel=1e-12)


def test_gradient_zero_when_clamped():
    assert float(jax.grad(lambda y: pj.inverse(0.0, 1.0, 2.0, 3.0, y))(5.0)) == 0.0


def test_spline_inverse_jax_backend():
    s = Spline(np.cumsum([0.0, 1.0, 0.5, 2.0, 0.1, 3.0]))
    q = np.linspace(0, 5, 41)
    y = s(q)
    a = np.asarray(s.inverse(y, backend="jax"))
    assert np.array_equal(a, s.inverse(y))


@pytest.mark.parametrize("method", ["fast", "accurate"])
def test_solver_compiles_to_one_fused_loop(method):
    # What makes it fast (benchmarks/run.py): XLA:CPU fuses the whole solver
    # into one loop, so each input is read once and t written once.  The
    # accurate method then only tests that loop's output for undecided
    # elements (a compare and a reduction) and branches to the host fallback.
    args = [jax.ShapeDtypeStruct((4096,), jnp.float64)] * 5
    from pchip import _jax
    for entry in (_jax._inverse_jit.top_level, _jax._inverse_jit.nested):
        text = entry.lower(*args, method=method).compile().as_text()
        entry_body = text[text.index("ENTRY"):]
        fusions = [line for line in entry_body.splitlines() if " fusion(" in line]
        reading_inputs = [line for line in fusions if "%x0" in line.split("fusion(", 1)[1]]
        assert len(reading_inputs) == 1, method
        if method == "fast":
            assert len(fusions) == 1
        else:
            assert entry_body.count("conditional(") == 1


def test_inside_a_users_jit_and_vmap():
    x = np.array([0.2, 0.9, 1.7, 2.1])
    y = np.linspace(0.9, 1.7, 9)
    direct = np.asarray(pj.inverse(*x, y, method="accurate"))
    nested = jax.jit(lambda yy: pj.inverse(*x, yy, method="accurate"))(y)
    mapped = jax.vmap(lambda yy: pj.inverse(*x, yy, method="accurate"))(y)
    assert np.array_equal(direct, nested) and np.array_equal(direct, mapped)


def test_subnormal_data_is_rescaled_exactly():
    # XLA:CPU flushes subnormals; the solver rebuilds them when it scales.
    x = np.array([1.0, 2.0, 4.0, 5.0, 2.7]) * 2.0 ** -1070
    assert float(pj.inverse(*x, method="accurate")) == inverse(*x, method="accurate")
    fast = inverse(*x, method="fast")
    assert abs(float(pj.inverse(*x, method="fast")) - fast) <= 4 * np.spacing(fast)


@pytest.mark.parametrize("y", [2.0 ** -1022, 2.0 ** -1023, 1e-310, 5e-324])
def test_flush_to_zero_boundary(y):
    # The linear segment P(t) = t: the exact root is y itself.  accurate is
    # exact in JAX too (its fallback runs on the host); fast reads a
    # difference y - x1 below 2^-1022 as 0 (the documented limit of pchip.jax).
    args = (-1.0, 0.0, 1.0, 2.0, y)
    assert inverse(*args) == y and float(pj.inverse(*args)) == y
    assert inverse(*args, method="fast") == y
    assert float(pj.inverse(*args, method="fast")) == (y if y >= 2.0 ** -1022 else 0.0)
    # A flat end (m1 = 0): the root sqrt(y / 3) is a normal double.
    flat = (0.0, 0.0, 1.0, 1.0, y)
    assert float(pj.inverse(*flat)) == inverse(*flat) > 1e-170
    assert float(pj.inverse(*flat, method="fast")) == (
        pytest.approx(inverse(*flat), rel=1e-15) if y >= 2.0 ** -1022 else 0.0)


def test_method_is_keyword_only_and_arguments_are_real():
    with pytest.raises(TypeError):
        pj.inverse(0.0, 1.0, 2.0, 3.0, 1.5, "fast")
    for bad in (None, "1.5", 1.5 + 0j, jnp.asarray(1.5 + 0j)):
        with pytest.raises(TypeError, match="y"):
            pj.inverse(0.0, 1.0, 2.0, 3.0, bad)
    with pytest.raises(ValueError, match="method"):
        pj.inverse(0.0, 1.0, 2.0, 3.0, 1.5, method="exact")


_MANNERS = """
import jax, jax.numpy as jnp
import pchip, pchip.jax as pj
from pchip import Spline
assert jnp.ones(3).dtype == jnp.float32, "importing pchip.jax changed JAX's default dtype"
import numpy as np
# default mode: float32 in, float32 out (the float32 kernel); float64 inputs refused by name
t32 = pj.inverse(0.0, 1.0, 2.0, 3.0, 1.5)
assert t32.dtype == jnp.float32 and float(t32) == 0.5
assert pj.inverse_hermite(0.0, 1.0, 1.0, 1.0, 0.5).dtype == jnp.float32
for call in (lambda: pj.inverse(np.zeros(2), 1.0, 2.0, 3.0, 1.5),
             lambda: pj.inverse_hermite(0.0, 1.0, 1.0, np.float64(1.0), 0.5),
             lambda: Spline([0.0, 1.0, 3.0]).inverse(2.0, backend="jax")):
    try:
        call()
    except RuntimeError as exc:
        assert "jax_enable_x64" in str(exc) and "jax.enable_x64" in str(exc), exc
    else:
        raise AssertionError("no error for float64 in float32 mode")
with jax.enable_x64(True):
    t = pj.inverse(0.0, 1.0, 2.0, 3.0, 1.5)
    assert t.dtype == jnp.float64 and float(t) == pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5)
    # an exact tie: settled on the host, whose callback thread has 64-bit mode off
    tie = (-3.0 * 2.0 ** 60, -(2.0 ** 60), 2.0 ** 60, 3.0 * 2.0 ** 60, 128.0)
    assert float(pj.inverse(*tie)) == pchip.inverse(*tie) == 0.5
    g = jax.grad(lambda y: pj.inverse(0.0, 1.0, 2.0, 3.0, y))(1.5)
    assert float(g) > 0
assert jnp.ones(3).dtype == jnp.float32, "the scoped setting leaked"
print("ok")
"""


def test_importing_pchip_jax_changes_no_jax_setting():
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", _MANNERS], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_the_segment_search_is_numpys_over_the_whole_range():
    """The JAX binary search on ordered bits (one query does not touch every key) equals
    np.searchsorted, subnormal keys, signed zeros and infinite targets included."""
    from pchip.jax import BACKEND
    rng = np.random.default_rng(1)
    for n in [1, 2, 3, 7, 8, 9, 1000]:
        a = rng.normal(size=n) * 10.0 ** rng.integers(-320, 300, n)
        a[rng.integers(0, n)] = 0.0
        a = np.sort(a)
        v = np.concatenate([a, rng.normal(size=300) * 10.0 ** rng.integers(-320, 300, 300), [-0.0, np.inf, -np.inf]])
        assert np.array_equal(np.asarray(BACKEND.searchsorted(a, v)), np.searchsorted(a, v, side="left")), n
