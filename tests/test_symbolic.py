"""pchip.symbolic: sympy re-derives Eqs. (12)-(25)."""
import cmath

import sympy as sp

from pchip import symbolic as S


def test_coefficients_are_eqs_13_to_16():
    A, B, C, D = S.cubic_coefficients()
    assert sp.simplify(A - (2 * (S.x1 - S.x2) + S.m1 + S.m2)) == 0
    assert sp.simplify(B - (3 * (S.x2 - S.x1) - 2 * S.m1 - S.m2)) == 0
    assert sp.simplify(C - S.m1) == 0
    assert sp.simplify(D - (S.x1 - S.y)) == 0


def test_paper_roots_satisfy_vieta():
    t1, t2, t3 = S.paper_roots()
    A, B, C, D = S.A, S.B, S.C, S.D
    assert sp.simplify(sp.expand(t1 + t2 + t3) + B / A) == 0
    assert sp.simplify(sp.expand(t1 * t2 + t1 * t3 + t2 * t3) - C / A) == 0
    assert sp.simplify(sp.expand(t1 * t2 * t3) + D / A) == 0


def test_paper_roots_are_roots_numerically():
    values = {S.A: sp.Rational(13, 10), S.B: sp.Rational(-2, 5), S.C: sp.Rational(1, 4),
              S.D: sp.Rational(-7, 10)}
    cubic = S.cubic().subs(values)
    for root in S.paper_roots():
        r = root.subs(values)
        assert abs(complex(sp.N(cubic.subs(S.t, r), 50))) < 1e-40
        assert cmath.isfinite(complex(sp.N(r)))


def test_newton_update_follows_from_the_cubic():
    A, B, C, D = S.cubic_coefficients()
    cubic = S.cubic().subs({S.A: A, S.B: B, S.C: C, S.D: D})
    from_cubic = S.t - cubic / sp.diff(cubic, S.t)
    assert sp.simplify(S.newton_update() - from_cubic) == 0
