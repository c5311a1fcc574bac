"""sympy re-derives the paper: the cubic of Eq. (12) and its roots, Eqs. (17)-(25).

* :func:`cubic_coefficients` expands Eq. (9) minus y in powers of t and reads
  off A, B, C, D (Eqs. 13-16) in the symbols x1, x2, m1, m2, y.
* :func:`paper_roots` writes the paper's closed form t1, t2, t3 in the
  symbols A, B, C, D, exactly as Eqs. (17)-(25) print it.
* :func:`newton_update` is Eq. (10) applied to f of Eq. (11).
"""
from __future__ import annotations

import sympy as sp

__all__ = ["hermite_basis", "residual", "cubic_coefficients", "paper_roots", "cubic", "newton_update"]

t, y = sp.symbols("t y")
x1, x2, m1, m2 = sp.symbols("x1 x2 m1 m2")
A, B, C, D = sp.symbols("A B C D")


def hermite_basis():
    """Eqs. (5)-(8)."""
    return (2 * t**3 - 3 * t**2 + 1, -2 * t**3 + 3 * t**2, t**3 - 2 * t**2 + t, t**3 - t**2)


def residual():
    """Eq. (11): f(t) = h1 x1 + h2 x2 + h3 m1 + h4 m2 - y."""
    h1, h2, h3, h4 = hermite_basis()
    return h1 * x1 + h2 * x2 + h3 * m1 + h4 * m2 - y


def cubic_coefficients():
    """(A, B, C, D) of Eq. (12), derived from Eqs. (5)-(9), cf. Eqs. (13)-(16)."""
    poly = sp.Poly(sp.expand(residual()), t)
    coeffs = [poly.coeff_monomial(t**k) for k in (3, 2, 1, 0)]
    return tuple(sp.simplify(c) for c in coeffs)


def paper_roots():
    """The paper's t1, t2, t3 (Eqs. 17-25) in the symbols A, B, C, D."""
    a0 = 9 * A * B * C - 27 * A**2 * D - 2 * B**3          # (17)
    a1 = 3 * A * C - B**2                                  # (18)
    a2 = sp.cbrt(2)                                        # (19)
    b0 = a0**2 + 4 * a1**3                                 # (20)
    u0 = 1 / (6 * a2 * A)                                  # (21)
    u1 = 2 * u0 * a1 / a2
    u2 = -a1 * a2 / (3 * A)
    u3 = (a0 + sp.sqrt(b0)) ** sp.Rational(1, 3)           # (22)
    u4 = -B / (3 * A)                                      # (23)
    i3 = sp.I * sp.sqrt(3)
    t1 = 2 * u0 * u3 + u2 / u3 + u4                        # (24)
    t2 = -u0 * u3 * (1 + i3) + u1 / u3 * (1 - i3) + u4     # (25), upper signs
    t3 = -u0 * u3 * (1 - i3) + u1 / u3 * (1 + i3) + u4     # (25), lower signs
    return t1, t2, t3


def cubic():
    """Eq. (12): A t^3 + B t^2 + C t + D."""
    return A * t**3 + B * t**2 + C * t + D


def newton_update():
    """Eq. (10) for f of Eq. (11): t - f(t) / f'(t)."""
    f = residual()
    return t - f / sp.diff(f, t)
