"""Piecewise polynomials in the power basis: what ``Spline.derivative`` and
``Spline.antiderivative`` return.

A :class:`PiecewisePolynomial` holds, as SciPy's ``PPoly`` does, coefficients
``c`` of shape (degree + 1, pieces, d), highest degree first, of the local
variable u - x_k on [x_k, x_(k+1)], and two outer pieces in u - x_0 and
u - x_n for the curve outside the breakpoints: the end pieces continued
(``extrapolate=True``), the derivatives or integrals of held end values
(what a held ``Spline`` gives: 0 for a derivative, a straight line for an
antiderivative), or none (NaN outside).  Derivatives and antiderivatives are
again piecewise polynomials; a monotone scalar curve (the antiderivative of
a positive one, say) has an :meth:`~PiecewisePolynomial.inverse`.
"""
from __future__ import annotations

import math

import numpy as np

from .hermite import power_coefficients
from .validation import check_order, real_array

__all__ = ["PiecewisePolynomial", "from_hermite", "scipy_shape"]


def scipy_shape(out, x_ndim, trailing, axis):
    """Evaluations of shape x + (d,) in SciPy's shape, values.shape[:axis] + x + values.shape[axis + 1:],
    where ``trailing`` is the values' shape without the interpolation axis."""
    out = out.reshape(out.shape[:x_ndim] + trailing)
    return np.moveaxis(out, list(range(x_ndim)), list(range(axis, axis + x_ndim)))


def _derive(c):
    """Coefficients (highest first, along axis 0) of the derivative."""
    degree = c.shape[0] - 1
    if degree == 0:
        return np.zeros_like(c)
    powers = np.arange(degree, 0, -1).reshape((-1,) + (1,) * (c.ndim - 1))
    return c[:-1] * powers


def _integrate(c, constant):
    """Coefficients of the antiderivative that equals ``constant`` at 0."""
    degree = c.shape[0] - 1
    powers = np.arange(degree + 1, 0, -1).reshape((-1,) + (1,) * (c.ndim - 1))
    return np.concatenate([c / powers, constant[None]], axis=0)


def _horner(c, s):
    """Sum c[i] s^(degree - i) for local variables s broadcast against c[0]."""
    out = np.zeros(np.broadcast_shapes(c.shape[1:], s.shape)) + c[0]
    for coefficient in c[1:]:
        out = out * s + coefficient
    return out


def _shift(c, by):
    """Coefficients in s' = s - by of the polynomial c in s (a Taylor shift)."""
    out = []
    current = c
    for j in range(c.shape[0]):
        out.append(_horner(current, np.asarray(by)) / math.factorial(j))
        current = _derive(current)
    return np.stack(out[::-1], axis=0)


class PiecewisePolynomial:
    """A piecewise polynomial curve (see the module docstring)."""

    def __init__(self, c, x, outer, trailing=None, axis=0):
        self.c = np.asarray(c, dtype=float)          # (degree + 1, pieces, d)
        self.x = np.asarray(x, dtype=float)
        self._outer = outer                           # (left, right) coefficients, or None
        self._trailing, self.axis = trailing, axis

    @property
    def extrapolate(self):
        return self._outer is not None

    def __repr__(self):
        return f"PiecewisePolynomial(degree {self.c.shape[0] - 1}, {self.c.shape[1]} pieces)"

    def __call__(self, u, nu=0):
        u = real_array("u", u)
        nu = check_order(nu)
        curve = self.derivative(nu) if nu else self
        return curve._evaluate(u)

    def _evaluate(self, u):
        x, c = self.x, self.c
        k = np.clip(np.searchsorted(x, u, side="right") - 1, 0, x.size - 2)
        with np.errstate(over="ignore", invalid="ignore"):
            s = (u - x[k])[..., None]
            out = _horner(c[:, k], s)
            below, above = (u < x[0])[..., None], (u > x[-1])[..., None]
            if self._outer is None:
                out = np.where(below | above, np.nan, out)
            else:
                left, right = (o.reshape(o.shape[:1] + (1,) * u.ndim + o.shape[1:]) for o in self._outer)
                out = np.where(below, _horner(left, (u - x[0])[..., None]), out)
                out = np.where(above, _horner(right, (u - x[-1])[..., None]), out)
        out = np.where(np.isnan(u)[..., None], np.nan, out)
        out = self._shaped(out, u.ndim)
        return out if out.ndim else float(out)

    def _shaped(self, out, x_ndim):
        if self._trailing is None:
            return out[..., 0]
        return scipy_shape(out, x_ndim, self._trailing, self.axis)

    def _like(self, c, outer):
        return PiecewisePolynomial(c, self.x, outer, self._trailing, self.axis)

    def derivative(self, nu=1):
        """The ``nu``-th derivative, a piecewise polynomial of degree ``nu`` lower (at least 0)."""
        c, outer = self.c, self._outer
        for _ in range(nu):
            c = _derive(c)
            outer = None if outer is None else tuple(_derive(o) for o in outer)
        return self._like(c, outer)

    def antiderivative(self, nu=1):
        """The ``nu``-th antiderivative, 0 at the first breakpoint, continuous everywhere."""
        c, outer = self.c, self._outer
        h = np.diff(self.x)[:, None]
        for _ in range(nu):
            pieces = _integrate(c, np.zeros(c.shape[1:]))
            ends = _horner(pieces, h)                           # each piece's integral over itself
            start = np.concatenate([np.zeros((1,) + ends.shape[1:]), np.cumsum(ends, axis=0)[:-1]])
            c = _integrate(c, start)
            if outer is not None:
                left = _integrate(outer[0], np.zeros(outer[0].shape[1:]))
                total = start[-1] + ends[-1]
                right = _integrate(outer[1], total)
                outer = (left, right)
        return self._like(c, outer)

    def integrate(self, a, b):
        """The integral over [a, b] (NaN outside the breakpoints without extrapolation)."""
        primitive = self.antiderivative()
        return primitive(float(b)) - primitive(float(a))

    def inverse(self, y):
        """The u with curve(u) = y on a monotone scalar curve (inside the breakpoints; y beyond
        the curve's range gives the nearer end), by bisection to adjacent doubles."""
        if self.c.shape[2] != 1 or self._trailing is not None:
            raise ValueError("inverse needs a scalar curve (one value per u)")
        y = real_array("y", y)
        values = np.array([self._evaluate(np.array(v)) for v in self.x])
        d = np.diff(values)
        if not (np.all(d >= 0) or np.all(d <= 0)) or not self._monotone_pieces():
            raise ValueError("inverse needs a monotone curve: this one changes direction")
        sign = 1.0 if values[-1] >= values[0] else -1.0
        lo = np.full(y.shape, self.x[0])
        hi = np.full(y.shape, self.x[-1])
        target = sign * y
        for _ in range(2200):                       # bisection to adjacent doubles: at most ~2100 halvings
            mid = lo + (hi - lo) / 2
            done = (mid == lo) | (mid == hi)
            if np.all(done):
                break
            below = sign * np.asarray(self._evaluate(mid)) < target
            lo, hi = np.where(~done & below, mid, lo), np.where(~done & ~below, mid, hi)
        f_lo = np.abs(sign * np.asarray(self._evaluate(lo)) - target)
        f_hi = np.abs(sign * np.asarray(self._evaluate(hi)) - target)
        out = np.where(np.isnan(y), np.nan, np.where(f_lo <= f_hi, lo, hi))
        return out if out.ndim else float(out)

    def _monotone_pieces(self):
        """No piece's derivative changes sign strictly inside it."""
        dc = _derive(self.c)[..., 0]
        for k in range(self.c.shape[1]):
            coefficients = np.trim_zeros(dc[:, k], "f")
            if coefficients.size <= 1:
                continue
            h = self.x[k + 1] - self.x[k]
            for r in np.roots(coefficients):
                if abs(r.imag) <= 1e-12 * (1 + abs(r.real)) and 1e-12 * h < r.real < h * (1 - 1e-12):
                    left = _horner(dc[:, k:k + 1], np.array([r.real - 1e-9 * h]))
                    right = _horner(dc[:, k:k + 1], np.array([r.real + 1e-9 * h]))
                    if float(left[0]) * float(right[0]) < 0:
                        return False
        return True


def from_hermite(knots, keys, m_left, m_right, extrapolate, trailing=None, axis=0):
    """The piecewise polynomial of Hermite segments (end values ``keys``, tangents in t = (u - u_k) / h_k),
    with ``extrapolate`` True (end pieces continued), False (NaN) or "hold" (end values held)."""
    keys, m_left, m_right = (np.asarray(a, dtype=float).reshape(np.shape(a)[0], -1) for a in (keys, m_left, m_right))
    h = np.diff(knots)[:, None]
    x1 = keys[:-1]
    c2, c3 = power_coefficients(x1, keys[1:], m_left, m_right)
    c = np.stack([c3 / h ** 3, c2 / h ** 2, m_left / h, x1])
    if extrapolate is False:
        outer = None
    elif extrapolate == "hold":
        outer = (keys[:1], keys[-1:])
    else:
        outer = (c[:, 0], _shift(c[:, -1], h[-1]))
    return PiecewisePolynomial(c, knots, outer, trailing, axis)
