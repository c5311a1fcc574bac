"""pchip.Spline: keyframe PCHIP, non-uniform PCHIP, LPCHIP, and its inverse."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from pchip import Spline, paper

keys = st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=2, max_size=12)


def test_interior_segments_equal_the_paper():
    v = np.array([0.0, 1.0, 3.0, 3.5, 7.0, 6.0, 20.0])
    s = Spline(v)
    t = np.arange(0, 65) / 64.0              # k + t is exact
    for k in range(1, v.size - 2):
        expected = paper.pchip(v[k - 1], v[k], v[k + 1], v[k + 2], t)
        assert np.array_equal(s(k + t), expected)


def test_end_segments_repeat_the_end_key():
    v = np.array([2.0, 5.0, 6.0, 9.0])
    s = Spline(v)
    t = np.linspace(0, 1, 17)
    assert np.array_equal(s(t), paper.pchip(v[0], v[0], v[1], v[2], t))
    assert np.array_equal(s(2 + t), paper.pchip(v[1], v[2], v[3], v[3], t))


@pytest.mark.parametrize("rule", ["regular", "harmonic", "monotone"])
def test_tangent_rules_pass_through_keys(rule):
    v = np.array([0.0, 2.0, 1.0, 5.0, 5.0, 3.0])
    s = Spline(v, tangents=rule)
    assert np.array_equal(s(np.arange(v.size, dtype=float)), v)


def test_non_uniform_interior_matches_scipy():
    rng = np.random.default_rng(0)
    for _ in range(50):
        n = rng.integers(4, 12)
        u = np.cumsum(rng.uniform(0.1, 3.0, n))
        v = rng.normal(size=n) * 10
        s, ref = Spline(v, knots=u), PchipInterpolator(u, v)
        q = np.linspace(u[1], u[-2], 301)
        assert np.max(np.abs(s(q) - ref(q))) < 1e-9


@given(keys)
def test_monotone_segments_stay_between_their_keys(values):
    v = np.array(values)
    s = Spline(v)
    u = np.linspace(0, v.size - 1, 40 * v.size)
    y = s(u)
    k = np.minimum(u.astype(int), v.size - 2)
    lo, hi = np.minimum(v[k], v[k + 1]), np.maximum(v[k], v[k + 1])
    slack = 1e-12 * (1 + np.abs(v).max())
    assert np.all(y >= lo - slack) and np.all(y <= hi + slack)


@given(st.lists(st.floats(0.0, 100.0), min_size=2, max_size=10), st.floats(0.0, 1.0))
def test_inverse_round_trip(steps, fraction):
    v = np.cumsum(np.array(steps) + 0.01)
    s = Spline(v)
    u = fraction * (v.size - 1)
    back = s.inverse(s(u))
    assert s(back) == pytest.approx(s(u), rel=1e-12, abs=1e-12)
    # u itself is recovered where the curve is not flat (conditioning)
    slope = (s(u + 1e-6) - s(u - 1e-6)) / 2e-6
    if slope > 1e-3:
        assert back == pytest.approx(u, abs=1e-9)


def test_inverse_arrays_keys_and_clamping():
    v = np.array([0.0, 0.5, 2.0, 2.5, 4.0])
    s = Spline(v)
    assert np.array_equal(s.inverse(v), np.arange(5.0))
    assert s.inverse(-1.0) == 0.0 and s.inverse(10.0) == 4.0
    q = np.linspace(0, 4, 101)
    assert np.max(np.abs(s.inverse(s(q)) - q)) < 1e-12
    assert s.inverse(np.array([[1.0, 2.0]])).shape == (1, 2)


def test_inverse_decreasing_plateau_and_knots():
    s = Spline([5.0, 3.0, 3.0, 1.0])
    assert s.inverse(3.0) == 1.0                     # the first u of the plateau
    assert s.inverse(s(2.5)) == pytest.approx(2.5, abs=1e-12)
    u = np.array([0.0, 0.3, 1.9, 2.0, 5.0])
    s = Spline([0.0, 1.0, 4.0, 4.5, 9.0], knots=u)
    q = np.linspace(0, 5, 77)
    assert np.max(np.abs(s.inverse(s(q)) - q)) < 1e-12


def test_lpchip_is_exp_of_pchip_of_log():
    v = 3.146 ** np.arange(6.0)
    s, base = Spline(v, log=True), Spline(np.log(v))
    u = np.linspace(0, 5, 51)
    assert np.allclose(s(u), np.exp(base(u)), rtol=1e-15)
    assert s.inverse(s(2.3)) == pytest.approx(2.3, abs=1e-12)


def test_nan_query_gives_nan():
    s = Spline([0.0, 1.0, 2.0])
    assert math.isnan(s(float("nan")))
    assert math.isnan(s.inverse(float("nan")))
    assert np.isnan(s(np.array([0.5, np.nan]))).tolist() == [False, True]


@pytest.mark.parametrize("kwargs, message", [
    (dict(values=[1.0, np.nan]), "finite"),
    (dict(values=[1.0, np.inf]), "finite"),
    (dict(values=[1.0]), "at least two"),
    (dict(values=[1.0, -2.0], log=True), "positive"),
    (dict(values=[1.0, 2.0, 3.0], knots=[0.0, 2.0, 1.0]), "strictly increasing"),
    (dict(values=[1.0, 2.0, 3.0], knots=[0.0, 1.0]), "length"),
    (dict(values=[1.0, 2.0], tangents="cubic"), "tangents"),
    (dict(values=[[1.0, 2.0]]), "at least two keys"),
    (dict(values=1.0), r"at least one axis"),                  # (values of any dimension: axis=)
    (dict(values=[0.0, 1.0], axis=1), r"axis 1 is out of range"),
])
def test_bad_keys_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Spline(**kwargs)


def test_inverse_refuses_non_monotone_curves():
    with pytest.raises(ValueError, match="monotone"):
        Spline([0.0, 2.0, 1.0]).inverse(0.5)
    with pytest.raises(ValueError, match="monotone"):
        Spline([0.0, 1.0, 2.0], tangents="regular").inverse(0.5)


def test_the_curve_copies_its_keys():
    v = np.array([0.0, 1.0, 3.0, 4.0])
    u = np.array([0.0, 1.0, 2.5, 3.0])
    s, sk = Spline(v), Spline(v, knots=u)
    before = (s(1.5), s.inverse(2.0), sk(1.5), sk.inverse(2.0))
    v[1], u[1] = 2.9, 2.4                     # the caller edits its arrays afterwards
    assert (s(1.5), s.inverse(2.0), sk(1.5), sk.inverse(2.0)) == before
    with pytest.raises(ValueError):
        s.values[0] = 7.0                     # and the curve's own are read-only


@pytest.mark.parametrize("values, log", [([1.0, 2.0, 4.0, 8.0], False), ([8.0, 4.0, 2.0, 1.0], False),
                                          ([1.0, 2.0, 4.0, 8.0], True), ([8.0, 4.0, 2.0, 1.0], True)])
def test_one_clamping_rule_for_every_y_the_curve_does_not_take(values, log):
    s = Spline(values, log=log)
    first, last = 0.0, 3.0
    low, high = (first, last) if values[0] < values[-1] else (last, first)
    below = [0.5, -np.inf] + ([0.0, -1.0] if log else [])   # LPCHIP: y <= 0 is below every key
    assert all(s.inverse(y) == low for y in below)
    assert s.inverse(100.0) == high and s.inverse(np.inf) == high
    assert s.inverse(values[0]) == first and s.inverse(values[-1]) == last
    assert math.isnan(s.inverse(math.nan))


def test_plateau_gives_its_first_u():
    s = Spline([0.0, 1.0, 1.0, 1.0, 2.0])
    assert s.inverse(1.0) == 1.0
    s = Spline([2.0, 1.0, 1.0, 0.0])
    assert s.inverse(1.0) == 1.0


def test_inverse_arguments():
    s = Spline([0.0, 1.0, 2.0])
    with pytest.raises(TypeError):
        s.inverse(0.5, "fast")                 # method is keyword-only
    for bad in (None, "0.5", 0.5 + 1j, [0.5, "a"]):
        with pytest.raises(TypeError, match="y"):
            s.inverse(bad)
    with pytest.raises(ValueError, match="method"):
        s.inverse(0.5, method="exact")


@pytest.mark.parametrize("values, y, expected", [
    ([0.0, 1.0, 2.0, 2.0], 3.0, 3.0), ([0.0, 1.0, 2.0, 2.0], 2.0, 2.0), ([2.0, 1.0, 1.0], 0.0, 2.0),
    ([3.0, 3.0, 3.0], 4.0, 2.0), ([3.0, 3.0, 3.0], 2.0, 0.0), ([0.0, 0.0, 1.0], -1.0, 0.0)])
def test_end_plateaus_follow_the_clamping_rule(values, y, expected):
    for backend in ("numpy", "jax"):
        s = Spline(values)
        assert float(s.inverse(y, backend=backend)) == expected
        assert math.isnan(float(s.inverse(math.nan, backend=backend)))


def test_end_knots_and_keys_give_their_knots_exactly():
    assert Spline([0.0, 1.0], knots=[-1e20, 0.3]).inverse(1.0) == 0.3
    assert Spline([0.0, 1.0], knots=[-1e20, 0.3]).inverse(5.0) == 0.3
    assert Spline([0.0, 1.0, 2.0], knots=[-1.0, 0.1, 1e17]).inverse(1.0) == 0.1


def test_jax_backend_and_evaluation_check_their_arguments():
    s = Spline([0.0, 1.0, 2.0])
    for bad in (None, "1", 1 + 1j):
        with pytest.raises(TypeError, match="y"):
            s.inverse(bad, backend="jax")
        with pytest.raises(TypeError, match="u"):
            s(bad)
    with pytest.raises(ValueError):
        s.inverse_tables.search[0] = 1.0
    with pytest.raises(TypeError, match="log"):
        Spline([1.0, 2.0], log="no")
    with pytest.raises(ValueError, match="tangents"):
        Spline([1.0, 2.0], tangents=["monotone"])


def _random_curves(rng, count=150):
    for _ in range(count):
        n = int(rng.integers(2, 12))
        u = np.cumsum(rng.uniform(0.01, 2.0, n)) * 10.0 ** rng.uniform(-3, 3)
        v = rng.normal(size=n) * 10.0 ** rng.uniform(-5, 5)
        if rng.random() < 0.3:
            v = np.cumsum(np.abs(v))                       # monotone data too
        yield u, v


def test_knots_give_scipys_pchip_ends_included():
    rng = np.random.default_rng(21)
    for u, v in _random_curves(rng):
        s, ref = Spline(v, knots=u), PchipInterpolator(u, v)
        q = np.concatenate([np.linspace(u[0], u[-1], 400), u])
        scale = np.max(np.abs(v))
        assert np.max(np.abs(s(q) - ref(q))) <= 32 * np.spacing(scale), (u, v)
        # The tangents at the knots, the ends included (SciPy's end rule), in u.
        dref = ref.derivative()(u)
        dours = np.concatenate([s.inverse_tables.m_left / s.inverse_tables.steps,
                                s.inverse_tables.m_right[-1:] / s.inverse_tables.steps[-1:]])
        assert np.allclose(dours, dref, rtol=1e-12, atol=1e-12 * np.max(np.abs(dref)))


def test_flat_ends_are_the_papers():
    u, v = [0.0, 1.0, 3.0, 4.0], [0.0, 1.0, 2.0, 5.0]
    s = Spline(v, knots=u, ends="flat")
    assert s.inverse_tables.m_left[0] == 0.0 and s.inverse_tables.m_right[-1] == 0.0
    assert Spline(v, knots=u).inverse_tables.m_left[0] != 0.0
    with pytest.raises(ValueError, match="ends"):
        Spline(v, knots=u, ends="natural")
    with pytest.raises(ValueError, match="needs knots"):
        Spline(v, ends="one-sided")


def test_from_scipy_is_the_same_curve_and_inverts_monotone_ones():
    from scipy.interpolate import Akima1DInterpolator, CubicHermiteSpline
    rng = np.random.default_rng(22)
    for u, v in _random_curves(rng, 60):
        if u.size < 3:
            continue
        slopes = rng.uniform(-1, 1, u.size) * np.max(np.abs(v))
        for obj in (PchipInterpolator(u, v), Akima1DInterpolator(u, v), CubicHermiteSpline(u, v, slopes)):
            s = Spline.from_scipy(obj)
            q = np.linspace(u[0], u[-1], 300)
            # The scale of the pieces' terms (given slopes can dwarf the values).
            powers = np.diff(u)[None, :] ** np.arange(obj.c.shape[0] - 1, -1, -1)[:, None]
            scale = np.max(np.abs(obj.c) * powers)
            assert np.max(np.abs(s(q) - obj(q))) <= 16 * np.spacing(scale)
            if s.is_monotone():
                y = np.linspace(*sorted((s.values[0], s.values[-1])), 40)    # its range (extrapolate may be False)
                uu = s.inverse(y)
                # y back to within the rounding of u (an ulp of u moves y by P'(u) of them)
                slack = 16 * np.spacing(scale) + 4 * np.abs(obj.derivative()(uu)) * np.spacing(uu)
                assert np.all(np.abs(obj(uu) - y) <= slack)
        assert Spline.from_scipy(PchipInterpolator(u, v)).is_monotone() == bool(
            np.all(np.diff(v) >= 0) or np.all(np.diff(v) <= 0))


def test_from_scipy_refusals():
    from scipy.interpolate import PPoly
    with pytest.raises(TypeError, match="PPoly"):
        Spline.from_scipy([1, 2, 3])
    with pytest.raises(ValueError, match="degree"):
        Spline.from_scipy(PPoly(np.ones((5, 2)), [0.0, 1.0, 2.0]))
    with pytest.raises(ValueError, match="continuous"):
        Spline.from_scipy(PPoly(np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 5.0]]), [0.0, 1.0, 2.0]))
    with pytest.raises(ValueError, match="scalar"):
        Spline.from_scipy(PchipInterpolator([0.0, 1.0, 2.0], np.ones((3, 2))))


def test_vector_keys_are_d_curves_at_once():
    rng = np.random.default_rng(23)
    v = rng.normal(size=(9, 3))
    u = np.cumsum(rng.uniform(0.1, 2.0, 9))
    q = np.concatenate([np.linspace(u[0] - 1, u[-1] + 1, 200), [np.nan]])
    for kwargs in (dict(), dict(knots=u), dict(knots=u, ends="flat"), dict(tangents="regular")):
        s = Spline(v, **kwargs)
        columns = np.stack([Spline(v[:, j], **kwargs)(q) for j in range(3)], axis=-1)
        assert np.array_equal(s(q), columns, equal_nan=True)
        assert s(q).shape == (q.size, 3) and s(float(u[2])).shape == (3,)
    logs = Spline(np.exp(v), log=True)
    assert np.array_equal(logs(q[:-1]), np.stack([Spline(np.exp(v[:, j]), log=True)(q[:-1]) for j in range(3)], axis=-1))
    ref = PchipInterpolator(u, v)
    inside = np.linspace(u[0], u[-1], 300)
    assert np.max(np.abs(Spline(v, knots=u)(inside) - ref(inside))) <= 32 * np.spacing(np.max(np.abs(v)))
    with pytest.raises(ValueError, match="scalar keys"):
        Spline(v).inverse(0.5)
    # Any number of dimensions, the keys along ``axis`` (SciPy's shapes: test_scipy_pchip.py), the
    # other axes independent curves with the bits of separate curves.
    cube = rng.normal(size=(4, 9, 2))
    s = Spline(cube, knots=u, axis=1)
    assert s(q).shape == (4, q.size, 2)
    assert np.array_equal(s(q)[2, :, 1], Spline(cube[2, :, 1], knots=u)(q), equal_nan=True)
