"""SciPy's own PCHIP tests, ported to Spline, and the derivatives, integrals and
extrapolation that SciPy users rely on.

Ported from SciPy 1.17.1, with SciPy's assertions and tolerances:
scipy/interpolate/tests/test_polyint.py -- class TestPCHIP, the PCHIP rows
of test_shapes (check_shape) and test_deriv_shapes, and
TestZeroSizeArrays.test_zero_size_2 -- and
scipy/interpolate/tests/test_interpolate.py, TestPPoly.test_extrapolate_attr.
``pchip(x, y, axis)`` is ``Spline(y, knots=x, extrapolate=True, axis=axis)``
and ``pchip_interpolate(x, y, xq, der)`` is ``Spline(y, knots=x)(xq, nu=der)``;
where SciPy calls ``roots()``, the monotone Spline's ``inverse`` is used.
"""
from __future__ import annotations

import io
import warnings
from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_almost_equal

from pchip import Spline


def pchip(x, y, axis=0):
    return Spline(y, knots=x, extrapolate=True, axis=axis)


def pchip_interpolate(xi, yi, x, der=0):
    curve = pchip(xi, yi)
    if isinstance(der, list):
        return [curve(x, nu=d) for d in der]
    return curve(x, nu=der)


class TestPCHIP:
    def _make_random(self, npts=20):
        rng = np.random.RandomState(1234)
        xi = np.sort(rng.random(npts))
        yi = rng.random(npts)
        return pchip(xi, yi), xi, yi

    def test_overshoot(self):
        p, xi, yi = self._make_random()
        for i in range(len(xi) - 1):
            x1, x2 = xi[i], xi[i + 1]
            y1, y2 = yi[i], yi[i + 1]
            if y1 > y2:
                y1, y2 = y2, y1
            xp = np.linspace(x1, x2, 10)
            yp = p(xp)
            assert ((y1 <= yp + 1e-15) & (yp <= y2 + 1e-15)).all()

    def test_monotone(self):
        p, xi, yi = self._make_random()
        for i in range(len(xi) - 1):
            x1, x2 = xi[i], xi[i + 1]
            y1, y2 = yi[i], yi[i + 1]
            xp = np.linspace(x1, x2, 10)
            yp = p(xp)
            assert ((y2 - y1) * (yp[1:] - yp[:1]) > 0).all()

    def test_cast(self):
        data = np.array([[0, 4, 12, 27, 47, 60, 79, 87, 99, 100],
                         [-33, -33, -19, -2, 12, 26, 38, 45, 53, 55]])
        xx = np.arange(100)
        curve = pchip(data[0], data[1])(xx)
        data1 = data * 1.0
        curve1 = pchip(data1[0], data1[1])(xx)
        assert_allclose(curve, curve1, atol=1e-14, rtol=1e-14)

    def test_nag(self):
        data_str = '''
          7.99   0.00000E+0
          8.09   0.27643E-4
          8.19   0.43750E-1
          8.70   0.16918E+0
          9.20   0.46943E+0
         10.00   0.94374E+0
         12.00   0.99864E+0
         15.00   0.99992E+0
         20.00   0.99999E+0
        '''
        data = np.loadtxt(io.StringIO(data_str))
        pch = pchip(data[:, 0], data[:, 1])
        result_str = '''
           7.9900       0.0000
           9.1910       0.4640
          10.3920       0.9645
          11.5930       0.9965
          12.7940       0.9992
          13.9950       0.9998
          15.1960       0.9999
          16.3970       1.0000
          17.5980       1.0000
          18.7990       1.0000
          20.0000       1.0000
        '''
        result = np.loadtxt(io.StringIO(result_str))
        assert_allclose(result[:, 1], pch(result[:, 0]), rtol=0., atol=5e-5)

    def test_endslopes(self):
        x = np.array([0.0, 0.1, 0.25, 0.35])
        y1 = np.array([279.35, 0.5e3, 1.0e3, 2.5e3])
        y2 = np.array([279.35, 2.5e3, 1.50e3, 1.0e3])
        for pp in (pchip(x, y1), pchip(x, y2)):
            for t in (x[0], x[-1]):
                assert pp(t, 1) != 0

    def test_all_zeros(self):
        x = np.arange(10)
        y = np.zeros_like(x)
        with warnings.catch_warnings():
            warnings.filterwarnings('error')
            pch = pchip(x, y)
        xx = np.linspace(0, 9, 101)
        assert all(pch(xx) == 0.)

    def test_two_points(self):
        x = np.linspace(0, 1, 11)
        p = pchip([0, 1], [0, 2])
        assert_allclose(p(x), 2 * x, atol=1e-15)

    def test_pchip_interpolate(self):
        assert_array_almost_equal(pchip_interpolate([1, 2, 3], [4, 5, 6], [0.5], der=1), np.asarray([1.]))
        assert_array_almost_equal(pchip_interpolate([1, 2, 3], [4, 5, 6], [0.5], der=0), np.asarray([3.5]))
        assert_array_almost_equal(np.asarray(pchip_interpolate([1, 2, 3], [4, 5, 6], [0.5], der=[0, 1])),
                                  np.asarray([[3.5], [1]]))

    def test_roots(self):
        # SciPy: p.roots() == [0.5]; the root of a monotone Spline is its inverse at 0.
        p = pchip([0, 1], [-1, 1])
        assert_allclose(p.inverse(0.0), 0.5)


# --- beyond the port: against SciPy's own evaluation, and exactly ----------------------------------------

def _curves(seed=0, count=20):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n = int(rng.integers(2, 9))
        u = np.cumsum(rng.uniform(0.05, 3.0, n)) - rng.uniform(0, 5)
        v = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3)
        yield u, v


@pytest.mark.parametrize("nu", [0, 1, 2, 3, 4])
def test_derivatives_and_extrapolation_are_scipys(nu):
    from scipy.interpolate import PchipInterpolator
    for u, v in _curves():
        ref = PchipInterpolator(u, v)
        q = np.linspace(u[0] - 2, u[-1] + 2, 301)
        want = ref(q, nu)
        # the size of the nu-th derivative's terms (a straight line's second derivative is rounding noise)
        scale = np.max(np.abs(want)) + np.max(np.abs(v)) / np.min(np.diff(u)) ** nu * 3 ** nu
        assert np.max(np.abs(pchip(u, v)(q, nu) - want)) <= 1e-13 * scale
        held = Spline(v, knots=u)(q, nu)                        # the default: end values held, derivatives 0
        outside = (q < u[0]) | (q > u[-1])
        assert np.all(held[outside] == (np.where(q[outside] < u[0], v[0], v[-1]) if nu == 0 else 0.0))
        assert np.all(np.isnan(Spline(v, knots=u, extrapolate=False)(q, nu)[outside]))


def _exact_cubic(s, k):
    """Segment k's cubic in u as exact Fraction coefficients from the curve's own doubles."""
    tables = s.inverse_tables
    x1, x2, m1, m2, h = (Fraction(float(a)) for a in (tables.keys[k], tables.keys[k + 1], tables.m_left[k],
                                                          tables.m_right[k], tables.steps[k]))
    d = x2 - x1
    return (x1, m1, 3 * d - 2 * m1 - m2, m1 + m2 - 2 * d), h


def test_derivatives_and_integrals_are_within_a_few_ulps_of_the_exact_cubics():
    rng = np.random.default_rng(23)
    for u, v in _curves(seed=23, count=12):
        s = pchip(u, v)
        for k in range(u.size - 1):
            (c0, c1, c2, c3), h = _exact_cubic(s, k)
            for t in [Fraction(1, 3), Fraction(float(rng.uniform(0, 1)))]:
                q = float(Fraction(float(u[k])) + h * t)
                tq = (Fraction(q) - Fraction(float(u[k]))) / h        # the double q's own parameter
                exact = [c1 + tq * (2 * c2 + 3 * c3 * tq), 2 * c2 + 6 * c3 * tq, 6 * c3]
                for nu, e in zip((1, 2, 3), exact):
                    e = e / h ** nu
                    size = abs(c1) / h ** nu + abs(c2) / h ** nu * 4 + abs(c3) / h ** nu * 9      # the terms' size
                    assert abs(Fraction(s(q, nu)) - e) <= 16 * Fraction(2) ** -52 * size, (u, v, k, nu)
        # the whole integral, and one over part of the knots
        exact = sum(h * (c0 + c1 / 2 + c2 / 3 + c3 / 4) for (c0, c1, c2, c3), h
                    in (_exact_cubic(s, k) for k in range(u.size - 1)))
        size = sum(h * (abs(c0) + abs(c1) + abs(c2) + abs(c3)) for (c0, c1, c2, c3), h
                   in (_exact_cubic(s, k) for k in range(u.size - 1)))
        assert abs(Fraction(s.integrate(u[0], u[-1])) - exact) <= 8 * Fraction(2) ** -52 * size


def test_integrals_are_scipys_extrapolated_too():
    from scipy.interpolate import PchipInterpolator
    rng = np.random.default_rng(5)
    for u, v in _curves(seed=5):
        ref, s = PchipInterpolator(u, v), pchip(u, v)
        for _ in range(10):
            a, b = rng.uniform(u[0] - 2, u[-1] + 2, 2)
            want = ref.integrate(a, b)
            size = np.max(np.abs(v)) * (abs(b - a) + 1) + abs(want)
            assert abs(s.integrate(a, b) - want) <= 1e-13 * size
        assert np.isnan(Spline(v, knots=u, extrapolate=False).integrate(u[0] - 1, u[-1]))
        assert Spline(v, knots=u).integrate(u[0] - 1, u[0]) == v[0]           # held


def test_lpchip_derivatives_follow_the_chain_rule_and_integrals_converge():
    import mpmath
    s = Spline([1e-3, 1.0, 1e4, 1e9], log=True)
    u = np.linspace(0.05, 2.95, 11)
    base = Spline(np.log([1e-3, 1.0, 1e4, 1e9]))
    assert_allclose(s(u, 1), s(u) * base(u, 1), rtol=1e-14)
    assert_allclose(s(u, 2), s(u) * (base(u, 2) + base(u, 1) ** 2), rtol=1e-13)
    assert_allclose(s(u, 3), s(u) * (base(u, 3) + 3 * base(u, 1) * base(u, 2) + base(u, 1) ** 3), rtol=1e-13)
    mpmath.mp.dps = 30
    exact = mpmath.quad(lambda x: mpmath.exp(mpmath.mpf(float(base(float(x))))), [0, 1, 2, 3])
    assert abs(s.integrate(0.0, 3.0) - float(exact)) <= 1e-13 * float(exact)


def test_bad_orders_and_modes_are_refused_by_name():
    s = Spline([0.0, 1.0, 3.0])
    for bad in (-1, 1.5, True, "1"):
        with pytest.raises(ValueError, match="nu"):
            s(0.5, nu=bad)
    for bad in ("periodical", None, 2):
        with pytest.raises(ValueError, match="extrapolate"):
            Spline([0.0, 1.0], extrapolate=bad)
    with pytest.raises(ValueError, match="a must be a scalar"):
        s.integrate([0.0, 1.0], 2.0)


def test_matlab_pchip_documentation_example_agrees_with_scipy_extrapolated_points_included():
    """MATLAB's pchip/interp1 documentation: x = -3:3, y = [-1 -1 -1 0 1 1 1],
    xq = -3:.01:3, and interp1(x, y, xq, 'pchip') beyond the ends."""
    from scipy.interpolate import PchipInterpolator
    x = np.arange(-3.0, 4.0)
    y = np.array([-1.0, -1, -1, 0, 1, 1, 1])
    xq = np.concatenate([np.arange(-3.0, 3.005, 0.01), [-4.0, -3.5, 3.5, 4.0]])
    assert_allclose(pchip(x, y)(xq), PchipInterpolator(x, y)(xq), rtol=0, atol=1e-15)
    assert np.all(pchip(x, y)([-4.0, 4.0]) == [-1.0, 1.0])        # flat end cubics continue flat


# --- test_polyint.py: check_shape, test_shapes and test_deriv_shapes (the PCHIP rows) ---------------------

def check_shape(interpolator_cls, x_shape, y_shape, deriv_shape=None, axis=0):
    rng = np.random.RandomState(1234)
    x = [-1, 0, 1, 2, 3, 4]
    s = list(range(1, len(y_shape) + 1))
    s.insert(axis % (len(y_shape) + 1), 0)
    y = rng.rand(*((6,) + y_shape)).transpose(s)
    xi = np.zeros(x_shape)
    yi = interpolator_cls(x, y, axis=axis)(xi)
    target_shape = ((deriv_shape or ()) + y.shape[:axis] + x_shape + y.shape[axis:][1:])
    assert np.shape(yi) == target_shape
    if x_shape and y.size > 0:
        interpolator_cls(list(x), list(y), axis=axis)(list(xi))
    if xi.size > 0 and deriv_shape is None:
        bs_shape = y.shape[:axis] + (1,) * len(x_shape) + y.shape[axis:][1:]
        yv = y[((slice(None,),) * (axis % y.ndim)) + (1,)]
        yv = yv.reshape(bs_shape)
        yi, y = np.broadcast_arrays(yi, yv)
        assert_allclose(yi, y)


SHAPES = [(), (0,), (1,), (6, 2, 5)]


def test_shapes():
    for s1 in SHAPES:
        for s2 in SHAPES:
            for axis in range(-len(s2), len(s2)):
                check_shape(pchip, s1, s2, None, axis)


def test_deriv_shapes():
    def pchip_deriv(x, y, axis=0):
        return pchip(x, y, axis).derivative()

    def pchip_deriv2(x, y, axis=0):
        return pchip(x, y, axis).derivative(2)

    def pchip_antideriv(x, y, axis=0):
        return pchip(x, y, axis).antiderivative()

    def pchip_antideriv2(x, y, axis=0):
        return pchip(x, y, axis).antiderivative(2)

    def pchip_deriv_inplace(x, y, axis=0):
        class P(Spline):
            def __call__(self, x):
                return Spline.__call__(self, x, 1)
        return P(y, knots=x, extrapolate=True, axis=axis)

    for ip in [pchip_deriv, pchip_deriv2, pchip_deriv_inplace, pchip_antideriv, pchip_antideriv2]:
        for s1 in SHAPES:
            for s2 in SHAPES:
                for axis in range(-len(s2), len(s2)):
                    check_shape(ip, s1, s2, (), axis)


@pytest.mark.parametrize('y', [np.zeros((10, 0, 5)), np.zeros((10, 5, 0))])
@pytest.mark.parametrize('axis', [0, 1, 2])
def test_zero_size_2(y, axis):
    x = np.arange(10)
    xval = np.arange(3)
    obj = Spline(y, knots=x)
    assert obj(xval).size == 0
    assert obj(xval).shape == xval.shape + y.shape[1:]
    yt = np.moveaxis(y, 0, axis)
    obj = Spline(yt, knots=x, axis=axis)
    sh = yt.shape[:axis] + (xval.size, ) + yt.shape[axis + 1:]
    assert obj(xval).size == 0
    assert obj(xval).shape == sh


# --- test_interpolate.py: TestPPoly.test_extrapolate_attr, through from_scipy ----------------------------

def test_extrapolate_attr():
    from scipy.interpolate import PPoly
    c = np.array([[-1, 0, 1]]).T             # [ 1 - x**2 ]
    x = np.array([0, 1])
    for extrapolate in [True, False, None]:
        pp = Spline.from_scipy(PPoly(c, x, extrapolate=extrapolate))
        pp_d = pp.derivative()
        pp_i = pp.antiderivative()
        if extrapolate is False:
            assert np.isnan(pp([-0.1, 1.1])).all()
            assert np.isnan(pp_i([-0.1, 1.1])).all()
            assert np.isnan(pp_d([-0.1, 1.1])).all()
            assert pp.inverse(0.0) == 1                 # SciPy: pp.roots() == [1]
        else:
            assert_allclose(pp([-0.1, 1.1]), [1 - 0.1 ** 2, 1 - 1.1 ** 2])
            assert not np.isnan(pp_i([-0.1, 1.1])).any()
            assert not np.isnan(pp_d([-0.1, 1.1])).any()
            # SciPy: pp.roots() == [1, -1]; the monotone branch through the knots reaches 0 at 1,
            # and the continued cubic's values beyond 1 (< 0) invert on it.
            assert pp.inverse(0.0) == 1 and pp.inverse(1 - 1.1 ** 2) == pytest.approx(1.1, rel=1e-15)


def test_the_extrapolated_inverse_is_the_continued_cubics_monotone_root():
    from scipy.interpolate import PchipInterpolator
    u, v = np.array([0.0, 1, 2.5, 3, 5]), np.array([0.0, 1, 1.5, 4, 5])
    ref, s = PchipInterpolator(u, v), pchip(u, v)
    ys = np.array([-2.0, -0.5, 2.0, 5.5])
    got = s.inverse(ys)
    # SciPy's roots with extrapolation: the one on the branch that continues the curve monotonely
    assert np.isnan(got[0])                                   # the left cubic turns before -2
    assert got[1] == pytest.approx(max(ref.solve(-0.5, extrapolate=True)), rel=1e-15)
    assert got[2] == pytest.approx(ref.solve(2.0, extrapolate=False)[0], rel=1e-15)
    assert np.isnan(got[3])                                   # flat at the right end: it turns at once
    assert np.all(np.isnan(Spline(v, knots=u, extrapolate=False).inverse(ys)[[0, 1, 3]]))
    assert Spline(v, knots=u).inverse(-0.5) == 0.0            # held: the end knot


def test_antiderivative_of_a_positive_curve_is_monotone_and_inverts():
    rng = np.random.default_rng(3)
    u = np.cumsum(rng.uniform(0.2, 2.0, 9))
    speed = Spline(rng.uniform(0.5, 3.0, 9), knots=u)
    distance = speed.antiderivative()
    q = np.linspace(u[0], u[-1], 50)
    assert np.allclose(distance.inverse(distance(q)), q, rtol=0, atol=4 * np.spacing(u[-1]))
    assert distance(u[-1]) == pytest.approx(speed.integrate(u[0], u[-1]), rel=1e-14)
    with pytest.raises(ValueError, match="monotone"):
        Spline([0.0, 1.0, -1.0], knots=[0.0, 1.0, 2.0]).antiderivative(2).derivative(1).inverse(0.1)


def test_matlab_interp1_extrapolation_example():
    """MATLAB's interp1 documentation, "Extrapolation Using Two Different Methods":
    x = 1:5, v = [12 16 31 10 6], xq = [0 0.5 1.5 5.5 6], interp1(x, v, xq, 'pchip')
    prints 19.3684 13.6316 13.2105 7.4800 12.5600 (extrapolated points included)."""
    from scipy.interpolate import PchipInterpolator
    x, v = np.arange(1.0, 6.0), np.array([12.0, 16, 31, 10, 6])
    xq = np.array([0, 0.5, 1.5, 5.5, 6])
    ours = pchip(x, v)(xq)
    assert_allclose(ours, [19.3684, 13.6316, 13.2105, 7.4800, 12.5600], rtol=0, atol=5e-5)
    assert_allclose(ours, PchipInterpolator(x, v)(xq), rtol=1e-15)


def test_from_scipy_gives_scipys_derivatives_integrals_and_extrapolated_values():
    from scipy.interpolate import Akima1DInterpolator, CubicHermiteSpline, PchipInterpolator
    rng = np.random.default_rng(11)
    for u, v in _curves(seed=11, count=8):
        if u.size < 3:
            continue
        for obj in (PchipInterpolator(u, v), Akima1DInterpolator(u, v, extrapolate=True),
                    CubicHermiteSpline(u, v, rng.normal(size=u.size))):
            s = Spline.from_scipy(obj)
            q = np.linspace(u[0] - 1, u[-1] + 1, 101)
            for nu in range(4):
                want = obj(q, nu)
                size = np.max(np.abs(want)) + np.max(np.abs(obj.c) / np.min(np.diff(u)) ** nu) * 6 ** nu
                assert_allclose(s(q, nu), want, rtol=1e-12, atol=1e-13 * size)
                assert_allclose(s.derivative(nu)(q), want, rtol=1e-12, atol=1e-13 * size)
            a, b = u[0] - 0.5, u[-1] + 0.7
            assert s.integrate(a, b) == pytest.approx(obj.integrate(a, b), rel=1e-12, abs=1e-12 * np.max(np.abs(v)))
            assert_allclose(s.antiderivative()(q), obj.antiderivative()(q), rtol=1e-12,
                            atol=1e-12 * np.max(np.abs(obj.antiderivative()(q))))


def test_complex_values_are_refused_with_scipys_error_class_and_word():
    with pytest.raises(ValueError, match="real"):
        Spline([1.0, 2.0, 1j, 3.0], knots=[1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="real"):
        Spline([1.0, 2.0, 3.0])(1j)


def test_from_a_scipy_users_attack():
    """An LPCHIP inverse below every value is NaN, not a math domain error; an integral whose
    pieces are +inf and -inf is NaN, as SciPy's."""
    assert np.isnan(Spline([1.0, 2, 8], knots=[0, 1, 2.0], log=True, extrapolate=True).inverse(0.0))
    assert np.isnan(Spline([0.0, 1, 1.5, 3], knots=[0, 1, 3, 4.0], extrapolate=True).integrate(-1e300, 1e300))
    assert np.isnan(Spline([-1.0, 0, 1], knots=[0, 1, 2.0]).integrate(-np.inf, np.inf))


# --- a second SciPy user's attack: the edges of the double range, huge orders, periodic curves ------------

def _exact_derivative(s, u, nu):
    """The nu-th derivative at u of the exact cubic of u's segment (the curve's double keys and tangents)."""
    tables = s.inverse_tables
    k = min(max(int(np.searchsorted(s.knots, u, side="right")) - 1, 0), s.knots.size - 2)
    x1, x2, m1, m2 = (Fraction(float(a[k])) for a in (tables.keys, tables.keys[1:], tables.m_left, tables.m_right))
    h = Fraction(float(s.knots[k + 1])) - Fraction(float(s.knots[k]))
    t = (Fraction(float(u)) - Fraction(float(s.knots[k]))) / h
    c2, c3 = 3 * (x2 - x1) - 2 * m1 - m2, m1 + m2 - 2 * (x2 - x1)
    coefficients = [x1, m1, c2, c3]
    for _ in range(nu):
        coefficients = [j * c for j, c in enumerate(coefficients)][1:]
    return sum(c * t ** j for j, c in enumerate(coefficients)) / h ** nu


@pytest.mark.parametrize("step", [1e-110, 1e-40, 1e40, 1e110])
def test_derivatives_and_antiderivatives_keep_knot_steps_far_from_one(step):
    """Coefficients in each piece's own unit: h^3 under- or overflowing does not touch the derivatives."""
    u = np.array([0.0, 1.0, 2.5, 3.0]) * step
    s = Spline([0.0, 1.0, 3.0, 4.0], knots=u)
    q = np.array([0.3, 1.2, 2.7]) * step
    for nu in (1, 2):
        want = np.array([float(_exact_derivative(s, x, nu)) for x in q])
        if not np.all(np.isfinite(want)) or np.any(np.abs(want) < 1e-290):
            continue
        assert_allclose(s.derivative(nu)(q), want, rtol=1e-14)
        assert_allclose(s(q, nu=nu), want, rtol=1e-14)
    assert s.antiderivative()(u[-1]) == pytest.approx(s.integrate(u[0], u[-1]), rel=1e-14)
    assert s.antiderivative().derivative()(q) == pytest.approx(s(q), rel=1e-14)


def test_slopes_beyond_the_double_range_are_refused_not_zeroed():
    with pytest.raises(ValueError, match="overflow"):
        Spline([0.0, 1e300, 1.5e300], knots=[0.0, 1e-10, 1.0])
    with pytest.raises(ValueError, match="overflow"):
        Spline([0.0, 1e300, 1.5e300, 1.7e300], knots=[0.0, 1.0, 1.0 + 1e-10, 2.0])


def test_lpchip_integrals_to_far_and_infinite_bounds_converge_or_diverge_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        falling = Spline([8.0, 2.0, 1.0], knots=[0.0, 1.0, 2.0], log=True, extrapolate=True)
        rising = Spline([1.0, 2.0, 8.0], knots=[0.0, 1.0, 2.0], log=True, extrapolate=True)
        # mirror images: the same integral from either side
        assert falling.integrate(-np.inf, 0.0) == pytest.approx(rising.integrate(2.0, np.inf), rel=1e-13)
        assert falling.integrate(-1e300, 0.0) == falling.integrate(-np.inf, 0.0)
        assert falling.integrate(0.0, np.inf) == np.inf == falling.integrate(-1e300, 1e300)
        assert Spline([1e-300, 1e-5, 1e300], knots=[0.0, 1, 2], log=True).integrate(0, 2) \
            == pytest.approx(1.4010122108045854e+297, rel=1e-12)      # mpmath, 40 digits, exact cubics
    import mpmath
    mpmath.mp.dps = 30
    base = Spline(np.log([8.0, 2.0, 1.0]), knots=[0.0, 1.0, 2.0], extrapolate=True)
    exact = mpmath.quad(lambda x: mpmath.exp(mpmath.mpf(float(base(float(x))))), [-mpmath.inf, -5, 0])
    assert falling.integrate(-np.inf, 0.0) == pytest.approx(float(exact), rel=1e-12)


def test_the_continued_inverse_reaches_the_ends_of_the_doubles():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = Spline([0.0, 1.0, 2.0], knots=[0.0, 1.0, 2.0], ends="flat", extrapolate=True)
        line = Spline([0.0, 1.0], knots=[0.0, 1.0], extrapolate=True)          # two keys: the straight line
        assert line.inverse(np.inf) == np.inf and line.inverse(-np.inf) == -np.inf
        assert line.inverse(1e300) == 1e300 and line.inverse(-1e300) == -1e300
        assert line.inverse(1.7e308) == 1.7e308
        steep = Spline([0.0, 1e300], knots=[0.0, 1e-8], extrapolate=True)     # slope 1e308: u stays moderate
        assert steep.inverse(1.5e308) == pytest.approx(1.5, rel=1e-15)
        shallow = Spline([0.0, 1e-300], knots=[0.0, 1.0], extrapolate=True)  # y = 1 needs u = 1e300
        assert shallow.inverse(1.0) == pytest.approx(1e300, rel=1e-15)
        assert shallow.inverse(1e10) == np.inf                               # beyond the largest double
        assert np.isnan(s.inverse(5.0))                                      # flat end: it turns at once
        curve = Spline([0.0, 1.0, 2.0, 3.5], knots=[0.0, 1.0, 2.0, 3.0], extrapolate=True)
        far = np.array([-0.7, -0.2, 3.2, 3.6])
        assert_allclose(curve.inverse(curve(far)), far, rtol=1e-15)


def test_from_scipy_keeps_periodic_extrapolation():
    from scipy.interpolate import CubicHermiteSpline
    x = np.array([0.0, 1.0, 2.5, 4.0])
    y = np.array([1.0, 3.0, 2.0, 1.0])
    obj = CubicHermiteSpline(x, y, [0.5, -0.2, -1.0, 0.5], extrapolate="periodic")
    s = Spline.from_scipy(obj)
    assert s.extrapolate == "periodic"
    q = np.linspace(-9.0, 13.0, 97)
    for nu in range(3):
        assert_allclose(s(q, nu), obj(q, nu), rtol=1e-12, atol=1e-13)
    for a, b in ((-3.0, 11.0), (5.5, -7.25), (0.5, 0.75)):
        assert s.integrate(a, b) == pytest.approx(obj.integrate(a, b), rel=1e-12)
    assert_allclose(s.derivative()(q), obj.derivative()(q), rtol=1e-12, atol=1e-13)
    assert np.isnan(s.antiderivative()(-1.0))         # as SciPy's: not periodic, so no extrapolation
    assert np.isnan(obj.antiderivative()(-1.0))
    assert Spline([0.0, 1.0, 3.0], extrapolate="periodic")(2.5) == Spline([0.0, 1.0, 3.0])(0.5)


def test_orders_beyond_the_degree_are_zero_at_once():
    s = Spline([0.0, 1.0, 3.0], knots=[0.0, 1.0, 2.0])
    assert s(0.5, nu=10 ** 18) == 0.0
    assert s.derivative(10 ** 18)(0.5) == 0.0
    assert s.derivative(2).derivative(10 ** 18)(0.5) == 0.0
    with pytest.raises(ValueError, match="nu must be at most"):
        s.antiderivative(10 ** 6)
    with pytest.raises(ValueError, match="up to nu = 3"):
        Spline([1.0, 2.0, 3.0], log=True)(0.5, nu=10 ** 18)


def test_piecewise_polynomials_check_their_arguments_and_extrapolate_per_call():
    s = Spline([0.0, 1.0, 3.0, 3.5], knots=[0.0, 1.0, 2.0, 4.0])
    p = s.derivative()
    for bad in (0.5, True, "1"):
        with pytest.raises(ValueError, match="nu"):
            p.derivative(bad)
        with pytest.raises(ValueError, match="nu"):
            p.antiderivative(bad)
    q = np.linspace(-1.0, 5.0, 13)                     # negative orders swap, as SciPy's
    assert np.array_equal(p.derivative(-1)(q), p.antiderivative(1)(q))
    assert np.array_equal(s.antiderivative(-2)(q), s.derivative(2)(q))
    with pytest.raises(ValueError, match="a must be a scalar"):
        p.integrate([0.0, 1.0], 2.0)
    with pytest.raises(ValueError, match="extrapolate"):
        p(0.5, extrapolate="sometimes")
    continued = Spline([0.0, 1.0, 3.0, 3.5], knots=[0.0, 1.0, 2.0, 4.0], extrapolate=True)
    assert p(5.0) == 0.0                               # held: the derivative of a constant
    assert p(5.0, extrapolate=True) == pytest.approx(continued(5.0, nu=1), rel=1e-15)
    assert np.isnan(p(5.0, extrapolate=False))
    assert p.integrate(-1.0, 5.0, extrapolate=True) == pytest.approx(continued(5.0) - continued(-1.0), rel=1e-14)
    assert p.integrate(-1.0, 5.0) == pytest.approx(s(5.0) - s(-1.0), rel=1e-14)      # held: 3.5 - 0


def test_a_piecewise_inverse_is_the_nearest_double_and_clamps_infinities():
    rng = np.random.default_rng(5)
    u = np.cumsum(rng.uniform(0.2, 2.0, 12))
    distance = Spline(rng.uniform(0.5, 3.0, 12), knots=u).antiderivative()
    y = np.linspace(distance(u[0]), distance(u[-1]), 2001)
    x = distance.inverse(y)
    error = np.abs(distance(x) - y)
    for neighbour in (np.nextafter(x, np.inf), np.nextafter(x, -np.inf)):
        inside = (neighbour >= u[0]) & (neighbour <= u[-1])
        assert np.all(error[inside] <= np.abs(distance(neighbour) - y)[inside])
    assert distance.inverse(np.inf) == u[-1] and distance.inverse(-np.inf) == u[0]
    assert np.isnan(distance.inverse(np.nan))


def test_integrals_of_many_curves_are_the_separate_curves_bits():
    rng = np.random.default_rng(8)
    u = np.cumsum(rng.uniform(0.2, 2.0, 9))
    values = rng.uniform(0.5, 3.0, (9, 5))
    together = Spline(values, knots=u, extrapolate=True).integrate(u[0] - 1.0, u[6] + 0.3)
    apart = [Spline(values[:, j], knots=u, extrapolate=True).integrate(u[0] - 1.0, u[6] + 0.3) for j in range(5)]
    assert together.shape == (5,) and np.array_equal(together, apart)
    logs = Spline(values, knots=u, log=True).integrate(u[1], u[7])
    assert np.array_equal(logs, [Spline(values[:, j], knots=u, log=True).integrate(u[1], u[7]) for j in range(5)])


def test_huge_and_infinite_u_give_the_continued_cubics_limits_not_nan():
    s = Spline([0.0, 1.0, 3.0, 4.0], knots=[0.0, 1.0, 2.0, 3.0], extrapolate=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert s(1e300) == -np.inf and s(np.inf) == -np.inf and s(-1e300) == np.inf == s(-np.inf)
        assert [s(np.inf, nu) for nu in range(5)] == [-np.inf, -np.inf, -np.inf, s(10.0, 3), 0.0]
        assert [s(np.inf, nu, extrapolate="hold") for nu in range(3)] == [4.0, 0.0, 0.0]
        assert all(np.isnan(s(np.inf, nu, extrapolate=False)) for nu in range(3))


def test_values_without_keys_are_refused_by_name():
    for shape in ((0, 3), (1, 3), (0,)):
        with pytest.raises(ValueError, match="at least two keys"):
            Spline(np.zeros(shape))
    with pytest.raises(ValueError, match="at least two keys"):
        Spline(np.zeros((3, 1)), axis=1)


# --- a third attack: empty intervals, overflow at the edges, from_scipy's exact zeros ---------------------

def test_empty_intervals_integrate_to_zero_and_whole_periods_to_the_period():
    from scipy.interpolate import CubicHermiteSpline
    for mode in ("hold", True, False, "periodic"):
        s = Spline([0.0, 1.0, 3.0], extrapolate=mode)
        assert s.integrate(1.0, 1.0) == 0.0
        assert np.array_equal(Spline(np.ones((3, 2)), extrapolate=mode).integrate(0.5, 0.5), [0.0, 0.0])
    x, y = np.array([0.0, 1.0, 2.5, 4.0]), np.array([1.0, 3.0, 2.0, 1.0])
    obj = CubicHermiteSpline(x, y, [0.5, -0.2, -1.0, 0.5], extrapolate="periodic")
    s = Spline.from_scipy(obj)
    for a, b in ((0.0, 4.0), (4.0, 0.0), (1.0, 5.0), (-3.0, 9.0)):
        assert s.integrate(a, b) == pytest.approx(obj.integrate(a, b), rel=1e-13), (a, b)
        assert type(s.derivative().integrate(a, b)) is float
    assert np.isnan(s.integrate(0.0, np.inf)) and np.isnan(s.derivative().integrate(0.0, np.inf))
    assert np.isnan(Spline([0.0, 1.0, 3.0], extrapolate=True).integrate(np.inf, np.inf))
    assert np.isnan(Spline([0.0, 1.0, 3.0]).derivative().integrate(np.inf, np.inf))


def test_no_warning_at_the_edges_of_the_double_range():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(Spline([0.0, 1.0, 3.0], extrapolate="periodic")(np.inf))
        assert Spline([0.0, 1.0, 3.0]).integrate(-1.7e308, 1.7e308) == np.inf
        tiny = Spline([0.0, 1.0, 3.0], knots=[0.0, 1e-300, 2e-300])
        assert tiny.derivative(2)(1e-300) == tiny(1e-300, nu=2) == np.inf      # overflows to inf, not NaN
        huge = Spline([0.0, 1e300, 3e300], knots=[0.0, 1e300, 2e300])
        assert huge.antiderivative()(2e300) == np.inf == huge.integrate(0.0, 2e300)
        assert huge.antiderivative().derivative()(1.5e300) == pytest.approx(huge(1.5e300), rel=1e-14)
        assert Spline([1e308, 1.7e308], knots=[0.0, 1e300], log=True).integrate(0.0, 1e300) == np.inf
        # a whole segment whose mean is finite although x1 + x2 is not (exact: 1.7579166666666666e+308)
        near = Spline([1.7e308, 1.79e308, 1.75e308], knots=[0.0, 1.0, 2.0])
        assert near.integrate(0.0, 1.0) == pytest.approx(1.7579166666666666e+308, rel=1e-15)


def test_from_scipy_keeps_the_exact_zeros_of_lower_degree_pieces():
    from scipy.interpolate import PchipInterpolator, PPoly
    x = [0.0, 1.0, 2.5, 3.0, 4.5]
    line = PPoly([[0.3, 0.3, 0.3, 0.3], [0.7, 1.0, 1.45, 1.6]], x)          # exactly 0.3 u + 0.7
    s = Spline.from_scipy(line)
    for u in (100.0, 1e6, -1e8):
        assert s(u) == pytest.approx(line(u), rel=1e-15)
    assert s(-np.inf) == -np.inf and s(np.inf) == np.inf and s(10.0, nu=2) == 0.0
    quadratic = PchipInterpolator(x, [0.0, 1.0, 1.5, 4.0, 5.0]).derivative()
    q = Spline.from_scipy(quadratic)
    assert q(-1e8, nu=3) == 0.0 and np.sign(q(-np.inf)) == np.sign(quadratic(-1e12))


def test_piecewise_inverse_follows_extrapolate():
    speed = Spline([1.0, 2.0, 3.0], knots=[0.0, 1.0, 2.0], extrapolate=True)
    distance = speed.antiderivative()
    assert distance.inverse(distance(5.0)) == pytest.approx(5.0, rel=1e-15)
    assert distance.inverse(distance(5.0), extrapolate="hold") == 2.0
    assert np.isnan(distance.inverse(distance(5.0), extrapolate=False))
    held = Spline([1.0, 2.0, 3.0], knots=[0.0, 1.0, 2.0]).antiderivative()
    assert held.inverse(held(5.0)) == 2.0                          # its own default: hold


def test_lpchip_derivatives_integrate_and_go_back_down():
    s = Spline([1e-3, 1.0, 1e4, 1e9], log=True)
    d = s.derivative()
    assert d.extrapolate == "hold"
    assert d.integrate(0.2, 2.7) == pytest.approx(s(2.7) - s(0.2), rel=1e-15)
    assert d.antiderivative() is s and s.derivative(2).antiderivative()(1.3) == d(1.3)
    with pytest.raises(ValueError, match="up to nu = 3"):
        s.derivative(4)
    with pytest.raises(ValueError, match="no antiderivative in closed form"):
        d.antiderivative(2)


# --- a third attack: derivative integrals of LPCHIP, short intervals, far periods ---------------------------

def test_lpchip_derivative_integrals_follow_extrapolate():
    import mpmath
    x, y = [0.0, 1.0, 3.0, 4.0, 7.0], [1.0, 30.0, 4.0, 5e3, 9.0]
    periodic = Spline(y, knots=x, log=True, extrapolate="periodic")
    mpmath.mp.dps = 30
    for nu in (1, 2):
        f = periodic.derivative(nu)
        quad = mpmath.quad(lambda u: mpmath.mpf(float(f(float(u)))), mpmath.linspace(-2, 9, 23))
        assert f.integrate(-2.0, 9.0) == pytest.approx(float(quad), rel=1e-9), nu
    held = Spline(y, knots=x, log=True)
    assert held.derivative(2).integrate(-2.0, 9.0) == pytest.approx(held(7.0, nu=1) - held(0.0, nu=1), rel=1e-15)


def test_periodic_bounds_far_apart_keep_the_rest():
    s = Spline([0.0, 1.0, 0.0, -1.0, 0.0], knots=[0.0, 1.0, 2.0, 3.0, 4.0], extrapolate="periodic")
    assert s.integrate(0.1, 4e16) == pytest.approx(-s.integrate(0.0, 0.1), rel=1e-12)


def test_short_intervals_near_a_knot_keep_their_digits():
    from scipy.interpolate import PchipInterpolator
    u, v = [0.0, 3.0, 10.0], [0.0, 1.0, 3.0]
    s, ref = Spline(v, knots=u), PchipInterpolator(u, v)
    for a, b in ((3 - 1e-12, 3 - 5e-13), (1e-12, 2e-12), (10 - 3e-9, 10 - 1e-9)):
        assert s.integrate(a, b) == pytest.approx(ref.integrate(a, b), rel=1e-9), (a, b)


def test_slopes_that_underflow_are_refused():
    with pytest.raises(ValueError, match="underflow"):
        Spline(np.array([0.0, 1.0, 3.0, 4.0]) * 1e-300, knots=np.array([0.0, 1.0, 2.0, 3.0]) * 1e200)
    assert Spline([0.0, 5e-324, 1e-323], knots=[0.0, 0.5, 1.0])(0.5) == 5e-324   # subnormal, no digits lost


def test_the_continued_inverse_at_the_ends_of_the_doubles_raises_no_warning():
    big = np.finfo(float).max
    s = Spline([-big / 4, 0.0, big / 4], knots=[-big / 4, 0.0, big / 4], extrapolate=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for y in (big, -big, np.inf):
            s.inverse(y)
        decaying = Spline([9.0, 5.0, 4.0, 3.0, 1.0], knots=[0.0, 1.0, 3.0, 4.0, 7.0], log=True, extrapolate=True)
        assert decaying(np.inf) == 0.0 and decaying.inverse(0.0) == np.inf      # exp's limit, beyond the doubles
        assert np.isnan(decaying.inverse(-1.0))


def test_piecewise_inverse_of_a_curve_whose_values_overflow_at_the_knots():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        distance = Spline([1e300, 2e300, 3e300], knots=[0.0, 1e10, 2e10]).antiderivative()
        assert distance(1e10) == np.inf
        u = distance.inverse(1e305)                                       # about 1e5 - 0.5
        assert 9e4 < u < 1.1e5 and distance(u) == pytest.approx(1e305, rel=1e-14)
        with pytest.raises(ValueError, match="monotone"):
            big = np.finfo(float).max
            Spline([-big / 4, 0.0, big / 4], knots=[-big / 4, 0.0, big / 4]).antiderivative().inverse(1e300)
