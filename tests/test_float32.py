"""float32 in, float32 out (issue 20): the float32 nearest the exact root of the float32 inputs.

Held-out inputs over the whole float32 range (random bit patterns: every
binade, both signs, subnormals), keys sorted and not, y at random inside or
within a few ulps of a key, against the Fraction oracle's float32 rounding
(``fraction_oracle.expected32``, no code shared with the solver).
"""
from __future__ import annotations

import numpy as np
import pytest

import pchip
from pchip import exact_roots
from pchip._core.binary32 import ties, to_binary32

try:
    from . import fraction_oracle as oracle
except ImportError:                     # pragma: no cover
    import fraction_oracle as oracle

F32 = np.float32


def _finite32(rng, n):
    """n finite float32 numbers from random bit patterns: log-uniform magnitudes, both signs, subnormals."""
    bits = rng.integers(0, 2 ** 32, size=n, dtype=np.uint64).astype(np.uint32)
    v = bits.view(np.float32)
    bad = ~np.isfinite(v)
    v[bad] = F32(1.5)
    return v


def _between(rng, a, b):
    """A float32 strictly between a and b where there is one (by bit patterns, ordered)."""
    def key(v):
        i = np.asarray(v, F32).view(np.int32).astype(np.int64)
        return np.where(i < 0, -(i & 0x7FFFFFFF), i)

    def back(k):
        return np.where(k < 0, (-k) | 0x80000000, k).astype(np.int64).astype(np.uint32).view(np.float32)

    lo, hi = np.minimum(key(a), key(b)), np.maximum(key(a), key(b))
    k = lo + 1 + (rng.random(lo.shape) * np.maximum(hi - lo - 1, 0)).astype(np.int64)
    return back(np.minimum(k, hi))


def held_out(seed, n):
    """(x0, x1, x2, x3, y) float32 arrays of several families."""
    rng = np.random.default_rng(seed)
    keys = [_finite32(rng, n) for _ in range(4)]
    family = rng.integers(0, 5, size=n)
    x = np.stack(keys)
    sort = family >= 1                           # monotone data (sorted, or sorted decreasing)
    x[:, sort] = np.sort(x[:, sort], axis=0)
    down = family == 2
    x[:, down] = x[::-1, down]
    tiny = family == 3                           # magnitudes near the bottom of the range
    x[:, tiny] = (x[:, tiny].view(np.uint32) & np.uint32(0x81FFFFFF)).view(np.float32)
    x[:, tiny] = np.sort(x[:, tiny], axis=0)
    x0, x1, x2, x3 = x
    y = _between(rng, x1, x2)
    near = rng.random(n) < 0.2                   # within a few ulps of x1
    steps = rng.integers(1, 4, size=n)
    y_near = x1.copy()
    for _ in range(3):
        y_near = np.where(steps > 0, np.nextafter(y_near, x2), y_near)
        steps -= 1
    y = np.where(near, y_near, y).astype(F32)
    return x0, x1, x2, x3, y


@pytest.mark.parametrize("seed", [20, 21])
def test_accurate_float32_is_the_nearest_float32_and_fast_is_within_2_ulps(seed):
    x0, x1, x2, x3, y = held_out(seed, 1500)
    t = pchip.inverse(x0, x1, x2, x3, y)
    fast = pchip.inverse(x0, x1, x2, x3, y, method="fast")
    assert t.dtype == np.float32 and fast.dtype == np.float32
    for row in zip(*(a.tolist() for a in (x0, x1, x2, x3, y)), t.tolist(), fast.tolist()):
        exact = oracle.expected32(*row[:5])
        assert oracle.ulps32(row[5], exact) == 0, (row, exact)
        assert oracle.ulps32(row[6], exact) <= 2, (row, exact)


def test_hermite_float32_is_correctly_rounded():
    rng = np.random.default_rng(23)
    x1 = _finite32(rng, 800)
    x2 = _finite32(rng, 800)
    d = x2.astype(np.float64) - x1.astype(np.float64)
    with np.errstate(over="ignore"):
        m1 = (d * rng.choice([0.0, 0.5, 1.0, 2.0, 2.9], size=800)).astype(F32)
        m2 = (d * rng.choice([0.0, 1.0, 3.0], size=800)).astype(F32)
    ok = np.array([np.isfinite(v[2]) and np.isfinite(v[3]) and oracle.hermite_is_monotone(*v)
                   and oracle.hermite_is_monotone(v[0], v[1], v[2], 0.0) and oracle.hermite_is_monotone(v[0], v[1], 0.0, v[3])
                   for v in zip(x1.tolist(), x2.tolist(), m1.tolist(), m2.tolist())])
    x1, x2, m1, m2 = (a[ok] for a in (x1, x2, m1, m2))
    y = _between(rng, x1, x2)
    t = pchip.inverse_hermite(x1, x2, m1, m2, y)
    assert t.dtype == np.float32
    for row in zip(*(a.tolist() for a in (x1, x2, m1, m2, y)), t.tolist()):
        assert row[5] == oracle.expected32_hermite(*row[:5]) or (np.isnan(row[5]) and np.isnan(
            oracle.expected32_hermite(*row[:5]))), row


def test_promotion_follows_numpy():
    k = [F32(0.0), F32(1.0), F32(2.0), F32(3.0)]
    assert type(pchip.inverse(*k, F32(1.5))) is np.float32
    assert type(pchip.inverse(*k, 1.5)) is np.float32               # a Python float is weak (NumPy 2)
    assert type(pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5)) is float
    out = pchip.inverse(*k, np.array([1.5, 1.25]))                  # a float64 array promotes to float64
    assert out.dtype == np.float64
    out = pchip.inverse(np.array(k, F32)[:, None], *k[1:], np.array([1.5, 1.25], F32))
    assert out.dtype == np.float32 and out.shape == (4, 2)
    assert pchip.inverse(*k, np.array([], F32)).dtype == np.float32
    with pytest.raises(ValueError, match="y = 1e\\+300 is beyond float32's range"):
        pchip.inverse(*k, 1e300)


def test_float32_conventions_are_the_float64_ones():
    k = np.array([0.0, 1.0, 2.0, 3.0], F32)
    y = np.array([-1.0, 1.0, 2.0, 9.0, np.nan], F32)
    assert np.array_equal(pchip.inverse(*k, y), np.array([0, 0, 1, 1, np.nan], F32), equal_nan=True)
    assert pchip.inverse(F32(0), F32(1), F32(1), F32(2), F32(1)) == F32(0.5)
    inf = F32(np.inf)
    assert pchip.inverse(-inf, F32(1), F32(2), inf, F32(1.5)) == pchip.inverse(-np.inf, 1.0, 2.0, np.inf, 1.5)


def test_a_float64_root_on_a_float32_midpoint_is_decided_by_the_exact_sign():
    # The straight segment t -> t: the root is y itself.  Tell the rounding that the
    # float64 answer was the midpoint m of two float32 numbers (as RN64 gives for
    # roots within half a double ulp of m): the exact sign at m must move it.
    lo = F32(0.75)
    hi = np.nextafter(lo, F32(1))
    m = (float(lo) + float(hi)) / 2
    assert ties(np.array([m]))[0] and not ties(np.array([float(lo)]))[0]
    for y, expected in ((np.nextafter(m, 1.0), hi), (np.nextafter(m, 0.0), lo), (m, lo)):   # lo is even
        arrays = [np.array([v]) for v in (0.0, 1.0, 1.0, 1.0, y)]
        t = to_binary32(np.array([m]), exact_roots.hermite_roots32, arrays, True)
        assert t[0] == expected, (y, t, expected)
    # and fast does no such thing: it is the float64 candidate rounded
    assert to_binary32(np.array([m]), None, [], False)[0] == lo


def test_exact_roots_on_the_float32_grid_agree_with_the_oracle():
    x0, x1, x2, x3, y = held_out(24, 200)
    got = exact_roots.pchip_roots32(x0, x1, x2, x3, y, np.full(y.shape, 0.5))
    for row, t in zip(zip(*(a.tolist() for a in (x0, x1, x2, x3, y))), got.tolist()):
        e = oracle.expected32(*row)
        assert t == e or (np.isnan(t) and np.isnan(e)), (row, t, e)


def test_cubic_bezier_float32_is_correctly_rounded():
    rng = np.random.default_rng(25)
    p1x, p2x = rng.random(300).astype(F32), rng.random(300).astype(F32)
    p1x[:40] = 0.0
    p2x[40:80] = 1.0
    x = rng.random(300).astype(F32) ** 3
    for a, b, v in zip(p1x.tolist(), p2x.tolist(), x.tolist()):
        curve = pchip.CubicBezier(F32(a), F32(0.5), F32(b), F32(0.5))
        t = curve.parameter(F32(v))
        assert type(t) is np.float32
        # the CSS curve is the Hermite segment (0, 1, 3 p1x, 3 (1 - p2x)): exact in doubles here
        assert t == oracle.expected32_hermite(0.0, 1.0, 3 * a, 3 * (1 - b), v), (a, b, v, t)
    assert type(pchip.CubicBezier(0.25, 0.1, 0.25, 1.0).parameter(F32(0.5))) is float   # float64 points


@pytest.mark.parametrize("knots, log", [(None, False), ([0.0, 0.5, 2.0, 2.25, 7.0], False), (None, True)])
def test_spline_float32_locates_the_correctly_rounded_t_and_keeps_float32(knots, log):
    values = np.array([1e-3, 2.5, 2.5, 7.0, 1e4], F32)
    curve = pchip.Spline(values, knots=None if knots is None else np.array(knots, F32), log=log)
    rng = np.random.default_rng(26)
    y = np.exp(rng.uniform(np.log(1e-3), np.log(1e4), 400)).astype(F32)
    k, t = curve.locate(y)
    u = curve.inverse(y)
    assert t.dtype == np.float32 and u.dtype == np.float32 and curve(u).dtype == np.float32
    tables = curve.inverse_tables
    for kk, tt, yy in zip(k.tolist(), t.tolist(), y.tolist()):
        w = float(np.log(np.float64(yy))) if log else yy
        x1, x2, m1, m2 = (float(a[kk]) for a in (tables.keys, tables.keys[1:], tables.m_left, tables.m_right))
        if x1 == x2:
            continue                    # a plateau: its first u (t = 0), by the clamping rule
        assert tt == oracle.expected32_hermite(x1, x2, m1, m2, w), (kk, tt, yy)
    # u is the float64 u of the float32 y, rounded once
    assert np.array_equal(u, np.asarray(curve.inverse(y.astype(np.float64))).astype(F32))
    assert pchip.Spline(values.astype(np.float64)).inverse(y).dtype == np.float64


def test_the_double_rounding_case_of_the_exhaustive_check():
    # results/exhaustive.json counts one value of its 1.45e9 where the float64 root, rounded to
    # float32, is not the nearest float32: the float64 root is a float32 midpoint.  Committed here.
    keys = [F32(0.9999990463256836), F32(1.0), F32(2.0), F32(1048578.0)]
    y = F32(1.7106213569641113)
    t64 = pchip.inverse(*(float(k) for k in keys), float(y))
    assert ties(np.array([t64]))[0]
    exact = oracle.expected32(*(float(k) for k in keys), float(y))
    assert np.float32(t64) != exact
    assert pchip.inverse(*keys, y) == exact


def test_a_signalling_nan_gives_nan_without_a_warning():
    import warnings
    snan = np.array([0x7F800001], np.uint32).view(F32)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(pchip.inverse(F32(0), F32(1), F32(3), F32(4), snan)[0])
        assert np.isnan(pchip.inverse_hermite(F32(0), F32(1), F32(1), F32(1), snan)[0])


# --- the float32 kernel (pchip._jax32's, the code GPUs and TPUs run) on NumPy's float32 -----

def _direct(kind, *args, accurate):
    from pchip._core import inversions
    from pchip._core.backends.interpreted import NUMPY32
    run = {"pchip": inversions.pchip_encoded_direct, "hermite": inversions.hermite_encoded_direct,
           "bezier": inversions.bezier_encoded_direct}[kind]
    with np.errstate(all="ignore"):
        encoded = run(NUMPY32, *(np.asarray(a, F32) for a in args), accurate)
    assert encoded.dtype == np.float32
    return encoded


def _check_decided(encoded, expected, within):
    """Every element the kernel decided (encoded > -1: the host gets -1 - t) is within `within`
    float32 ulps of the exact root; returns the share it decided."""
    decided = ~(encoded <= -1)
    for got, exact in zip(encoded[decided].tolist(), np.asarray(expected)[decided].tolist()):
        assert (np.isnan(got) and np.isnan(exact)) or oracle.ulps32(got, exact) <= within, (got, exact)
    return decided.mean()


@pytest.mark.parametrize("seed", [26, 27])
def test_the_float32_kernel_on_numpy_decides_only_the_nearest_float32(seed):
    """The float32 kernel's own rule (its candidate, its midpoint certificate and its bound), run in
    NumPy float32 over the whole float32 range: whatever it decides is the float32 nearest the exact
    root (the Fraction oracle), and ``fast`` is within 2 ulps of it; it decides most of a sample."""
    x0, x1, x2, x3, y = held_out(seed, 1200)
    expected = [oracle.expected32(*row) for row in zip(*(a.tolist() for a in (x0, x1, x2, x3, y)))]
    assert _check_decided(_direct("pchip", x0, x1, x2, x3, y, accurate=True), expected, 0) > 0.6
    assert _check_decided(_direct("pchip", x0, x1, x2, x3, y, accurate=False), expected, 2) > 0.6
    rng = np.random.default_rng(seed)                # ordinary data: nearly everything decided
    x = np.sort(rng.uniform(-1, 1, (4, 2000)), axis=0).astype(F32)
    y = (x[1] + (x[2] - x[1]) * rng.random(2000)).astype(F32)
    expected = [oracle.expected32(*row) for row in zip(*(a.tolist() for a in (*x, y)))]
    assert _check_decided(_direct("pchip", *x, y, accurate=True), expected, 0) > 0.99
    assert _check_decided(_direct("pchip", *x, y, accurate=False), expected, 2) > 0.99


def test_the_float32_hermite_and_bezier_kernels_on_numpy_decide_only_the_nearest_float32():
    rng = np.random.default_rng(28)
    n = 1500
    x1 = rng.uniform(-4, 4, n).astype(F32)
    x2 = (x1 + rng.uniform(0, 4, n)).astype(F32)
    d = x2.astype(np.float64) - x1
    m1 = (d * rng.choice([0.0, 0.5, 1.0, 2.0, 2.9], size=n)).astype(F32)
    m2 = (d * rng.choice([0.0, 1.0, 3.0], size=n)).astype(F32)
    ok = np.array([oracle.hermite_is_monotone(*v) for v in zip(x1.tolist(), x2.tolist(), m1.tolist(), m2.tolist())])
    x1, x2, m1, m2 = (a[ok] for a in (x1, x2, m1, m2))
    y = _between(rng, x1, x2)
    expected = [oracle.expected32_hermite(*row) for row in zip(*(a.tolist() for a in (x1, x2, m1, m2, y)))]
    assert _check_decided(_direct("hermite", x1, x2, m1, m2, y, accurate=True), expected, 0) > 0.95
    assert _check_decided(_direct("hermite", x1, x2, m1, m2, y, accurate=False), expected, 2) > 0.95
    p1x, p2x = rng.random(600).astype(F32), rng.random(600).astype(F32)
    p1x[:60], p2x[60:120] = 0.0, 1.0
    x = (rng.random(600) ** 3).astype(F32)
    expected = [oracle.expected32_hermite(0.0, 1.0, 3 * a, 3 * (1 - b), v)
                for a, b, v in zip(p1x.tolist(), p2x.tolist(), x.tolist())]
    assert _check_decided(_direct("bezier", p1x, p2x, x, accurate=True), expected, 0) > 0.95
    assert _check_decided(_direct("bezier", p1x, p2x, x, accurate=False), expected, 2) > 0.95


def test_the_float32_kernel_decides_the_same_bits_in_numpy_and_in_jax():
    """Where both decide, NumPy's float32 run of the kernel and JAX's traced one give the same
    float32: the correctly rounded root, whatever their quotients' last bits."""
    import jax
    from pchip import _jax32
    x0, x1, x2, x3, y = held_out(29, 3000)
    numpy_run = _direct("pchip", x0, x1, x2, x3, y, accurate=True)
    with jax.enable_x64(False):
        jax_run = np.asarray(jax.jit(lambda *a: _jax32.pchip32_encoded(*a, True))(x0, x1, x2, x3, y))
    both = ~(numpy_run <= -1) & ~(jax_run <= -1)
    assert both.mean() > 0.6
    assert np.array_equal(numpy_run[both].view(np.int32), jax_run[both].view(np.int32))
