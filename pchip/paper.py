"""A faithful mirror of Fridenfalk (2014), readable beside the paper.

Every function follows the paper's equations or its C++ listings (Figs. 7-11)
operation for operation, in IEEE double precision, *including* its absolute
thresholds (1e-20), its acceptance window for roots (|Im t| < 1e-7,
-1e-7 <= Re t <= 1 + 1e-7) and its order of root selection (t2, t1, t3).
Quirks are kept on purpose; the project's own solvers live in
:mod:`pchip.solver`.

All functions take Python floats (and return a float) or NumPy arrays that
broadcast (and return an array), with the same result element by element.
Each is written once, as an array kernel reachable as ``f.kernel(be, ...)``
(see :mod:`pchip._calling`): the same code on arrays of any float dtype
(the study's float32 and x87 rows) or in JAX (``be = pchip.jax.BACKEND``).

Two gaps in the published listings had to be filled:

* **b1 in Poly3 (Fig. 10)** is passed to ``CX_Power`` but never computed.  We
  restore it from Eq. (22), u3 = (a0 + sqrt(b0))^(1/3): b1 = a0 + sqrt(b0) + 0i
  when b0 >= 0 and b1 = a0 + i sqrt(-b0) when b0 < 0 (the complex square root).
* **CX_Inv, CX_Mult, CX_Add, CX_Mk** are declared (Fig. 12) but not listed;
  we use the textbook formulas (1/z = conj(z) / (x^2 + y^2)).
"""
from __future__ import annotations

import numpy as np

from ._calling import float_or_array
from .hermite import (PAPER_EPS, basis, basis_derivative, harmonic_tangent,  # noqa: F401
                      hermite, hermite_derivative, monotone_tangent, regular_tangent)

__all__ = ["ROOT_TOL", "ROOT_NONE", "ROOT_POLY2", "ROOT_T1", "ROOT_T2", "ROOT_T3", "NEWTON_MAX_ITER",
           "PAPER_EPS", "basis", "basis_derivative", "hermite", "hermite_derivative",
           "regular_tangent", "harmonic_tangent", "monotone_tangent",
           "tangents", "pchip", "cubic_coefficients", "poly1", "poly2", "poly3", "cx_power",
           "cx_inv", "cx_mult", "inv_pchip_poly3", "newton_step", "inv_pchip_newton"]

#: Root-acceptance tolerance e0 of Fig. 10.
ROOT_TOL = 1e-7

#: Branch codes returned by ``poly3(..., return_root=True)``.
ROOT_NONE, ROOT_POLY2, ROOT_T1, ROOT_T2, ROOT_T3 = -1, 0, 1, 2, 3

#: Newton's iteration cap (the paper gives none).
NEWTON_MAX_ITER = 100


@float_or_array
def tangents(be, x0, x1, x2, x3):
    """Eqs. (1)-(4) as coded in Fig. 11: the monotone harmonic tangents m1, m2.

    d_k = x_{k+1} - x_k; m_k = 2 / (1/d_{k-1} + 1/d_k), set to 0 when
    d_{k-1} d_k < 0 or when |d_{k-1}|, |d_k| or |Delta_k| < 1e-20.
    """
    d0, d1, d2 = x1 - x0, x2 - x1, x3 - x2
    return monotone_tangent.kernel(be, d0, d1), monotone_tangent.kernel(be, d1, d2)


@float_or_array
def pchip(be, x0, x1, x2, x3, t):
    """Eqs. (1)-(9): the paper's PCHIP on the segment [x1, x2], t in [0, 1]."""
    m1, m2 = tangents.kernel(be, x0, x1, x2, x3)
    return hermite(x1, x2, m1, m2, t)


@float_or_array
def cubic_coefficients(be, x0, x1, x2, x3, y):
    """Eqs. (13)-(16): A, B, C, D of f(t) = A t^3 + B t^2 + C t + D (Eq. 12).

    Evaluated in the order of Fig. 11 (A = 2 x1 - 2 x2 + m1 + m2, ...).
    """
    m1, m2 = tangents.kernel(be, x0, x1, x2, x3)
    A = 2.0 * x1 - 2.0 * x2 + m1 + m2
    B = -3.0 * x1 + 3.0 * x2 - 2.0 * m1 - m2
    C = m1
    D = x1 - y
    return A, B, C, D


def _accept(t):
    """Fig. 8/9 acceptance of a real root: 0 <= t <= 1."""
    return (t >= 0.0) & (t <= 1.0)


@float_or_array
def poly1(be, C, D):
    """Fig. 8: solve C t + D = 0 for 0 <= t <= 1.

    Returns 0.5 when |C| < 1e-20 (so x1 == x2 gives t = 0.5), -1 when the
    root lies outside [0, 1].
    """
    xp = be.xp
    t = -D / C
    return xp.where(xp.abs(C) < PAPER_EPS, 0.5, xp.where(_accept(t), t, -1.0))


@float_or_array
def poly2(be, B, C, D):
    """Fig. 9: solve B t^2 + C t + D = 0 for 0 <= t <= 1, -1 when none.

    Calls Poly1 when |B| < 1e-20; a discriminant below 1e-20 in magnitude is
    treated as a double root; the root -(C - sqrt(c2)) / (2B) is tried first.
    """
    xp = be.xp
    c1 = 1.0 / (2.0 * B)
    c2 = C * C - 4.0 * B * D
    x = -C * c1
    identical = xp.where(_accept(x), x, -1.0)
    c3 = xp.sqrt(xp.where(c2 < 0.0, 0.0, c2))  # the c2 < 0 lanes return -1 anyway
    t1 = -c1 * (C - c3)
    t2 = -c1 * (C + c3)
    distinct = xp.where(_accept(t1), t1, xp.where(_accept(t2), t2, -1.0))
    out = xp.where(c2 < 0.0, -1.0, xp.where(xp.abs(c2) < PAPER_EPS, identical, distinct))
    return xp.where(xp.abs(B) < PAPER_EPS, poly1.kernel(be, C, D), out)


# --- Fig. 7 and Fig. 12: complex helpers, each a (real, imag) pair -----------

@float_or_array
def cx_power(be, bx, by, e):
    """Fig. 7, CX_Power: the principal value of b^e by polar form."""
    xp = be.xp
    L1 = xp.sqrt(bx * bx + by * by)
    L2 = xp.power(L1, e)
    A2 = e * xp.arctan2(by, bx)
    return L2 * xp.cos(A2), L2 * xp.sin(A2)


def cx_inv(x, y):
    """CX_Inv (declared in Fig. 12, not listed): conj(z) / |z|^2."""
    d = x * x + y * y
    return x / d, -y / d


def cx_mult(ux, uy, vx, vy):
    """CX_Mult (Fig. 12): the complex product."""
    return ux * vx - uy * vy, ux * vy + uy * vx


def _poly3(be, A, B, C, D):
    """Fig. 10 in arrays; returns (t, branch code)."""
    xp = be.xp
    e0 = ROOT_TOL
    e1 = 1.0 + e0
    a0 = 9.0 * A * B * C - 27.0 * A * A * D - 2.0 * B * B * B     # Eq. (17)
    a1 = 3.0 * A * C - B * B                                        # Eq. (18)
    a2 = 2.0 ** (1.0 / 3.0)                                         # Eq. (19)
    a3 = 3.0 ** 0.5
    b0 = a0 * a0 + 4.0 * a1 * a1 * a1                               # Eq. (20)
    u0 = 1.0 / (6.0 * a2 * A)                                       # Eq. (21)
    u1 = 2.0 * u0 * a1 / a2
    u2 = -a1 * a2 / (3.0 * A)
    # b1 is used but never computed in Fig. 10; restored from Eq. (22).
    sq = xp.sqrt(xp.abs(b0))
    b1x = xp.where(b0 >= 0.0, a0 + sq, a0)
    b1y = xp.where(b0 >= 0.0, 0.0 * sq, sq)
    u3x, u3y = cx_power.kernel(be, b1x, b1y, 1.0 / 3.0)             # Eq. (22)
    ix, iy = cx_inv(u3x, u3y)
    u4 = -B / (3.0 * A)                                             # Eq. (23)
    v1x, v1y = -u0 * u3x, -u0 * u3y
    v2x, v2y = u1 * ix, u1 * iy
    # Eq. (25), upper signs: t2 = v1 (1 + i sqrt3) + v2 (1 - i sqrt3) + u4
    c1x, c1y = cx_mult(v1x, v1y, 1.0, a3)
    c2x, c2y = cx_mult(v2x, v2y, 1.0, -a3)
    t2x, t2y = c1x + c2x + u4, c1y + c2y + 0.0
    # Eq. (24): t1 = 2 u0 u3 + u2 / u3 + u4
    t1x = 2.0 * u0 * u3x + u2 * ix + u4
    t1y = 2.0 * u0 * u3y + u2 * iy + 0.0
    # Eq. (25), lower signs
    c1x, c1y = cx_mult(v1x, v1y, 1.0, -a3)
    c2x, c2y = cx_mult(v2x, v2y, 1.0, a3)
    t3x, t3y = c1x + c2x + u4, c1y + c2y + 0.0

    def ok(tx, ty):
        return (xp.abs(ty) < e0) & (tx >= -e0) & (tx <= e1)

    ok2, ok1, ok3 = ok(t2x, t2y), ok(t1x, t1y), ok(t3x, t3y)
    t = xp.where(ok2, t2x, xp.where(ok1, t1x, xp.where(ok3, t3x, -1.0)))
    code = xp.where(ok2, ROOT_T2, xp.where(ok1, ROOT_T1, xp.where(ok3, ROOT_T3, ROOT_NONE)))
    small = xp.abs(A) < PAPER_EPS
    t = xp.where(small, poly2.kernel(be, B, C, D), t)
    code = xp.where(small, ROOT_POLY2, code)
    return t, code


@float_or_array
def poly3(be, A, B, C, D, *, return_root=False):
    """Fig. 10: solve A t^3 + B t^2 + C t + D = 0 for a root near [0, 1].

    Eqs. (17)-(25) with the listing's choices: Poly2 when |A| < 1e-20; roots
    tried in the order t2, t1, t3; a root is accepted when |Im t| < 1e-7 and
    -1e-7 <= Re t <= 1 + 1e-7 (so a returned t may lie slightly outside
    [0, 1]); -1 when none is accepted.  ``b1`` is restored from Eq. (22), see
    the module docstring.

    With ``return_root=True`` also returns the branch that answered: 1, 2, 3
    for t1, t2, t3; 0 where |A| < 1e-20 sent it to Poly2 (whatever Poly2
    found); -1 where no root was accepted.
    """
    t, code = _poly3(be, A, B, C, D)
    return (t, code) if return_root else t


@float_or_array
def inv_pchip_poly3(be, x0, x1, x2, x3, y, *, return_root=False):
    """Fig. 11: the analytic inverse of PCHIP, clamped to [0, 1].

    Tangents by Eqs. (1)-(4), coefficients by Eqs. (13)-(16), root by Poly3.
    The -1 of "no root" clamps to 0, and x1 == x2 gives 0.5 (through Poly1).
    With ``return_root=True`` also Poly3's branch code (see :func:`poly3`).
    """
    t, code = _poly3(be, *cubic_coefficients.kernel(be, x0, x1, x2, x3, y))
    t = be.xp.clip(t, 0.0, 1.0)
    return (t, code) if return_root else t


@float_or_array
def inv_pchip_newton(be, x0, x1, x2, x3, y, delta=1e-9, max_iter=NEWTON_MAX_ITER):
    """Eqs. (10)-(11): InvPCHIP by Newton's method from t0 = 0.5.

    t_{n+1} = t_n - f(t_n) / f'(t_n) with f(t) = PCHIP(t) - y, stopping when
    |t_{n+1} - t_n| < delta.  The paper gives neither an iteration cap nor a
    rule for f'(t_n) = 0; we stop after ``max_iter`` (100) steps, and where
    f'(t_n) = 0 the iteration stops at t_n (so x1 == x2, where f' is
    identically 0, returns 0.5 as the analytic method does).  The result is
    clamped to [0, 1] like Fig. 11's.  NaN input stays NaN.  The loop runs
    on the host (``be.xp`` NumPy); the study's
    :func:`pchip.study.paper_jax.paper_newton` is the JAX form of it.
    """
    xp = be.xp
    m1, m2 = tangents.kernel(be, x0, x1, x2, x3)
    t = xp.full_like(y, 0.5)
    active = np.ones(np.shape(y), dtype=bool)
    for _ in range(int(max_iter)):
        if not active.any():
            break
        t_new, flat = newton_step.kernel(be, x1, x2, m1, m2, y, t)
        step = xp.abs(t_new - t)
        t = xp.where(active, t_new, t)
        active &= ~flat & ~(step < delta) & ~xp.isnan(t_new)
    return xp.clip(t, 0.0, 1.0)


@float_or_array
def newton_step(be, x1, x2, m1, m2, y, t):
    """One step of Eq. (10) on f of Eq. (11): (t_{n+1}, f'(t_n) == 0)."""
    f = hermite(x1, x2, m1, m2, t) - y
    fp = hermite_derivative(x1, x2, m1, m2, t)
    flat = fp == 0.0
    return be.xp.where(flat, t, t - f / be.xp.where(flat, 1.0, fp)), flat
