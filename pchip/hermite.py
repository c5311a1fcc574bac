"""The cubic Hermite basis (Eqs. 5-9) and the tangent rules (Eqs. 1-4).

These are the building blocks shared by the paper mirror (:mod:`pchip.paper`),
the keyframe curves (:mod:`pchip.spline`) and the project's own solvers.

Tangent rules for unit steps between keys (Figs. 1-3 of the paper):

* :func:`regular_tangent` -- mean of the adjacent differences (the "regular"
  cubic Hermite / Catmull-Rom interpolant, Figs. 1-3 left);
* :func:`harmonic_tangent` -- harmonic mean, Eqs. (1)-(3) (middle);
* :func:`monotone_tangent` -- harmonic mean with the monotonic constraint of
  Eq. (4) (right); this is the paper's PCHIP.

The harmonic rules use the paper's absolute threshold ``PAPER_EPS = 1e-20``
(Fig. 11): the tangent is zero when |d_{k-1}|, |d_k| or |Delta_k| is below it.

The basis and :func:`hermite` are plain arithmetic (any array type); the
tangent rules follow the calling convention of :mod:`pchip._calling`
(floats or NumPy arrays in, ``rule.kernel(be, ...)`` for other dtypes and
backends).
"""
from __future__ import annotations

import math

import numpy as np

from ._calling import float_or_array

__all__ = ["PAPER_EPS", "basis", "basis_derivative", "hermite", "hermite_derivative", "power_coefficients",
           "power_coefficients_rounded",
           "regular_tangent", "harmonic_tangent", "monotone_tangent", "TANGENT_RULES"]

#: The absolute threshold used throughout the paper's listings (Figs. 8-11).
PAPER_EPS = 1e-20


def basis(t):
    """Hermite basis h1..h4 of Eqs. (5)-(8), evaluated as printed."""
    t2 = t * t
    t3 = t2 * t
    h1 = 2.0 * t3 - 3.0 * t2 + 1.0
    h2 = -2.0 * t3 + 3.0 * t2
    h3 = t3 - 2.0 * t2 + t
    h4 = t3 - t2
    return h1, h2, h3, h4


def basis_derivative(t):
    """d/dt of the basis h1..h4 (for f'(t) in Newton's method, Eq. 10)."""
    t2 = t * t
    return (6.0 * t2 - 6.0 * t, -6.0 * t2 + 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0, 3.0 * t2 - 2.0 * t)


def hermite(x1, x2, m1, m2, t):
    """Eq. (9): y = h1 x1 + h2 x2 + h3 m1 + h4 m2 on the unit segment."""
    h1, h2, h3, h4 = basis(t)
    return h1 * x1 + h2 * x2 + h3 * m1 + h4 * m2


def power_coefficients(x1, x2, m1, m2):
    """Eq. (9) in the power basis: (c2, c3) of x1 + m1 t + c2 t^2 + c3 t^3, written with d = x2 - x1
    (the scale-free order; :func:`pchip.paper.cubic_coefficients` keeps Fig. 11's)."""
    d = x2 - x1
    return 3.0 * d - 2.0 * m1 - m2, m1 + m2 - 2.0 * d


def power_coefficients_rounded(x1, x2, m1, m2):
    """(c2, c3) of :func:`power_coefficients` for scalars, each the double nearest the exact value
    (``math.fsum`` of exact terms): far from the segment, where t^2 and t^3 magnify a coefficient's
    rounding, a cubic that is exactly a line stays a line."""
    c2 = math.fsum((x2, x2, x2, -x1, -x1, -x1, -m1, -m1, -m2))
    c3 = math.fsum((m1, m2, -x2, -x2, x1, x1))
    return c2, c3


def hermite_derivative(x1, x2, m1, m2, t):
    """dy/dt of Eq. (9)."""
    g1, g2, g3, g4 = basis_derivative(t)
    return g1 * x1 + g2 * x2 + g3 * m1 + g4 * m2


def _floats(xp, *arrays):
    """Arrays of a floating dtype (float32, float64 and longdouble are kept)."""
    out = []
    for a in arrays:
        a = xp.asarray(a)
        if not xp.issubdtype(a.dtype, xp.floating):
            a = a.astype(xp.float64)
        out.append(a)
    return out


@float_or_array
def regular_tangent(be, d_prev, d_next):
    """Regular rule: the mean of the adjacent differences, (d_{k-1} + d_k) / 2."""
    d_prev, d_next = _floats(be.xp, d_prev, d_next)
    return 0.5 * (d_prev + d_next)


@float_or_array
def harmonic_tangent(be, d_prev, d_next, eps=PAPER_EPS):
    """Eqs. (2)-(3): m_k = 2 / (1/d_{k-1} + 1/d_k), zero near the singularities.

    As in Fig. 11, m_k = 0 when |d_{k-1}| < eps, |d_k| < eps or
    |Delta_k| < eps.  Without the monotonic constraint the tangent blows up
    where the differences change sign and Delta_k nearly cancels (Fig. 2).
    """
    xp = be.xp
    d_prev, d_next = _floats(xp, d_prev, d_next)
    with np.errstate(all="ignore"):
        delta = 1.0 / d_prev + 1.0 / d_next
        m = 2.0 / delta
    # A zero step, and delta == 0 (opposite steps that cancel), count as below any eps, 0 included
    # (with eps = 0, 1/0 = inf against an overflowing -1/d would make delta NaN).
    zero = (xp.abs(d_prev) < eps) | (xp.abs(d_next) < eps) | (xp.abs(delta) < eps) | (delta == 0) \
        | (d_prev == 0) | (d_next == 0)
    return xp.where(zero, 0.0, m)


@float_or_array
def monotone_tangent(be, d_prev, d_next, eps=PAPER_EPS):
    """Eq. (4): the harmonic tangent, set to zero where d_{k-1} d_k < 0."""
    d_prev, d_next = _floats(be.xp, d_prev, d_next)
    with np.errstate(over="ignore", under="ignore"):  # the product's sign survives both
        opposite = d_prev * d_next < 0.0
    return be.xp.where(opposite, 0.0, harmonic_tangent.kernel(be, d_prev, d_next, eps))


#: The tangent rules by name (``Spline(tangents=...)``).
TANGENT_RULES = {
    "regular": regular_tangent,
    "harmonic": harmonic_tangent,
    "monotone": monotone_tangent,
}
