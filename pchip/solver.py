"""The project's own inverse PCHIP: fast, or correctly rounded.

``inverse(x0, x1, x2, x3, y, *, method="accurate" | "fast")`` finds t in
[0, 1] with PCHIP(t) = y on the segment [x1, x2] of the monotone harmonic
PCHIP (Eqs. 1-9), for every finite double input:

* ``method="accurate"`` returns the double nearest the exact root of the
  given doubles (correct rounding, ties to even), and proves it on every
  call: the exact residual's sign at the two midpoints between t and its
  neighbouring doubles (exact in double-double) is read with a rigorous
  error bound (:func:`_certify`); the rare inversions it cannot decide --
  the root within about 2^-92 of a midpoint, or magnitudes beyond what
  double-double can represent -- are settled exactly by integer arithmetic
  (:mod:`pchip.exact`).
* ``method="fast"``: a safeguarded Halley iteration in double precision on
  scale-free ratios, within 8 ulps of the exact root on every finite input
  (``tests/test_whole_range.py``), never NaN nor outside [0, 1] for finite
  input.

How the fast method stays scale-free:

* **No absolute thresholds.**  Only ratios of differences enter:
  s = (y - x1) / (x2 - x1), and the tangent ratios
  alpha = m1 / d1 = 2 q0 / (q0 + 1), beta = m2 / d1 = 2 q2 / (q2 + 1) with
  q0 = d0 / d1, q2 = d2 / d1, zero where the neighbouring differences differ
  in sign (Eq. 4).  In those terms the segment is
  p(t) = alpha t + (3 - 2 alpha - beta) t^2 + (alpha + beta - 2) t^3 with
  p(0) = 0, p(1) = 1, whatever the scale or direction of the data, so
  multiplying every input by 2^k gives bit-identical t.  Data near the ends
  of the exponent range is first scaled by an exact power of two.
* **Solve near t = 0, where doubles are dense.**  For s > 1/2 the mirrored
  segment is solved (alpha and beta swapped, target (x2 - y) / (x2 - x1)).
* **A good start.**  The quadratic expansion at t = 0 is inverted in the
  stable form 2 s / (alpha + sqrt(alpha^2 + 4 c s)); it is exact as the end
  tangent flattens (m = 0), where Newton converges only linearly.
* **Targets below the double range.**  When y - x1 is tiny against the span
  (s < 2^-898, possibly below the smallest double), s is kept as a
  mantissa and an exponent, taken from y - x1 before any scaling, and the
  root, then below 2^-448, is that of the quadratic (the cubic term is
  2^-448 of it), solved in the scaled variable t 2^k (:func:`_tiny_root`).
* **Safeguarded Halley iteration**, a fixed number of steps, with a bracket
  from the residual's sign; a step leaving it is replaced by bisection.

Conventions (both methods): NaN in any input gives NaN, and so does an
infinite x1 or x2; an infinite neighbour x0 or x3 gives the tangent's limit;
x1 == x2 gives 0.5 as in the paper; y at or beyond x1 gives 0 and at or
beyond x2 gives 1 (clamping); decreasing segments are handled alike.

The solver is written once against a backend ``be`` (:mod:`pchip.backend`
for NumPy arrays and Python floats, :mod:`pchip.jax` for JAX), with a fixed
number of iterations so that it traces under ``jit``.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from . import doubledouble as ddm
from . import exact
from .backend import NUMPY, SCALAR
from .validation import real_float, real_arrays

__all__ = ["inverse", "inverse_hermite", "solve", "solve_hermite", "check_method", "check_monotone_tangents",
           "METHODS", "DEFAULT_METHOD"]

METHODS = ("fast", "accurate")
#: One default for every inverse of the package (pchip.inverse,
#: pchip.jax.inverse, Spline.inverse): the correctly rounded one.
DEFAULT_METHOD = "accurate"

#: Safeguarded Halley steps in double precision: the fast method's, and the
#: accurate method's before its certificate (which needs t within 16 ulps).
FAST_ITERATIONS = 3
ACCURATE_ITERATIONS = 3
#: Hermite segments may have tangent ratios up to 3 (knots), where Halley's
#: steps start further away: one more keeps the certificate deciding them.
HERMITE_ACCURATE_ITERATIONS = 4
#: Further certified Newton steps for the Hermite candidates the first one leaves undecided.
HERMITE_EXTRA_STEPS = 3
#: A step this small relative to t counts as converged.
_CONVERGED = 2.0 ** -48
#: s below 2^_TINY_S (as mantissa in (1/2, 2) and exponent) is solved by _tiny_root.
_TINY_S = -898
#: The certificate's bound on its own rounding errors, relative to the sum of
#: the residual's absolute terms, and absolute (underflow, XLA's flush to zero).
_CERT_RELATIVE = 2.0 ** -92
_CERT_ABSOLUTE = 2.0 ** -990
#: The certificate decides only t >= 2^-960 (below, products underflow).
_CERT_SMALLEST_T = 2.0 ** -960
#: ... and only a Newton correction of at most 2^-49 t (Taylor's formula below).
_CERT_LARGEST_STEP = 2.0 ** -49


def check_method(method):
    """Raise ValueError unless ``method`` is one of :data:`METHODS`."""
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")


# --- the fast method: ratios and a safeguarded Halley iteration --------------

def _tangent_ratios(be, q0, q2):
    """Both tangent ratios 2 q / (q + 1) (q = d_other / d1) with one division.

    q <= 0 (a sign change, or a zero step) gives 0; q is capped at 2^200, where
    the ratio is 2 to double precision, so the common denominator cannot overflow.
    """
    q0 = be.clip(q0, 0.0, 2.0 ** 200)
    q2 = be.clip(q2, 0.0, 2.0 ** 200)
    r = be.divide(2.0, (q0 + 1.0) * (q2 + 1.0))
    return q0 * (q2 + 1.0) * r, q2 * (q0 + 1.0) * r


def _start(be, s, a, b):
    """Initial t for s <= 1/2 from the quadratic expansion a t + c t^2 = s at t = 0."""
    c = 3.0 - 2.0 * a - b
    g = be.divide(2.0 * s, a + be.sqrt(be.maximum(a * a + 4.0 * c * s, 0.0)))
    g = be.where(be.isfinite(g), g, s)
    return be.clip(g, 0.0, 1.0)


def _halley(be, s, a, b, iterations):
    """Solve a t + c2 t^2 + c3 t^3 = s (0 < s <= 1/2) by safeguarded Halley steps.

    Each step keeps a bracket [lo, hi] from the residual's sign; a step
    leaving it is replaced by bisection.  A step of a few ulps counts as
    converged and is taken as is, so that rounding noise in the residual's
    sign near the root never triggers a bisection jump.
    """
    c2 = 3.0 - 2.0 * a - b
    c3 = (a + b) - 2.0
    c2_2, c3_3, c3_6 = 2.0 * c2, 3.0 * c3, 6.0 * c3
    where, divide, absolute = be.where, be.divide, be.abs
    t = _start(be, s, a, b)
    lo = 0.0 * t
    hi = lo + 1.0
    for _ in range(iterations):
        r = t * (a + t * (c2 + t * c3)) - s
        dp = a + t * (c2_2 + c3_3 * t)
        dpp = c2_2 + c3_6 * t
        lo = where(r < 0, t, lo)
        hi = where(r > 0, t, hi)
        t_new = t - divide(2.0 * r * dp, 2.0 * dp * dp - r * dpp)
        converged = absolute(t_new - t) <= _CONVERGED * absolute(t)
        inside = converged | ((t_new >= lo) & (t_new <= hi))
        t = where(r == 0, t, where(inside, t_new, 0.5 * (lo + hi)))
    return t


_SPLIT = 134217729.0      # 2^27 + 1, Dekker's splitting constant


def _polish(be, t, s, a, b):
    """One Newton step on a residual evaluated as if in twice the precision.

    The Halley iterate is limited by the double evaluation of p(t) - s and
    of its coefficients c2 = 3 - 2a - b, c3 = a + b - 2 (each errs by about
    2^-53 of p, which near t = 1/2, where p' can be as small as 1/2 and
    ulp(t) = 2^-54, is a few ulps of t).  Here the coefficients' rounding
    errors are recovered exactly (TwoSum) and the Horner evaluation is
    compensated (Graillat, Langlois & Louvet 2005: error-free products by
    Dekker's splitting, error-free sums), so the step leaves only the
    rounding of s, a and b.  Written out, with no helper calls, because it
    runs on Python floats one inversion at a time too.
    """
    m = -2.0 * a                                   # exact
    c2 = 3.0 + m
    z = c2 - 3.0
    e2 = (3.0 - (c2 - z)) + (m - z)
    u = c2 - b
    z = u - c2
    e2 = e2 + ((c2 - (u - z)) + (-b - z))
    c2 = u
    c3 = a + b
    z = c3 - a
    e3 = (a - (c3 - z)) + (b - z)
    u = c3 - 2.0
    z = u - c3
    e3 = e3 + ((c3 - (u - z)) + (-2.0 - z))
    c3 = u
    q = _SPLIT * t
    th = q - (q - t)
    tl = t - th
    v, err = c3, e3
    for coefficient, coefficient_error in ((c2, e2), (a, 0.0), (-s, 0.0)):
        p = v * t                                  # TwoProduct(v, t)
        q = _SPLIT * v
        vh = q - (q - v)
        vl = v - vh
        pe = ((vh * th - p) + vh * tl + vl * th) + vl * tl
        v = p + coefficient                        # TwoSum(p, coefficient)
        z = v - p
        se = (p - (v - z)) + (coefficient - z)
        err = err * t + ((pe + se) + coefficient_error)
    dp = a + t * (2.0 * c2 + 3.0 * c3 * t)
    step = be.divide(v + err, dp)
    return be.where(be.abs(step) <= 2.0 ** -30 * t, t - step, t)


def _tiny_root(be, s_m, s_e, a, b):
    """The root of a t + c2 t^2 = s for s = s_m 2^s_e below 2^-898 (s_m in (1/2, 2)).

    The root is below 2^-448, so the cubic term is negligible (2^-448 of the
    quadratic one).  With t = u 2^-k, k = floor(-s_e / 2), the equation is
    a 2^k u + c2 u^2 = sigma, sigma = s 2^(2k) in [1/4, 2), solved in the stable
    form; where a 2^k > 2^30 the quadratic term is below 2^-57 of the linear
    one and t = s / a.  Only exact scalings and one final rounding (possibly
    to a subnormal) are involved.
    """
    c2 = 3.0 - 2.0 * a - b
    k = (-s_e) // 2
    sigma = be.ldexp(s_m, s_e + 2 * k)
    a_k = be.ldexp(a, k)
    linear = a_k > 2.0 ** 30
    t_linear = be.ldexp(be.divide(s_m, a), s_e)
    a_q = be.minimum(a_k, 2.0 ** 30)
    u = be.divide(2.0 * sigma, a_q + be.sqrt(be.maximum(a_q * a_q + 4.0 * c2 * sigma, 0.0)))
    u = be.where(sigma > 0, u, 0.0)      # s flushed to 0 (XLA): t = 0, not 0 / 0
    return be.where(linear, t_linear, be.ldexp(u, -k))


def _solve_ratios(be, x1, x2, y, scaled, alpha, beta, iterations, polish=True):
    """t from the segment's ratios, mirrored to solve near t = 0.

    ``scaled = (k1, k2, ky, d1, inv_d1, down)``: the rescaled end values and
    target, d1 = k2 - k1, its reciprocal, and the mask of data scaled down
    (where a tiny y - x1 is taken from the unscaled values instead).
    ``polish=False`` skips :func:`_polish` (the accurate method's certificate
    takes its own Newton step).
    """
    where = be.where
    k1, k2, ky, d1, inv_d1, down = scaled
    n_lo = ky - k1
    mirror = n_lo * inv_d1 > 0.5
    n = where(mirror, k2 - ky, n_lo)
    a = where(mirror, beta, alpha)
    b = where(mirror, alpha, beta)
    s = be.divide(n, d1)
    t = _halley(be, s, a, b, iterations)
    # Below t = 1/4 the double evaluation's error is already within an ulp or
    # two of t (it scales with t); above, where ulp(t) stops shrinking with
    # the residual's size, polish (the same selection on every backend).
    wide = t > 0.25
    if polish and be.some(wide):
        t = be.where(wide, _polish(be, t, s, a, b), t)
    # Targets below the double range, as mantissa and exponent (an element
    # outside `maybe` has s >= 2^-890, so it is not tiny: skipping is exact).
    maybe = down | (be.abs(s) < 2.0 ** -890)
    if be.some(maybe):
        raw = where(mirror, x2 - y, y - x1)
        use_raw = down & be.isfinite(raw)
        n_m, n_e = be.frexp(where(use_raw, raw, n))
        d_m, d_e = be.frexp(d1)
        s_e = n_e - d_e - be.exponent_where(use_raw, 64, 0)
        t = where(s_e < _TINY_S, _tiny_root(be, be.divide(n_m, d_m), s_e, a, b), t)
    return be.clip(where(mirror, 1.0 - t, t), 0.0, 1.0)


def _fast_pchip(be, x0, x1, x2, x3, y, iterations, polish=True):
    (k1, k2, k0, k3, ky), down = be.rescale(x1, x2, x0, x3, y)
    d1 = k2 - k1
    inv_d1 = be.reciprocal(d1)
    alpha, beta = _tangent_ratios(be, (k1 - k0) * inv_d1, (k3 - k2) * inv_d1)
    return _solve_ratios(be, x1, x2, y, (k1, k2, ky, d1, inv_d1, down), alpha, beta, iterations, polish)


def _fast_hermite(be, x1, x2, m1, m2, y, iterations, polish=True):
    (k1, k2, km1, km2, ky), down = be.rescale(x1, x2, m1, m2, y)
    d1 = k2 - k1
    inv_d1 = be.reciprocal(d1)
    return _solve_ratios(be, x1, x2, y, (k1, k2, ky, d1, inv_d1, down),
                         km1 * inv_d1, km2 * inv_d1, iterations, polish)


def _conventions(be, x1, x2, y, *others):
    """(mask, value) of the inversions the conventions settle (on the unscaled inputs)."""
    where, le, isnan = be.where, be.less_equal, be.isnan
    up = be.less(x1, x2)
    below = where(up, le(y, x1), le(x1, y))
    above = where(up, le(x2, y), le(y, x2))
    same = be.equal(x1, x2)
    value = where(same, 0.5, where(below, 0.0, 1.0))
    nan = isnan(y) | be.logical_not(be.isfinite(x1) & be.isfinite(x2))
    for v in others:
        nan = nan | isnan(v)
    return below | above | same | nan, where(nan, math.nan, value)


# --- the accurate method: a certificate of correct rounding ------------------

def _tangent_dd(be, seg, other, seg_split):
    """The monotone harmonic tangent 2 seg other / (seg + other) in double-double.

    ``seg`` (the segment's step, > 0, at most 2 after normalisation) and
    ``other`` (the neighbouring step) are exact (hi, lo) differences.  A
    neighbour above 2^110 seg is replaced by 2^110 seg (the tangent moves by
    less than 2^-109 of itself, far inside the certificate's bound, and
    Dekker's splitting cannot overflow).  The double approximation m is
    corrected by (2 seg other - m S) / S with S = seg + other, the numerator
    formed with error-free products so that its cancellation is exact: about
    2^-100 relative accuracy.  ``seg_split = split(seg[0])`` is shared by
    both tangents.
    """
    where = be.where
    # The double-double steps (dd_add_sloppy, two_prod, quick_two_sum of
    # pchip.doubledouble) are written out, the same operations in the same
    # order: on Python floats the calls would cost more than the arithmetic.
    g0, g1 = seg
    cap = 2.0 ** 110 * g0
    far = other[0] > cap
    o0, o1 = where(far, cap, other[0]), where(far, 0.0, other[1])
    s = o0 + g0                           # S = o + g (sloppy); both > 0 where m != 0
    bb = s - o0
    e = ((o0 - (s - bb)) + (g0 - bb)) + (o1 + g1)
    S0 = s + e
    S1 = e - (S0 - s)
    inv_S = be.reciprocal_fused(S0)
    m = 2.0 * g0 * (o0 * inv_S)
    gh, gl = seg_split
    p = o0 * g0                           # two_prod(o0, g0)
    c = _SPLIT * o0
    oh = c - (c - o0)
    ol = o0 - oh
    e = ((oh * gh - p) + oh * gl + ol * gh) + ol * gl
    q = m * S0                            # two_prod(m, S0)
    c = _SPLIT * m
    mh = c - (c - m)
    ml = m - mh
    c = _SPLIT * S0
    sh = c - (c - S0)
    sl = S0 - sh
    f = ((mh * sh - q) + mh * sl + ml * sh) + ml * sl
    cross = o0 * g1 + o1 * g0
    numerator = (2.0 * p - q) + ((2.0 * e + 2.0 * cross) - f - m * S1)
    correction = numerator * inv_S
    hi = m + correction                   # quick_two_sum(m, correction)
    lo = correction - (hi - m)
    positive = o0 > 0
    return where(positive, hi, 0.0), where(positive, lo, 0.0)


def _residual_dd(t, A, B, C, D):
    """D + t (C + t (B + t A)) in double-double (Horner), as a (hi, lo) pair.

    The additions are sloppy ones: their error, about 2^-104 of the terms'
    size, is what the certificate can afford (see :func:`_certify`).  The
    double-double operations (:func:`pchip.doubledouble.dd_mul_d`, then
    :func:`~pchip.doubledouble.dd_add_sloppy`) are written out, the same
    operations in the same order: on Python floats the calls would cost
    more than the arithmetic.
    """
    q = _SPLIT * t
    th = q - (q - t)
    tl = t - th
    hi, lo = A
    for c_hi, c_lo in (B, C, D):
        p = hi * t                                 # dd_mul_d((hi, lo), t)
        q = _SPLIT * hi
        ah = q - (q - hi)
        al = hi - ah
        e = ((ah * th - p) + ah * tl + al * th) + al * tl
        e = e + lo * t
        hi = p + e
        lo = e - (hi - p)
        s = hi + c_hi                              # dd_add_sloppy((hi, lo), (c_hi, c_lo))
        bb = s - hi
        e = (hi - (s - bb)) + (c_hi - bb)
        e = e + (lo + c_lo)
        hi = s + e
        lo = e - (hi - s)
    return hi, lo


def _certify(be, t0, x1, x2, m1, m2, y):
    """A double-double Newton step from t0, and whether its result is proven nearest.

    x1 < x2 (normalised, max(|x1|, |x2|) in [1/2, 1)), tangents m1, m2 as
    (hi, lo) pairs, y normalised alike.  With A, B, C, D the cubic's
    coefficients in double-double, the residual r(t0) = P(t0) - y is
    evaluated once (Horner).  The Newton iterate t1 = t0 - r / P' is rounded
    to a double; every double near t0 is t0 + h with h exact, and
    r(t0 + h) = r(t0) + h (P'(t0) + h (P''(t0) / 2 + h A)) (Taylor's formula
    of the cubic is exact) is evaluated with an error below 2^-96 of
    M = |D| + t (|C| + t ((3 d1 + 2 |m1| + |m2|) + t (2 d1 + |m1| + |m2|))),
    the sum of the residual's absolute terms, for |h| <= 2^-49 t + ulp / 2.
    The budget: the six Horner operations and the coefficient sums err by
    about 2^-104 of M each (below 2^-99 M together), the tangents by 2^-100
    of themselves (below 2^-100 M), and h P', with P' in double (2^-50 of
    its absolute terms), by below 2^-97.4 M; underflow (or XLA's flush to
    zero) adds at most 2^-1000.  With the bound E = 2^-92 M + 2^-990, a
    margin of 2^4 over that budget, the exact residual is negative at the midpoint
    below t1 and positive at the one above when the computed ones are beyond
    -E and E: the exact root then lies strictly between the two midpoints,
    so t1 is the correctly rounded root.  P is increasing on [0, 1], so the
    signs order the root against the midpoints.

    Returns (t1, decided); undecided inversions go to :mod:`pchip.exact`.
    """
    where, absolute, nextafter = be.where, be.abs, be.nextafter
    d1 = ddm.two_sum(x2, -x1)
    add = ddm.dd_add_sloppy
    A = add(add(m1, m2), ddm.dd_scale(d1, -2.0))
    B = add(add(ddm.dd_mul_d(d1, 3.0), ddm.dd_scale(m1, -2.0)), (-m2[0], -m2[1]))
    C = m1
    D = ddm.two_sum(x1, -y)
    r_hi, r_lo = _residual_dd(t0, A, B, C, D)
    a, b = A[0], B[0]
    dp = C[0] + t0 * (2.0 * b + 3.0 * a * t0)
    half_dpp = b + 3.0 * a * t0

    t1 = be.clip(t0 - be.divide(r_hi + r_lo, dp), 0.0, 1.0)
    t1 = where(be.isfinite(t1), t1, t0)
    step = t1 - t0
    residuals = []
    for h in (step + 0.5 * (nextafter(t1, 2.0) - t1), step + 0.5 * (nextafter(t1, -1.0) - t1)):
        correction = h * (dp + h * (half_dpp + h * a))
        s = r_hi + correction                  # TwoSum(r_hi, correction), written out
        bb = s - r_hi
        e = (r_hi - (s - bb)) + (correction - bb)
        residuals.append(s + (e + r_lo))
    r_up, r_down = residuals
    abs_m1, abs_m2, d = absolute(m1[0]), absolute(m2[0]), d1[0]
    M = absolute(D[0]) + t1 * (abs_m1 + t1 * ((3.0 * d + 2.0 * abs_m1 + abs_m2)
                                              + t1 * (2.0 * d + abs_m1 + abs_m2)))
    bound = _CERT_RELATIVE * M + _CERT_ABSOLUTE
    decided = ((r_down < -bound) & ((r_up > bound) | (t1 == 1.0))
               & (t1 >= _CERT_SMALLEST_T) & (absolute(step) <= _CERT_LARGEST_STEP * t0))
    return t1, decided


def _encode(be, t, decided, fixed, value):
    """One array for the results and the undecided flags: t (or the convention's
    value) where settled, -1 - t (-2 <= . <= -1; t clipped to [0, 1], NaN read as
    0) where the exact fallback must decide, which starts from that t."""
    start = be.where(t > 0.0, be.minimum(t, 1.0), 0.0)      # NaN -> 0
    return be.where(fixed, value, be.where(decided, t, -1.0 - start))


def _dd_pchip_tangents(be, n0, n1, n2, n3):
    two_sum = ddm.two_sum
    d0, d1, d2 = two_sum(n1, -n0), two_sum(n2, -n1), two_sum(n3, -n2)
    d1_split = ddm.split(d1[0])
    return _tangent_dd(be, d1, d0, d1_split), _tangent_dd(be, d1, d2, d1_split)


def solve(be, x0, x1, x2, x3, y, method=DEFAULT_METHOD):
    """Inverse PCHIP from four keys, on values of one shape, with backend ``be``."""
    check_method(method)
    fixed, value = _conventions(be, x1, x2, y, x0, x3)
    if be.every(fixed):                 # clamped, equal keys or NaN throughout
        return value
    if method == "fast":
        return be.where(fixed, value, _fast_pchip(be, x0, x1, x2, x3, y, FAST_ITERATIONS))
    t = _fast_pchip(be, x0, x1, x2, x3, y, ACCURATE_ITERATIONS, polish=False)
    n1, n2, n0, n3, ny = be.normalise(x1, x2, x0, x3, y)
    m1, m2 = _dd_pchip_tangents(be, n0, n1, n2, n3)
    t, decided = _certify(be, t, n1, n2, m1, m2, ny)
    return be.host_fix(_encode(be, t, decided, fixed, value), exact.pchip_roots, (x0, x1, x2, x3, y))


def inverse_hermite(x1: ArrayLike, x2: ArrayLike, m1: ArrayLike, m2: ArrayLike, y: ArrayLike, *,
                    method: str = DEFAULT_METHOD) -> float | np.ndarray:
    """Inverse of a monotone cubic Hermite segment: t in [0, 1] with H(t) = y.

    H(t) = h1 x1 + h2 x2 + h3 m1 + h4 m2 (Eq. 9), with the end values x1, x2
    and the end tangents m1, m2 in units of the segment (dH/dt).

    Parameters
    ----------
    x1, x2 : float or array_like
        The end values (H(0) = x1, H(1) = x2).
    m1, m2 : float or array_like
        The end tangents: each with the sign of x2 - x1 (or 0) and at most 3
        times it, which keeps every such segment monotone.
    y : float or array_like
        The value to invert.
    method : {"accurate", "fast"}, keyword-only
        ``"accurate"`` (the default): the double nearest the exact root of the
        given doubles, proven on every call.  ``"fast"``: within 8 ulps.

    Returns
    -------
    float or numpy.ndarray
        t (a float when every argument is a scalar).  NaN gives NaN, x1 == x2
        gives 0.5, y beyond the segment is clamped (t = 0 or 1).

    Raises
    ------
    ValueError
        A tangent outside [0, 3] times x2 - x1 (the segment need not be
        monotone, so its inverse need not be unique), or an unknown method.
    TypeError
        An argument is not real.

    Examples
    --------
    >>> import pchip
    >>> pchip.inverse_hermite(0.0, 1.0, 1.0, 1.0, 0.25)     # a straight segment
    0.25
    >>> pchip.inverse_hermite(0.0, 1.0, 0.0, 3.0, [0.0, 1.0])
    array([0., 1.])
    """
    check_method(method)
    arrays = real_arrays(("x1", "x2", "m1", "m2", "y"), (x1, x2, m1, m2, y))
    check_monotone_tangents(*arrays[:4])
    with np.errstate(all="ignore"):
        t = solve_hermite(NUMPY, *arrays, method=method)
    return float(t) if t.ndim == 0 else t


def check_monotone_tangents(x1, x2, m1, m2):
    """ValueError unless each tangent has the sign of x2 - x1 (or is 0) and is at
    most 3 times it (NaN passes: it gives NaN); float64 arrays of one shape."""
    with np.errstate(all="ignore"):
        d = x2 - x1
        for name, m in (("m1", m1), ("m2", m2)):
            ratio = np.where(d != 0, m / np.where(d != 0, d, 1.0), 0.0)
            bad = ~np.isnan(m) & ~np.isnan(d) & ((ratio < 0) | (ratio > 3) | ((d == 0) & (m != 0))
                                                  | ~np.isfinite(m))
            if np.any(bad):
                i = np.flatnonzero(bad)[0]
                hint = (f" (3 * (x2 - x1) rounds up here: use math.nextafter({name}, 0))"
                        if 3 < ratio.flat[i] <= 3 * (1 + 2.0 ** -51) else "")
                raise ValueError(f"{name} must have the sign of x2 - x1 and at most 3 times it "
                                 f"(a monotone segment); got {name} = {float(m.flat[i])!r} "
                                 f"for x2 - x1 = {float(d.flat[i])!r}{hint}")


def solve_hermite(be, x1, x2, m1, m2, y, method=DEFAULT_METHOD):
    """Inverse of one monotone Hermite segment given its end values and tangents.

    The tangents must have the sign of x2 - x1 (or be 0) and keep the segment
    monotone (0 <= m / (x2 - x1) <= 3); they are taken as exact doubles.
    ``accurate`` is correctly rounded for every such segment.  ``fast`` is
    within 8 ulps too: in the PCHIP range (ratios m / d1 <= 2) by its own
    iteration; segments with a ratio above 2 (non-uniform knots give up to
    3) are handed to the accurate solver, since there the cubic can
    degenerate towards t^3 at one end or get a flat inflection (both ratios
    3), where Halley's start is poor, convergence linear, and the rounded
    ratios' cancellation in 3 - 2 m1/d1 - m2/d1 costs about 1e-16 absolute.
    """
    check_method(method)
    fixed, value = _conventions(be, x1, x2, y, m1, m2)
    if be.every(fixed):
        return value
    iterations = HERMITE_ACCURATE_ITERATIONS if method == "accurate" else FAST_ITERATIONS
    t = _fast_hermite(be, x1, x2, m1, m2, y, iterations, polish=method == "fast")
    if method == "fast":
        t = be.where(fixed, value, t)
        half_d1 = be.abs(0.5 * x2 - 0.5 * x1)          # no overflow
        steep = (be.abs(0.5 * m1) > 2.0 * half_d1) | (be.abs(0.5 * m2) > 2.0 * half_d1)
        if be.some(steep):
            t = be.where(steep, solve_hermite(be, x1, x2, m1, m2, y, method="accurate"), t)
        return t
    n1, n2, n_m1, n_m2, ny = be.normalise(x1, x2, m1, m2, y)
    zero = 0.0 * n1
    t, decided = _certify(be, t, n1, n2, (n_m1, zero), (n_m2, zero), ny)
    # Near t^3 (ratios 0 and 3) Halley converges linearly and the candidate is
    # too far for one certified step: more double-double Newton steps, each
    # proven on its own, before the exact fallback.
    for _ in range(HERMITE_EXTRA_STEPS):
        if not be.some(be.logical_not(decided) & be.logical_not(fixed)):
            break
        t_next, decided_next = _certify(be, t, n1, n2, (n_m1, zero), (n_m2, zero), ny)
        t = be.where(decided, t, t_next)
        decided = decided | decided_next
    return be.host_fix(_encode(be, t, decided, fixed, value), exact.hermite_roots, (x1, x2, m1, m2, y))


def inverse(x0: ArrayLike, x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, y: ArrayLike, *,
            method: str = DEFAULT_METHOD) -> float | np.ndarray:
    """Inverse PCHIP: t in [0, 1] with PCHIP(x0, x1, x2, x3, t) = y.

    The segment runs from key x1 (t = 0) to key x2 (t = 1); x0 and x3 are
    the neighbouring keys that set its tangents (Eqs. 1-4, without the
    paper's absolute thresholds).

    Parameters
    ----------
    x0, x1, x2, x3 : float or array_like
        The four keys (real numbers; arrays broadcast against each other).
    y : float or array_like
        The value to invert.
    method : {"accurate", "fast"}, keyword-only
        ``"accurate"`` (the default): the double nearest the exact root of the
        given doubles (ties to even), proven on every call (see the module
        docstring).  ``"fast"``: within 8 ulps of the exact root.

    Returns
    -------
    float or numpy.ndarray
        t: a Python float when every argument is a scalar, else a float64
        array of the broadcast shape, the same bits element for element.
        NaN in any argument gives NaN, x1 == x2 gives 0.5, and y beyond the
        segment is clamped (t = 0 or 1).

    Raises
    ------
    TypeError
        An argument is not real (None, a string, a complex number).
    ValueError
        ``method`` is not "accurate" or "fast".

    Examples
    --------
    >>> import pchip
    >>> pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5)          # a straight segment
    0.5
    >>> t = pchip.inverse(0.0, 0.0, 1.0, 3.0, 0.25)      # flat at x1
    >>> round(t, 6)
    0.425128
    >>> pchip.inverse(0.0, 1.0, 2.0, 3.0, [0.5, 1.25, 9.0])
    array([0.  , 0.25, 1.  ])
    """
    if type(x0) is float and type(x1) is float and type(x2) is float and type(x3) is float \
            and type(y) is float:
        return solve(SCALAR, x0, x1, x2, x3, y, method)
    args = (x0, x1, x2, x3, y)
    scalars = [real_float(v) for v in args]
    if None not in scalars:
        return solve(SCALAR, *scalars, method=method)
    arrays = real_arrays(("x0", "x1", "x2", "x3", "y"), args)
    with np.errstate(all="ignore"):
        t = solve(NUMPY, *arrays, method=method)
    return float(t) if t.ndim == 0 else t
