"""Hypothesis strategies over the whole range of doubles, for the inverse PCHIP.

* :func:`finite_doubles`: log-uniform magnitudes (a binade 2^e with e
  uniform over [-1074, 1023], then a uniform mantissa in it, so subnormals
  and huge values are as likely as moderate ones), random sign, plus the
  signed zeros and the exact extremes.
* :func:`segments`: (x0, x1, x2, x3, y) tuples of several families (see there).
* :func:`hermite_segments`: (x1, x2, m1, m2, y) with monotone tangents.

Everything drawn is finite.  Values are built from integers with exact
``math.ldexp`` (the subnormal "binades" draw their integer multiple of
2^-1074 directly), so no rounding decides what is drawn.
"""
from __future__ import annotations

import math

from hypothesis import strategies as st

try:                                    # tests/ is not a package; pytest puts it on sys.path
    from . import fraction_oracle as oracle
except ImportError:                     # pragma: no cover - depends on how tests are collected
    import fraction_oracle as oracle

MIN_SUBNORMAL = 5e-324
MIN_NORMAL = 2.2250738585072014e-308
MAX_DOUBLE = 1.7976931348623157e308
E_LO, E_HI = -1074, 1023                 # binade exponents of the doubles
LOG_FRACTION_BITS = 1100

_SPECIAL_MAGNITUDES = (
    MIN_SUBNORMAL, 2 * MIN_SUBNORMAL,
    math.nextafter(MIN_NORMAL, 0.0), MIN_NORMAL, math.nextafter(MIN_NORMAL, 1.0),
    math.nextafter(MAX_DOUBLE, 0.0), MAX_DOUBLE,
)
SPECIALS = (0.0, -0.0) + _SPECIAL_MAGNITUDES + tuple(-v for v in _SPECIAL_MAGNITUDES)


@st.composite
def _magnitude(draw, e_lo=E_LO, e_hi=E_HI):
    """A positive double in a binade 2^e, e uniform in [e_lo, e_hi]."""
    e = draw(st.integers(e_lo, e_hi))
    if e >= -1022:                       # normal: 53-bit mantissa, exact
        m = draw(st.integers(2**52, 2**53 - 1))
        return math.ldexp(m, e - 52)
    # subnormal binade [2^e, 2^(e+1)): multiples j 2^-1074, exact
    j = draw(st.integers(2 ** (e + 1074), 2 ** (e + 1075) - 1))
    return math.ldexp(j, -1074)


def finite_doubles(e_lo=E_LO, e_hi=E_HI, specials=True):
    """Finite doubles, log-uniform in magnitude over binades e_lo..e_hi, either sign.

    With ``specials`` (the default): also the zeros of both signs and the
    extremes 5e-324, 1e-323, the smallest normal 2.2250738585072014e-308 and
    its neighbours, the largest double and its neighbour below, either sign.
    """
    signed = st.builds(lambda s, m: s * m, st.sampled_from((1.0, -1.0)), _magnitude(e_lo, e_hi))
    if not specials:
        return signed
    return st.one_of(signed, signed, signed, st.sampled_from(SPECIALS))


def _finite(v):
    return math.isfinite(v)


def fraction_from(a, b, f):
    """a + f (b - a), 0 <= f <= 1, without overflow (halved where b - a overflows)."""
    d = b - a
    if math.isfinite(d):
        return a + f * d
    return 2.0 * (0.5 * a + f * (0.5 * b - 0.5 * a))


def step_ulps(x, k, up):
    """x moved k doubles towards +inf (``up``) or -inf."""
    target = math.inf if up else -math.inf
    for _ in range(k):
        x = math.nextafter(x, target)
    return x


def useful_fraction_bits(a, b):
    """log2 of span / ulp(a) (at least 1): below 2^-that, a + f (b - a) rounds to a."""
    span = abs(b - a) if math.isfinite(b - a) else MAX_DOUBLE
    if span == 0:
        return 1.0
    return max(1.0, min(float(LOG_FRACTION_BITS), math.log2(span) - math.log2(math.ulp(a)) + 1))


Y_MODES = ("log_fraction", "log_fraction_useful", "log_fraction_useful", "uniform", "uniform",
           "ulps", "ulps", "key", "any")


@st.composite
def _y_for(draw, x1, x2):
    """y for the keys x1, x2: one of several placements (see :func:`segments`)."""
    mode = draw(st.sampled_from(Y_MODES))
    if mode == "any":
        return draw(finite_doubles())
    if mode == "key":
        return draw(st.sampled_from((x1, x2)))
    a, b = draw(st.sampled_from(((x1, x2), (x2, x1))))
    if mode == "ulps":
        return step_ulps(a, draw(st.integers(0, 4)), draw(st.booleans()))
    if mode == "uniform":
        f = draw(_open_unit())
    elif mode == "log_fraction":
        f = 2.0 ** -(draw(_open_unit()) * LOG_FRACTION_BITS)
    else:
        f = 2.0 ** -(draw(_open_unit()) * useful_fraction_bits(a, b))
    return fraction_from(a, b, f)


def _open_unit():
    """Uniform in (0, 1) on the grid 2^-53 (st.floats favours the end points)."""
    return st.integers(1, 2**53 - 1).map(lambda i: i / 2.0**53)


@st.composite
def _separate(draw, x1, x2):
    """x2, moved 1..8 ulps off x1 where they coincide (9 times in 10)."""
    if x1 == x2 and draw(st.integers(0, 9)) > 0:
        x2 = step_ulps(x1, draw(st.integers(1, 8)), draw(st.booleans()))
        if not math.isfinite(x2):
            x2 = step_ulps(x1, 1, x1 < 0)
    return x2


@st.composite
def _independent_keys(draw):
    return tuple(draw(finite_doubles()) for _ in range(4))


@st.composite
def _sorted_keys(draw, e_lo=E_LO, e_hi=E_HI):
    keys = sorted(draw(finite_doubles(e_lo, e_hi)) for _ in range(4))
    return tuple(reversed(keys)) if draw(st.booleans()) else tuple(keys)


@st.composite
def _clustered_keys(draw):
    """Four sorted keys in one binade 2^E (any E), same sign: huge or tiny segments."""
    e = draw(st.integers(E_LO, E_HI))
    keys = sorted(draw(_magnitude(e, e)) for _ in range(4))
    sign = draw(st.sampled_from((1.0, -1.0)))
    keys = [sign * v for v in keys]
    return tuple(reversed(keys)) if draw(st.booleans()) else tuple(keys)


@st.composite
def _far_neighbour_keys(draw):
    """Moderate keys (magnitudes 2^-30..2^30), one neighbour anywhere in the range."""
    base = draw(st.sampled_from((1.0, -1.0))) * draw(_magnitude(-30, 30))
    s0, s1, s2 = (draw(_magnitude(-30, 30)) for _ in range(3))
    x0, x1, x2, x3 = base - s0, base, base + s1, base + s1 + s2
    far = draw(finite_doubles())
    if draw(st.booleans()):
        x0 = far
    else:
        x3 = far
    keys = (x0, x1, x2, x3)
    return tuple(-v for v in keys) if draw(st.booleans()) else keys


@st.composite
def _subnormal_keys(draw):
    """Keys all of magnitude below about 2^-1000 (subnormals likely)."""
    return draw(st.one_of(_sorted_keys(E_LO, -1000),
                          st.tuples(*[finite_doubles(E_LO, -1000)] * 4)))


@st.composite
def _tiny_key(draw):
    """One of x1, x2 zero or tiny (|v| < 2^-1000), the rest anywhere: y near that
    key then has t* near the end to any depth (t* below 2^-1075 included)."""
    keys = [draw(finite_doubles()) for _ in range(4)]
    tiny = draw(st.one_of(st.sampled_from((0.0, -0.0)), finite_doubles(E_LO, -1000, specials=False)))
    keys[draw(st.sampled_from((1, 2)))] = tiny
    return tuple(keys)


@st.composite
def segments(draw):
    """(x0, x1, x2, x3, y): keys of one of the families

    independent whole-range doubles; the same sorted (increasing or
    decreasing); clustered in one binade of any magnitude; moderate keys with
    one far neighbour (huge or tiny, either sign); subnormal-range keys; one
    of x1, x2 zero or tiny and the others anywhere,

    (x1 == x2 is kept one time in ten, else x2 is moved 1..8 ulps off), and
    y one of: a log-uniform fraction f = 2^-U(0, 1100) of the span from x1
    or x2 (f below 2^-1075 gives the key itself); a log-uniform fraction over
    the useful range only, f = 2^-U(0, L) with 2^-L the span's fraction one
    ulp of the key is (so y is rarely the key); a uniform fraction; 0..4
    ulps from x1 or x2 (either way); exactly x1 or x2; any double.  All finite.
    """
    keys = draw(st.one_of(_independent_keys(), _sorted_keys(), _clustered_keys(),
                          _far_neighbour_keys(), _subnormal_keys(), _tiny_key()))
    keys = (keys[0], keys[1], draw(_separate(keys[1], keys[2])), keys[3])
    y = draw(_y_for(keys[1], keys[2]))
    row = keys + (y,)
    if not all(map(_finite, row)):
        # rare: a sum or ulp step left the range; fall back to the key
        row = tuple(v if _finite(v) else keys[1] for v in row)
    return row


@st.composite
def _ratio(draw):
    """A tangent ratio r = m / d1 in [0, 3]: uniform, log-uniform small, or 0, 1, 2, 3."""
    kind = draw(st.sampled_from(("uniform", "uniform", "small", "special")))
    if kind == "uniform":
        return 3.0 * draw(_open_unit())
    if kind == "small":
        return 2.0 ** -(draw(_open_unit()) * LOG_FRACTION_BITS)
    return draw(st.sampled_from((0.0, 1.0, 2.0, 3.0)))


@st.composite
def hermite_segments(draw):
    """(x1, x2, m1, m2, y): a monotone Hermite segment and a target.

    x1, x2 whole-range (independent, or clustered in one binade), d1 = x2 - x1
    finite; m = r d1 with r in [0, 3] (uniform, log-uniform small
    2^-U(0, 1100), or exactly 0, 1, 2, 3), so the tangents have the sign of
    d1 (keys whose difference overflows are both halved, exactly).  Pairs
    whose rounded tangents leave the monotone region (possible only at its
    boundary, e.g. r = 3 for both, or where r d1 overflowed and was clamped)
    are halved, by the oracle's exact test, which puts them well inside it.
    y placed as in :func:`segments`.
    """
    if draw(st.booleans()):
        x1, x2 = draw(finite_doubles()), draw(finite_doubles())
    else:
        e = draw(st.integers(E_LO, E_HI))
        sign = draw(st.sampled_from((1.0, -1.0)))
        x1, x2 = (sign * draw(_magnitude(e, e)) for _ in range(2))
    x2 = draw(_separate(x1, x2))
    d1 = x2 - x1
    if not math.isfinite(d1):            # both keys normal then: halving is exact
        x1, x2 = x1 / 2, x2 / 2
        d1 = x2 - x1
    m1, m2 = draw(_ratio()) * d1, draw(_ratio()) * d1
    if not (math.isfinite(m1) and math.isfinite(m2)):
        m1, m2 = (m if math.isfinite(m) else math.copysign(MAX_DOUBLE, m) for m in (m1, m2))
    if x1 != x2 and not oracle.hermite_is_monotone(x1, x2, m1, m2):
        m1, m2 = m1 / 2, m2 / 2          # well inside the region
    y = draw(_y_for(x1, x2))
    if not math.isfinite(y):
        y = x1
    return x1, x2, m1, m2, y
