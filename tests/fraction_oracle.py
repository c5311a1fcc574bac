"""An exact oracle for the inverse monotone PCHIP, independent of ``pchip``.

Ground truth for the correct-rounding tests.  Only the standard library is
used (``fractions``, ``math``, ``struct``), and nothing is shared with the
package under test: the tangent rule, the cubic, the conventions and the
rounding are all re-derived here.

The segment
-----------
Keys x1, x2 with neighbours x0, x3 (doubles, taken as exact rationals):

    d0 = x1 - x0, d1 = x2 - x1, d2 = x3 - x2
    m1 = 2 d0 d1 / (d0 + d1) if d0 d1 > 0 else 0      (likewise m2 from d1, d2)
    P(t) = x1 + m1 t + (3 d1 - 2 m1 - m2) t^2 + (m1 + m2 - 2 d1) t^3

An infinite neighbour (x0 or x3 = +-inf) gives the harmonic mean's limit
2 d1 when its difference has the sign of d1, and 0 otherwise.  The Hermite
variants take m1, m2 as given doubles (exact rationals).

How signs are computed (no float arithmetic, no Fraction arithmetic)
--------------------------------------------------------------------
Every finite double is n / 2^k with integers n, k (``float.as_integer_ratio``),
so all the inputs of one segment are integers X_i over one power of two 2^K.
Writing each non-zero tangent as N / S with S = d0 + d1 (resp. d1 + d2) made
positive (N and S negated together), and t = p / q,

    (P(t) - y) * S1 S2 q^3 * 2^K
        = a0 q^3 + a1 p q^2 + a2 p^2 q + a3 p^3
    a0 = S1 S2 (X1 - Y),  a1 = N1 S2,
    a2 = 3 S1 S2 D1 - 2 N1 S2 - N2 S1,  a3 = N1 S2 + N2 S1 - 2 S1 S2 D1,

an exact integer with the sign of P(t) - y (S1, S2, q > 0).  It is then
oriented by sign(x2 - x1) so that it increases with t (+1 when x1 == x2).
For dyadic t (every double, every midpoint of two doubles) q = 2^k and the
powers of q are shifts.

Rounding
--------
For these monotone segments the root t* in (0, 1) is unique.  ``expected``
bisects on the IEEE bit patterns of the doubles in [0, 1] (ordered like the
values) with exact signs, down to two adjacent doubles a < t* < b (an exact
hit returns at once), then reads the sign at the exact midpoint (a + b) / 2:
t* beyond it gives b, short of it a, and a tie gives the one with the even
bit pattern (even mantissa; at binade boundaries the power of two, at 0 the
zero).  So t = 0 is right iff t* <= 2^-1075 and t = 1 iff t* >= 1 - 2^-54.

Conventions (checked first, in this order): NaN in any input -> NaN;
x1 == x2 -> 0.5; y at or beyond x1 (on x1's side) -> 0; at or beyond x2 -> 1.
Signed zero is not distinguished: -0.0 is accepted where 0.0 is expected.
"""
from __future__ import annotations

import math
import struct
from fractions import Fraction

__all__ = [
    "tangents", "residual_sign", "hermite_residual_sign",
    "expected", "expected_hermite",
    "is_correctly_rounded", "is_correctly_rounded_hermite",
    "within_ulps", "within_ulps_hermite",
    "ulp_distance", "ulp_distance_hermite",
    "convention", "hermite_is_monotone", "root_bracket", "is_tie",
    "float_to_bits", "bits_to_float",
]

_ONE_BITS = 0x3FF0000000000000           # bit pattern of 1.0
_TINY = Fraction(1, 1 << 1074)           # 2^-1074, the smallest subnormal


# --- doubles as integers ------------------------------------------------------

def float_to_bits(x):
    """The IEEE-754 bit pattern of the double x, as a non-negative int."""
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def bits_to_float(b):
    """The double with bit pattern b."""
    return struct.unpack("<d", struct.pack("<Q", b))[0]


def _dyadic(t):
    """(p, k) with t == p / 2^k exactly, for a finite double t."""
    n, d = t.as_integer_ratio()
    return n, d.bit_length() - 1


def _midpoint(a, b):
    """(p, k) with (a + b) / 2 == p / 2^k exactly, for finite doubles a, b."""
    pa, ka = _dyadic(a)
    pb, kb = _dyadic(b)
    k = max(ka, kb)
    return (pa << (k - ka)) + (pb << (k - kb)), k + 1


def _sign(v):
    return (v > 0) - (v < 0)


def _is_nan(v):
    return v != v


def _isfinite(v):
    return not (_is_nan(v) or v in (math.inf, -math.inf))


# --- conventions --------------------------------------------------------------

def convention(x1, x2, y, *others):
    """The convention value (NaN, 0.5, 0.0 or 1.0) or None when t* is in (0, 1).

    NaN in any input (``others`` included: the neighbours or the tangents)
    -> NaN; x1 == x2 -> 0.5; y at or beyond x1 on x1's side -> 0.0; y at or
    beyond x2 on x2's side -> 1.0.  All comparisons are exact (float
    comparisons are), infinite y included.
    """
    if any(_is_nan(float(v)) for v in (x1, x2, y, *others)):
        return math.nan
    if x1 == x2:
        return 0.5
    if x2 > x1:
        if y <= x1:
            return 0.0
        if y >= x2:
            return 1.0
    else:
        if y >= x1:
            return 0.0
        if y <= x2:
            return 1.0
    return None


def _matches(t, c):
    """t equals the convention value c (NaN matches NaN; -0.0 matches 0.0)."""
    t = float(t)
    if _is_nan(c):
        return _is_nan(t)
    return t == c


# --- the segment as integers --------------------------------------------------

class _Segment:
    """Integer coefficients a0..a3 and the orientation s; see the module docstring."""

    __slots__ = ("s", "a0", "a1", "a2", "a3")

    def __init__(self, s, a0, a1, a2, a3):
        self.s, self.a0, self.a1, self.a2, self.a3 = s, a0, a1, a2, a3

    def value(self, p, q):
        """The (oriented) integer (P(p/q) - y) S1 S2 q^3 2^K s, q > 0."""
        q2 = q * q
        v = self.a0 * q2 * q + p * (self.a1 * q2 + p * (self.a2 * q + self.a3 * p))
        return self.s * v

    def value_dyadic(self, p, k):
        """As :meth:`value` at t = p / 2^k (powers of q as shifts)."""
        v = (self.a0 << (3 * k)) + p * ((self.a1 << (2 * k)) + p * ((self.a2 << k) + self.a3 * p))
        return self.s * v

    def derivative_dyadic(self, p, k):
        """The oriented d/dt of the same scaled residual, times 2^(2k), at p / 2^k."""
        v = (self.a1 << (2 * k)) + p * ((self.a2 << (k + 1)) + 3 * self.a3 * p)
        return self.s * v

    def sign_dyadic(self, p, k):
        return _sign(self.value_dyadic(p, k))

    def sign_float(self, t):
        return _sign(self.value_dyadic(*_dyadic(t)))

    def sign_at(self, t):
        """Sign at t: a double, an int or a Fraction (any rational)."""
        if isinstance(t, Fraction):
            p, q = t.numerator, t.denominator
            if q & (q - 1) == 0:
                return _sign(self.value_dyadic(p, q.bit_length() - 1))
            return _sign(self.value(p, q))
        if isinstance(t, int):
            return _sign(self.value_dyadic(t, 0))
        t = float(t)
        if not _isfinite(t):
            raise ValueError(f"t must be finite, got {t!r}")
        return self.sign_float(t)


def _scale(values):
    """Integers X_i with values[i] == X_i / 2^K (one K), for finite doubles."""
    ratios = [float(v).as_integer_ratio() for v in values]
    ks = [d.bit_length() - 1 for _, d in ratios]
    K = max(ks)
    return [n << (K - k) for (n, _), k in zip(ratios, ks)], K


def _mul(a, b):
    """a * b, with the factors' trailing zero bits shifted out first.

    Far-apart magnitudes make integers of ~2100 bits that are mostly trailing
    zeros (a huge key over the scale of a tiny one); multiplying only their
    odd parts and shifting is several times faster there.
    """
    if a.bit_length() + b.bit_length() < 1200 or not a or not b:
        return a * b
    za = (a & -a).bit_length() - 1
    zb = (b & -b).bit_length() - 1
    return ((a >> za) * (b >> zb)) << (za + zb)


def _tangent_parts(d_other, d1, other_inf_sign):
    """(N, S) with the tangent N / S, S > 0; ``other_inf_sign`` the sign of an
    infinite neighbouring difference (0 when it is finite)."""
    if other_inf_sign:
        if other_inf_sign == _sign(d1):
            return 2 * d1, 1
        return 0, 1
    if (d_other > 0) == (d1 > 0) and d_other and d1:
        n, s = 2 * _mul(d_other, d1), d_other + d1
        return (-n, -s) if s < 0 else (n, s)
    return 0, 1


def _check_keys(x1, x2, y):
    for name, v in (("x1", x1), ("x2", x2), ("y", y)):
        if not _isfinite(float(v)):
            raise ValueError(f"{name} must be finite, got {v!r}")


def _pchip_segment(x0, x1, x2, x3, y):
    x0, x1, x2, x3, y = (float(v) for v in (x0, x1, x2, x3, y))
    _check_keys(x1, x2, y)
    for name, v in (("x0", x0), ("x3", x3)):
        if _is_nan(v):
            raise ValueError(f"{name} is NaN")
    finite = [x1, x2, y] + [v for v in (x0, x3) if _isfinite(v)]
    ints, _ = _scale(finite)
    X1, X2, Y = ints[:3]
    rest = iter(ints[3:])
    X0 = next(rest) if _isfinite(x0) else None
    X3 = next(rest) if _isfinite(x3) else None
    D1 = X2 - X1
    # an infinite x0 = -inf gives d0 = +inf, x0 = +inf gives d0 = -inf
    D0, inf0 = (X1 - X0, 0) if X0 is not None else (0, -_sign(x0))
    D2, inf2 = (X3 - X2, 0) if X3 is not None else (0, _sign(x3))
    N1, S1 = _tangent_parts(D0, D1, inf0)
    N2, S2 = _tangent_parts(D2, D1, inf2)
    SS = _mul(S1, S2)
    SSD1 = _mul(SS, D1)
    a0 = _mul(SS, X1 - Y)
    a1 = _mul(N1, S2)
    b = _mul(N2, S1)
    a2 = 3 * SSD1 - 2 * a1 - b
    a3 = a1 + b - 2 * SSD1
    return _Segment(_sign(D1) or 1, a0, a1, a2, a3)


def _hermite_segment(x1, x2, m1, m2, y):
    x1, x2, m1, m2, y = (float(v) for v in (x1, x2, m1, m2, y))
    _check_keys(x1, x2, y)
    for name, v in (("m1", m1), ("m2", m2)):
        if not _isfinite(v):
            raise ValueError(f"{name} must be finite, got {v!r}")
    (X1, X2, M1, M2, Y), _ = _scale([x1, x2, m1, m2, y])
    D1 = X2 - X1
    a2 = 3 * D1 - 2 * M1 - M2
    a3 = M1 + M2 - 2 * D1
    return _Segment(_sign(D1) or 1, X1 - Y, M1, a2, a3)


# --- public: tangents and residual signs ---------------------------------------

def tangents(x0, x1, x2, x3):
    """The exact tangents (m1, m2) as Fractions (monotone harmonic rule).

    x1, x2 finite; x0, x3 finite or +-inf (limit 2 d1 when the infinite
    difference has the sign of d1, else 0).
    """
    x0, x1, x2, x3 = (float(v) for v in (x0, x1, x2, x3))
    for name, v in (("x0", x0), ("x1", x1), ("x2", x2), ("x3", x3)):
        if _is_nan(v) or (name in ("x1", "x2") and not _isfinite(v)):
            raise ValueError(f"{name} must be {'finite' if name in ('x1', 'x2') else 'a number'}, got {v!r}")
    d1 = Fraction(x2) - Fraction(x1)

    def tangent(lo, hi):                 # the neighbouring difference hi - lo
        if not _isfinite(lo) or not _isfinite(hi):
            s = _sign(hi) if not _isfinite(hi) else -_sign(lo)
            return 2 * d1 if s == _sign(d1) else Fraction(0)
        d = Fraction(hi) - Fraction(lo)
        return 2 * d * d1 / (d + d1) if d * d1 > 0 else Fraction(0)

    return tangent(x0, x1), tangent(x2, x3)


def residual_sign(x0, x1, x2, x3, y, t):
    """sign(P(t) - y) * sign(x2 - x1) in {-1, 0, 1}, exactly (increasing in t).

    t: a double, an int or a Fraction.  x1 == x2 orients by +1 (P is then
    the constant x1).  Needs x1, x2, y finite.
    """
    return _pchip_segment(x0, x1, x2, x3, y).sign_at(t)


def hermite_residual_sign(x1, x2, m1, m2, y, t):
    """As :func:`residual_sign` for the Hermite cubic with given tangents."""
    return _hermite_segment(x1, x2, m1, m2, y).sign_at(t)


def hermite_is_monotone(x1, x2, m1, m2):
    """Whether the Hermite cubic is monotone on [0, 1] (exact; x1 != x2).

    With alpha = m1 / d1, beta = m2 / d1: alpha, beta >= 0 and, where
    a = alpha + beta - 2, b = 2 alpha + beta - 3, c = alpha + 2 beta - 3 are
    all positive, 3 alpha a >= b^2 (the minimum of P' inside (0, 1)).
    """
    (X1, X2, M1, M2), _ = _scale([x1, x2, m1, m2])
    D1 = X2 - X1
    if D1 == 0:
        return True
    s = _sign(D1)
    a, b, d = s * M1, s * M2, abs(D1)
    if a < 0 or b < 0:
        return False
    A, B, C = a + b - 2 * d, 2 * a + b - 3 * d, a + 2 * b - 3 * d
    if A <= 0 or B <= 0 or C <= 0:
        return True
    return 3 * a * A >= B * B


def _hermite_checked(x1, x2, m1, m2, y):
    seg = _hermite_segment(x1, x2, m1, m2, y)
    if not hermite_is_monotone(x1, x2, m1, m2):
        raise ValueError("the Hermite segment is not monotone on [0, 1]: its root is not unique")
    return seg


# --- the root ----------------------------------------------------------------

def _bracket(seg):
    """(a, b) adjacent doubles with a < t* < b, or (t*, t*) when t* is a double.

    Requires seg.sign(0) < 0 < seg.sign(1).  Bisection on bit patterns.
    """
    lo, hi = 0, _ONE_BITS
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        t = bits_to_float(mid)
        s = seg.sign_float(t)
        if s == 0:
            return t, t
        if s < 0:
            lo = mid
        else:
            hi = mid
    return bits_to_float(lo), bits_to_float(hi)


def _round(seg):
    a, b = _bracket(seg)
    if a == b:
        return a
    s = seg.sign_dyadic(*_midpoint(a, b))
    if s < 0:
        return b
    if s > 0:
        return a
    return a if float_to_bits(a) % 2 == 0 else b


def root_bracket(x0, x1, x2, x3, y):
    """(a, b): adjacent doubles with a < t* < b, or (t*, t*) if t* is a double.

    Only for y strictly inside the segment (no convention applies).
    """
    if convention(x1, x2, y, x0, x3) is not None:
        raise ValueError("a convention applies: t* is not in (0, 1)")
    return _bracket(_pchip_segment(x0, x1, x2, x3, y))


def is_tie(x0, x1, x2, x3, y):
    """True when t* is exactly the midpoint of two adjacent doubles (y inside the segment)."""
    a, b = root_bracket(x0, x1, x2, x3, y)
    return a != b and _pchip_segment(x0, x1, x2, x3, y).sign_dyadic(*_midpoint(a, b)) == 0


def expected(x0, x1, x2, x3, y):
    """The double nearest t* (ties to even), or the convention value."""
    c = convention(x1, x2, y, x0, x3)
    if c is not None:
        return c
    return _round(_pchip_segment(x0, x1, x2, x3, y))


def expected_hermite(x1, x2, m1, m2, y):
    """As :func:`expected` for a monotone Hermite segment.

    m1, m2 are the given tangents (finite doubles, exact).  Unless a
    convention applies, raises ValueError when the cubic is not monotone on
    [0, 1] (:func:`hermite_is_monotone`), as its root need not be unique.
    """
    c = convention(x1, x2, y, m1, m2)
    if c is not None:
        return c
    return _round(_hermite_checked(x1, x2, m1, m2, y))


# --- checks of a given t -------------------------------------------------------

def _as_unit_double(t):
    """float(t) if t is a double in [0, 1] (-0.0 -> 0.0), else None.

    A Fraction (or int) counts only if it is exactly a double.
    """
    v = float(t)
    if not (0.0 <= v <= 1.0):          # NaN too
        return None
    if isinstance(t, (Fraction, int)) and Fraction(v) != t:
        return None
    return v + 0.0


def _correctly_rounded(seg, t):
    t = _as_unit_double(t)
    if t is None:
        return False
    even = float_to_bits(t) % 2 == 0
    if t > 0.0:                         # lower midpoint: t* must not be below it
        s = seg.sign_dyadic(*_midpoint(math.nextafter(t, -1.0), t))
        if s > 0 or (s == 0 and not even):
            return False
    if t < 1.0:                         # upper midpoint: t* must not be above it
        s = seg.sign_dyadic(*_midpoint(t, math.nextafter(t, 2.0)))
        if s < 0 or (s == 0 and not even):
            return False
    return True


def _within(seg, t, k):
    t = _as_unit_double(t)
    if t is None:
        return False
    if k < 0:
        raise ValueError("k must be >= 0")
    b = float_to_bits(t)
    lo = bits_to_float(max(b - k, 0))
    hi = bits_to_float(min(b + k, _ONE_BITS))
    return seg.sign_float(lo) <= 0 <= seg.sign_float(hi)


def is_correctly_rounded(x0, x1, x2, x3, y, t):
    """Whether t is the double nearest t* (ties to even), or the convention value.

    Only the exact signs at the midpoints between t and its neighbouring
    doubles are read (two residual evaluations, no bisection).
    """
    c = convention(x1, x2, y, x0, x3)
    if c is not None:
        return _matches(t, c)
    return _correctly_rounded(_pchip_segment(x0, x1, x2, x3, y), t)


def is_correctly_rounded_hermite(x1, x2, m1, m2, y, t):
    """As :func:`is_correctly_rounded` for a monotone Hermite segment."""
    c = convention(x1, x2, y, m1, m2)
    if c is not None:
        return _matches(t, c)
    return _correctly_rounded(_hermite_checked(x1, x2, m1, m2, y), t)


def within_ulps(x0, x1, x2, x3, y, t, k):
    """Whether t* lies in [t - k ulps, t + k ulps] (k doubles each way, clamped
    to [0, 1]), by the exact signs at those two doubles; or t is the convention value.

    k = 1 is the "faithful" bound: t is one of the two doubles around t*
    (or t* itself).
    """
    c = convention(x1, x2, y, x0, x3)
    if c is not None:
        return _matches(t, c)
    return _within(_pchip_segment(x0, x1, x2, x3, y), t, k)


def within_ulps_hermite(x1, x2, m1, m2, y, t, k):
    """As :func:`within_ulps` for a monotone Hermite segment."""
    c = convention(x1, x2, y, m1, m2)
    if c is not None:
        return _matches(t, c)
    return _within(_hermite_checked(x1, x2, m1, m2, y), t, k)


# --- distance in ulps ----------------------------------------------------------

def _refine(seg, a, b, bits):
    """t* to within 2^-(bits - 52) of the spacing b - a: (approximation, half-width).

    a < t* < b adjacent doubles.  Works on the grid of spacing
    (b - a) 2^-(bits - 52): safeguarded Newton on the exact integer residual,
    then the bracket is *verified* by exact signs at neighbouring grid points
    (falling back to bisection), so the result is rigorous.
    """
    pa, ka = _dyadic(a)
    pb, kb = _dyadic(b)
    k0 = max(ka, kb)
    pa, pb = pa << (k0 - ka), pb << (k0 - kb)
    # Of two adjacent doubles one is an odd multiple of their spacing, so
    # the spacing is exactly 2^-k0.
    assert pb - pa == 1
    extra = bits - 52                                # grid: spacing 2^-extra
    if extra < 2:
        raise ValueError("bits must be >= 54")
    G = k0 + extra
    lo, hi = pa << extra, pb << extra                # f(lo) < 0 < f(hi)
    # Where t* is within a tiny fraction of the spacing from a or b (y next
    # to a key, t* near an end), the cubic is nearly quadratic about that
    # end and Newton from the middle only halves the distance per step.  So
    # first find the scale of t*'s distance from the nearer end: the
    # smallest j with t* within 2^j grid units of it (binary search on j).
    mid = (lo + hi) >> 1
    s = seg.sign_dyadic(mid, G)
    if s == 0:
        return Fraction(mid, 1 << G), Fraction(0)
    end, toward = (hi, -1) if s < 0 else (lo, 1)     # t* between mid and end
    if s < 0:
        lo = mid
    else:
        hi = mid
    j_lo, j_hi = -1, extra - 1                       # j_hi: known to hold
    while j_hi - j_lo > 1:
        j = (j_lo + j_hi) >> 1
        probe = end + toward * (1 << j)
        s = seg.sign_dyadic(probe, G)
        if s == 0:
            return Fraction(probe, 1 << G), Fraction(0)
        if s < 0:
            lo = max(lo, probe)
        else:
            hi = min(hi, probe)
        if (s < 0) == (toward < 0):                  # t* within 2^j of end
            j_hi = j
        else:
            j_lo = j
    c = (lo + hi) >> 1
    for _ in range(200):
        if hi - lo <= 1:
            break
        f = seg.value_dyadic(c, G)
        if f == 0:
            return Fraction(c, 1 << G), Fraction(0)
        if f < 0:
            lo = c
        else:
            hi = c
        fp = seg.derivative_dyadic(c, G)
        nxt = c - f // fp if fp > 0 else (lo + hi) >> 1
        if nxt == c:
            # converged on the grid: close the bracket on the other side
            nxt = c + 1 if f < 0 else c - 1
        if not lo < nxt < hi:
            nxt = (lo + hi) >> 1
        c = nxt
    while hi - lo > 1:                               # bisection, if Newton stalled
        mid = (lo + hi) >> 1
        s = seg.sign_dyadic(mid, G)
        if s == 0:
            return Fraction(mid, 1 << G), Fraction(0)
        if s < 0:
            lo = mid
        else:
            hi = mid
    return Fraction(lo + hi, 1 << (G + 1)), Fraction(1, 1 << (G + 1))


def _spacing_of(t):
    """Spacing of the doubles in the binade of t >= 0 (2^-1074 at 0 and subnormals)."""
    return Fraction(math.ulp(t)) if t > 0 else _TINY


def _distance(seg, t, bits, spacing):
    t = float(t)
    if _is_nan(t):
        return math.nan
    if not _isfinite(t):
        return math.inf
    a, b = _bracket(seg)
    if a == b:
        root, unit = Fraction(a), _spacing_of(a)
    else:
        root, _ = _refine(seg, a, b, bits)
        unit = Fraction(b) - Fraction(a)
        if spacing == "nearest":
            unit = _spacing_of(_round(seg))
    return abs(Fraction(t) - root) / unit


def _check_spacing(spacing):
    if spacing not in ("binade", "nearest"):
        raise ValueError(f"spacing must be 'binade' or 'nearest', got {spacing!r}")


def _distance_convention(t, c):
    t = float(t)
    if _is_nan(c) or _is_nan(t):
        return Fraction(0) if (_is_nan(c) and _is_nan(t)) else math.nan
    if not _isfinite(t):
        return math.inf
    return abs(Fraction(t) - Fraction(c)) / _spacing_of(c)


def ulp_distance(x0, x1, x2, x3, y, t, bits=1100, spacing="binade"):
    """|t - t*| in units of the spacing of doubles at t*, as a Fraction.

    Spacing (``spacing="binade"``, the default): that of the binade
    containing t*, i.e. b - a for the adjacent doubles a <= t* < b; 2^-1074
    for subnormal t*.  With it, a distance <= 1/2 means exactly that t is a
    double nearest t* (the same definition as
    ``pchip.study.ground_truth.ulp_spacing_exponent``).  ``spacing="nearest"``: the
    ``math.ulp`` of the double nearest t*; the two differ only for t* in the
    half ulp below a power of two, which rounds up to it.

    Accuracy: t* is bracketed by exact signs to a width of
    2^-(bits - 52) spacings (``bits`` = 1100: 1100 bits past the leading bit
    of a normal t*), and the midpoint of that bracket is used, so the result
    is within 2^-(bits - 51) of the exact distance (2^-1049 by default),
    rigorously.  Exact when t* is a double.

    Conventions: the distance to the convention value (spacing 2^-1074 at
    0); 0 when t and the convention are both NaN, NaN when only one is; inf
    for infinite t.
    """
    _check_spacing(spacing)
    c = convention(x1, x2, y, x0, x3)
    if c is not None:
        return _distance_convention(t, c)
    return _distance(_pchip_segment(x0, x1, x2, x3, y), t, bits, spacing)


def ulp_distance_hermite(x1, x2, m1, m2, y, t, bits=1100, spacing="binade"):
    """As :func:`ulp_distance` for a monotone Hermite segment."""
    _check_spacing(spacing)
    c = convention(x1, x2, y, m1, m2)
    if c is not None:
        return _distance_convention(t, c)
    return _distance(_hermite_checked(x1, x2, m1, m2, y), t, bits, spacing)


# --- CSS timing functions (cubic-bezier) --------------------------------------

def _bezier_segment(p1x, p2x, x):
    """x(t) - x = -x + 3 p1x t + (3 p2x - 6 p1x) t^2 + (3 p1x - 3 p2x + 1) t^3, exactly."""
    for name, v in (("p1x", p1x), ("p2x", p2x), ("x", x)):
        v = float(v)
        if not (0.0 <= v <= 1.0):
            raise ValueError(f"{name} must lie in [0, 1], got {v!r}")
    (P1, P2, X), K = _scale([p1x, p2x, x])
    return _Segment(1, -X, 3 * P1, 3 * P2 - 6 * P1, 3 * P1 - 3 * P2 + (1 << K))


def expected_bezier(p1x, p2x, x):
    """The double nearest the root t* of the exact CSS curve x(t) = x (ties to even)."""
    if float(x) == 0.0:
        return 0.0
    if float(x) == 1.0:
        return 1.0
    return _round(_bezier_segment(p1x, p2x, x))


def is_correctly_rounded_bezier(p1x, p2x, x, t):
    """Whether t is the double nearest t* for the exact CSS curve (two exact signs)."""
    if float(x) in (0.0, 1.0):
        return _matches(t, float(x))
    return _correctly_rounded(_bezier_segment(p1x, p2x, x), t)


# --- float32 ------------------------------------------------------------------

def _f32_bits(t):
    return struct.unpack("<I", struct.pack("<f", t))[0]


def _f32(b):
    return struct.unpack("<f", struct.pack("<I", b))[0]


def _nearest32(seg):
    """The float32 nearest t* in (0, 1) (ties to even), by bisection on float32 bit patterns."""
    lo, hi = 0, 0x3F800000
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        s = seg.sign_at(Fraction(_f32(mid)))
        if s == 0:
            return _f32(mid)
        lo, hi = (mid, hi) if s < 0 else (lo, mid)
    s = seg.sign_at((Fraction(_f32(lo)) + Fraction(_f32(hi))) / 2)
    if s == 0:
        return _f32(lo if lo % 2 == 0 else hi)
    return _f32(hi if s < 0 else lo)


def expected32(x0, x1, x2, x3, y):
    """The float32 nearest t* of the PCHIP of the given numbers (ties to even), or the convention."""
    c = convention(x1, x2, y, x0, x3)
    return c if c is not None else _nearest32(_pchip_segment(x0, x1, x2, x3, y))


def expected32_hermite(x1, x2, m1, m2, y):
    """As :func:`expected32` for the Hermite segment with the given tangents."""
    c = convention(x1, x2, y, m1, m2)
    return c if c is not None else _nearest32(_hermite_segment(x1, x2, m1, m2, y))


def ulps32(a, b):
    """The distance of two float32 numbers in [0, 1] in float32 ulps (bit patterns; NaN == NaN is 0)."""
    if _is_nan(a) or _is_nan(b):
        return 0 if _is_nan(a) and _is_nan(b) else math.inf
    return abs(_f32_bits(abs(float(a))) - _f32_bits(abs(float(b))))
