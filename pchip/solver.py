"""The project's own inverse PCHIP: fast, or certified to 1 ulp.

``inverse(x0, x1, x2, x3, y, method="fast" | "accurate")`` finds t in [0, 1]
with PCHIP(t) = y on the segment [x1, x2] of the monotone harmonic PCHIP
(Eqs. 1-9), without the paper's faults:

* **No absolute thresholds.**  The fast method works only with ratios of
  differences: s = (y - x1) / (x2 - x1), and the tangent ratios
  alpha = m1 / d1 = 2 q0 / (q0 + 1) and beta = m2 / d1 = 2 q2 / (q2 + 1) with
  q0 = d0 / d1, q2 = d2 / d1 (both from one reciprocal of d1, and both
  ratios from one common denominator: divisions are what XLA cannot fuse),
  zero exactly where the neighbouring differences differ in sign (Eq. 4).
  In those terms the segment is p(t) = alpha t + (3 - 2 alpha - beta) t^2
  + (alpha + beta - 2) t^3 with p(0) = 0, p(1) = 1, whatever the scale or
  direction of the data, so multiplying every input by 2^k gives
  bit-identical t, and nothing over- or underflows.
* **Solve near t = 0, where doubles are dense.**  For s > 1/2 the mirrored
  segment is solved instead (alpha and beta swapped, target
  (x2 - y) / (x2 - x1)); both targets have an exact numerator near their end.
* **A good start.**  The quadratic expansion at t = 0 is inverted in the
  stable form 2 s / (alpha + sqrt(alpha^2 + 4 c s)); it is exact as the end
  tangent flattens (m = 0), where Newton from t = 0.5 converges only linearly.
* **Safeguarded Halley iteration** (cubic convergence), a fixed number of
  steps, with a bracket from the residual's sign; a step leaving it is
  replaced by bisection.
* ``method="accurate"`` then recomputes the tangents, coefficients and
  residual in double-double (:mod:`pchip.doubledouble`) on inputs scaled by
  a power of two, takes one Newton step, and *certifies* the result: the
  residual's sign is read at t and at its neighbouring double towards the
  root, and the one with the smaller residual is returned, so the exact root
  lies within 1 ulp of it.

Conventions (both methods): NaN in any input gives NaN; x1 == x2 gives 0.5 as
in the paper; y at or beyond x1 gives 0 and at or beyond x2 gives 1
(clamping); decreasing segments are handled by the same ratios.

The solver is written once against an array namespace ``xp`` (NumPy here,
``jax.numpy`` in :mod:`pchip.jax`), with a fixed number of iterations so that
it traces under ``jit``.
"""
from __future__ import annotations

import numpy as np

from . import doubledouble as ddm
from ._calling import float_or_array

METHODS = ("fast", "accurate")

#: Safeguarded Halley steps in double precision: the fast method's, and the
#: accurate method's before its double-double Newton step (which squares the
#: error, so fewer are needed there).
FAST_ITERATIONS = 3
ACCURATE_ITERATIONS = 3
#: A step this small relative to t counts as converged.
_CONVERGED = 2.0 ** -48
#: Data above _HUGE is scaled down by 2^-64, data below _TINY up by 2^128
#: (both exact), so that neither x2 - x1 nor 1 / (x2 - x1) can overflow;
#: the ratios, and so t, are unchanged.
_HUGE = 2.0 ** 1000
_TINY = 2.0 ** -960


def _tangent_ratios(xp, q0, q2):
    """Both tangent ratios 2 q / (q + 1) (q = d_other / d1) with one division.

    q <= 0 (a sign change, or a zero step) gives 0; q is capped at 2^200, where
    the ratio is 2 to double precision, so the common denominator cannot overflow.
    """
    q0 = xp.clip(q0, 0.0, 2.0 ** 200)
    q2 = xp.clip(q2, 0.0, 2.0 ** 200)
    r = 2.0 / ((q0 + 1.0) * (q2 + 1.0))
    return q0 * (q2 + 1.0) * r, q2 * (q0 + 1.0) * r


def _start(xp, s, a, b):
    """Initial t for s <= 1/2 from the quadratic expansion a t + c t^2 = s at t = 0."""
    c = 3.0 - 2.0 * a - b
    g = 2.0 * s / (a + xp.sqrt(xp.maximum(a * a + 4.0 * c * s, 0.0)))
    g = xp.where(xp.isfinite(g), g, s)
    return xp.clip(g, 0.0, 1.0)


def _step(xp, t, r, dp, lo, hi, dpp=None):
    """One safeguarded Newton (or, given ``dpp``, Halley) step inside [lo, hi]."""
    lo = xp.where(r < 0, t, lo)
    hi = xp.where(r > 0, t, hi)
    if dpp is None:
        t_new = t - r / dp
    else:
        t_new = t - (2.0 * r * dp) / (2.0 * dp * dp - r * dpp)
    # A step of a few ulps is converged and taken as is, so that rounding noise
    # in the residual's sign near the root never triggers a bisection jump.
    tiny = xp.abs(t_new - t) <= _CONVERGED * xp.abs(t)
    inside = tiny | ((t_new >= lo) & (t_new <= hi))
    t_new = xp.where(inside, t_new, 0.5 * (lo + hi))
    return xp.where(r == 0, t, t_new), lo, hi


def _halley(xp, s, a, b, iterations):
    """Solve a t + c2 t^2 + c3 t^3 = s (0 < s <= 1/2) by safeguarded Halley steps."""
    c2 = 3.0 - 2.0 * a - b
    c3 = (a + b) - 2.0
    t = _start(xp, s, a, b)
    lo = xp.zeros_like(t)
    hi = xp.ones_like(t)
    for _ in range(iterations):
        r = t * (a + t * (c2 + t * c3)) - s
        dp = a + t * (2.0 * c2 + 3.0 * c3 * t)
        dpp = 2.0 * c2 + 6.0 * c3 * t
        t, lo, hi = _step(xp, t, r, dp, lo, hi, dpp)
    return t


def _solve_ratios(xp, x1, x2, y, alpha, beta, iterations, inv_d1=None):
    """t from the segment's ratios, mirrored to solve near t = 0."""
    if inv_d1 is None:
        inv_d1 = 1.0 / (x2 - x1)
    s0 = (y - x1) * inv_d1
    mirror = s0 > 0.5
    s = xp.where(mirror, (x2 - y) * inv_d1, s0)
    a = xp.where(mirror, beta, alpha)
    b = xp.where(mirror, alpha, beta)
    t = _halley(xp, s, a, b, iterations)
    return xp.where(mirror, 1.0 - t, t)


def _rescale(xp, x1, x2, *others):
    big = xp.maximum(xp.abs(x1), xp.abs(x2))
    k = xp.where(big > _HUGE, 2.0 ** -64, xp.where(big < _TINY, 2.0 ** 128, 1.0))
    return tuple(k * v for v in (x1, x2) + others)


def _finish(xp, t, x1, x2, y, *others):
    """The conventions: clamping, x1 == x2 -> 0.5, NaN (in any input) -> NaN."""
    up = x2 > x1
    below = xp.where(up, y <= x1, y >= x1)
    above = xp.where(up, y >= x2, y <= x2)
    t = xp.where(below, 0.0, xp.where(above, 1.0, t))
    t = xp.where(x1 == x2, 0.5, t)
    nan = xp.isnan(x1) | xp.isnan(x2) | xp.isnan(y)
    for v in others:
        nan = nan | xp.isnan(v)
    return xp.where(nan, xp.nan, t)


# --- the accurate method: double-double certificate -----------------------------

def _pow2(xp, k):
    """2.0 ** k for integer arrays |k| <= 1022, built from the exponent bits.

    (``ldexp`` is a ``pow`` call in JAX; this is two integer operations.)
    """
    bits = (k.astype(xp.int64) + 1023) << 52
    if xp is np:
        return bits.view(np.float64)
    from jax import lax
    return lax.bitcast_convert_type(bits, xp.float64)


def _orient_and_scale(xp, x1, x2, *others):
    """Orient upward (x2 >= x1) and scale so that max(|x1|, |x2|) is in [1/2, 1).

    Both are exact (a sign flip and a power of two, applied in two factors so
    that subnormal data can be scaled up by more than 2^1022).
    """
    sign = xp.where(x2 < x1, -1.0, 1.0)
    big = xp.maximum(xp.abs(x1), xp.abs(x2))
    _, e = xp.frexp(xp.where((big > 0) & xp.isfinite(big), big, 1.0))
    half = -e // 2
    f1, f2 = sign * _pow2(xp, half), _pow2(xp, -e - half)
    return tuple(v * f1 * f2 for v in (x1, x2) + others)


def _tangent_dd(xp, seg, other):
    """The monotone harmonic tangent 2 seg other / (seg + other) in double-double.

    ``seg`` (the segment's step, > 0) and ``other`` (the neighbouring step) are
    exact (hi, lo) differences.  The double approximation m is corrected by
    (2 seg other - m S) / S with S = seg + other, the numerator formed with
    error-free products so that its cancellation is exact: about 2^-100
    relative accuracy for a third of the cost of a general double-double
    division.
    """
    S = ddm.dd_add(other, seg)
    m = 2.0 * seg[0] * (other[0] / S[0])
    p, e = ddm.two_prod(other[0], seg[0])
    q, f = ddm.two_prod(m, S[0])
    cross = other[0] * seg[1] + other[1] * seg[0]
    numerator = (2.0 * p - q) + ((2.0 * e + 2.0 * cross) - f - m * S[1])
    hi, lo = ddm.quick_two_sum(m, numerator / S[0])
    inf = xp.isinf(other[0])          # the harmonic mean's limit: 2 seg
    hi, lo = xp.where(inf, 2.0 * seg[0], hi), xp.where(inf, 2.0 * seg[1], lo)
    positive = other[0] > 0
    return xp.where(positive, hi, 0.0), xp.where(positive, lo, 0.0)


def _residual_dd(t, A, B, C, D):
    """D + t (C + t (B + t A)) in double-double (Horner), rounded to a double."""
    ts = ddm.split(t)
    acc = ddm.dd_add(ddm.dd_mul_d(A, t, ts), B)
    acc = ddm.dd_add(ddm.dd_mul_d(acc, t, ts), C)
    acc = ddm.dd_add(ddm.dd_mul_d(acc, t, ts), D)
    return acc[0] + acc[1]


def _certify(xp, t, x1, x2, m1, m2, y):
    """One double-double Newton step, then bracket the root between adjacent doubles.

    x1 < x2 (scaled), m1, m2 (hi, lo) pairs.  The residual's sign is read at t
    and at its neighbour towards the root; the one with the smaller residual
    is returned, so the exact root lies within 1 ulp of it.
    """
    d1 = ddm.two_sum(x2, -x1)
    A = ddm.dd_add(ddm.dd_add(m1, m2), ddm.dd_scale(d1, -2.0))
    B = ddm.dd_add(ddm.dd_add(ddm.dd_mul_d(d1, 3.0), ddm.dd_scale(m1, -2.0)),
                   (-m2[0], -m2[1]))
    C = m1
    D = ddm.two_sum(x1, -y)
    r = _residual_dd(t, A, B, C, D)
    dp = C[0] + t * (2.0 * B[0] + 3.0 * A[0] * t)
    t, _, _ = _step(xp, t, r, dp, xp.zeros_like(t), xp.ones_like(t))
    r0 = _residual_dd(t, A, B, C, D)
    tn = xp.nextafter(t, xp.where(r0 < 0, 1.0, 0.0))
    rn = _residual_dd(tn, A, B, C, D)
    return xp.where(xp.abs(rn) < xp.abs(r0), tn, t)


def _check_method(method):
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")


def solve(xp, x0, x1, x2, x3, y, method="fast"):
    """Inverse PCHIP from four keys, on arrays of one shape, in namespace ``xp``."""
    _check_method(method)
    if method == "fast":
        k1, k2, k0, k3, ky = _rescale(xp, x1, x2, x0, x3, y)
        inv_d1 = 1.0 / (k2 - k1)
        alpha, beta = _tangent_ratios(xp, (k1 - k0) * inv_d1, (k3 - k2) * inv_d1)
        t = _solve_ratios(xp, k1, k2, ky, alpha, beta, FAST_ITERATIONS, inv_d1)
    else:
        # The double-double tangents serve the start too (their ratios to d1).
        n1, n2, n0, n3, ny = _orient_and_scale(xp, x1, x2, x0, x3, y)
        d0, dd1, d2 = (ddm.two_sum(b, -a) for a, b in ((n0, n1), (n1, n2), (n2, n3)))
        m1, m2 = _tangent_dd(xp, dd1, d0), _tangent_dd(xp, dd1, d2)
        inv_d1 = 1.0 / dd1[0]
        t = _solve_ratios(xp, n1, n2, ny, m1[0] * inv_d1, m2[0] * inv_d1, ACCURATE_ITERATIONS, inv_d1)
        t = _certify(xp, t, n1, n2, m1, m2, ny)
    return _finish(xp, t, x1, x2, y, x0, x3)


def solve_hermite(xp, x1, x2, m1, m2, y, method="fast"):
    """Inverse of one monotone Hermite segment given its end values and tangents.

    The tangents must have the sign of x2 - x1 (or be 0), as the monotone
    rules guarantee; they are taken as exact doubles.
    """
    _check_method(method)
    k1, k2, km1, km2, ky = _rescale(xp, x1, x2, m1, m2, y)
    d1 = k2 - k1
    t = _solve_ratios(xp, k1, k2, ky, km1 / d1, km2 / d1,
                      ACCURATE_ITERATIONS if method == "accurate" else FAST_ITERATIONS)
    if method == "accurate":
        n1, n2, n_m1, n_m2, ny = _orient_and_scale(xp, x1, x2, m1, m2, y)
        zero = xp.zeros_like(n1)
        t = _certify(xp, t, n1, n2, (n_m1, zero), (n_m2, zero), ny)
    return _finish(xp, t, x1, x2, y, m1, m2)


@float_or_array
def inverse(x0, x1, x2, x3, y, method="fast"):
    """Inverse PCHIP: t in [0, 1] with PCHIP(x0, x1, x2, x3, t) = y.

    ``method="fast"``: safeguarded Halley iteration in double precision on
    scale-free ratios (median error <= 1 ulp on random data, bounded by the
    conditioning everywhere).  ``method="accurate"``: a double-double Newton
    step with a sign-change certificate, within 1 ulp of the exact inverse of
    the given doubles.  Floats in, float out; arrays broadcast.  See the
    module docstring for the conventions (NaN, x1 == x2, clamping).
    """
    return solve(np, x0, x1, x2, x3, y, method=method)
