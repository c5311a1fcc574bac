"""Exact ground truth with mpmath: the forward PCHIP and its inverse.

The reference is the *exact-arithmetic* PCHIP of the given doubles: every
double is converted to an ``mpf`` exactly, the differences and the harmonic
tangents are computed at the working precision, and the inverse is found by
a bracketing method on [0, 1] (safeguarded Newton inside a shrinking
bracket), never by an unguarded polynomial root finder.  Precision is set
locally with ``mp.workdps``; the global ``mp.dps`` is never touched.

Tangent rule: monotone harmonic, m_k = 0 when d_{k-1} d_k <= 0.  With
``eps=PAPER_EPS`` the paper's absolute thresholds (|d|, |Delta| < 1e-20) are
applied too; the default ``eps=0`` is the threshold-free rule of the
project's solvers (:mod:`pchip.solver`).  For ordinary data both agree.
"""
from __future__ import annotations

import mpmath
import numpy as np

__all__ = ["DEFAULT_DPS", "as_mpf", "pchip_exact", "derivative_exact", "inverse_exact",
           "inverse_exact_array", "ulp_spacing_exponent", "ulp_error", "ulp_errors"]

#: Working precision (decimal digits); results are correct to >= 40 digits.
DEFAULT_DPS = 60


def as_mpf(x):
    """The double ``x`` as an mpf, exactly (float -> mpf is exact for every finite double)."""
    return mpmath.mpf(float(x))


def _tangent(d_prev, d_next, eps):
    if d_prev * d_next <= 0:
        return mpmath.mpf(0)
    if eps and (abs(d_prev) < eps or abs(d_next) < eps):
        return mpmath.mpf(0)
    delta = 1 / d_prev + 1 / d_next
    if eps and abs(delta) < eps:
        return mpmath.mpf(0)
    return 2 / delta


def _segment(x0, x1, x2, x3, eps):
    x0, x1, x2, x3 = (as_mpf(v) for v in (x0, x1, x2, x3))
    m1 = _tangent(x1 - x0, x2 - x1, eps)
    m2 = _tangent(x2 - x1, x3 - x2, eps)
    # Coefficients of Eq. (12) without D: P(t) = x1 + C t + B t^2 + A t^3.
    A = 2 * (x1 - x2) + m1 + m2
    B = 3 * (x2 - x1) - 2 * m1 - m2
    return x1, x2, A, B, m1


def pchip_exact(x0, x1, x2, x3, t, dps=DEFAULT_DPS, eps=0.0):
    """Exact PCHIP (Eqs. 1-9) of the doubles x0..x3 at t, as an mpf."""
    with mpmath.workdps(dps):
        x1m, _, A, B, C = _segment(x0, x1, x2, x3, eps)
        t = as_mpf(t) if not isinstance(t, mpmath.mpf) else t
        return +(x1m + t * (C + t * (B + t * A)))


def derivative_exact(x0, x1, x2, x3, t, dps=DEFAULT_DPS, eps=0.0):
    """dP/dt of the exact PCHIP at t (an mpf), for checking dt/dy = 1 / P'(t)."""
    with mpmath.workdps(dps):
        _, _, A, B, C = _segment(x0, x1, x2, x3, eps)
        t = as_mpf(t) if not isinstance(t, mpmath.mpf) else t
        return +(C + t * (2 * B + 3 * A * t))


def inverse_exact(x0, x1, x2, x3, y, dps=DEFAULT_DPS, eps=0.0):
    """The exact t in [0, 1] with PCHIP(t) = y, as an mpf (>= 40 digits).

    y outside the segment's range clamps to t = 0 or 1; x1 == x2 gives 0.5
    (the paper's convention); NaN input gives NaN.
    """
    if any(np.isnan(float(v)) for v in (x0, x1, x2, x3, y)):
        return mpmath.mpf("nan")
    with mpmath.workdps(dps):
        x1m, x2m, A, B, C = _segment(x0, x1, x2, x3, eps)
        ym = as_mpf(y)
        if x1m == x2m:
            return mpmath.mpf("0.5")
        sign = 1 if x2m > x1m else -1
        # f(t) = sign * (P(t) - y) is non-decreasing on [0, 1].
        D = x1m - ym

        def f(t):
            return sign * (D + t * (C + t * (B + t * A)))

        def fprime(t):
            return sign * (C + t * (2 * B + 3 * t * A))

        if f(mpmath.mpf(0)) >= 0:
            return mpmath.mpf(0)
        if f(mpmath.mpf(1)) <= 0:
            return mpmath.mpf(1)
        lo, hi = mpmath.mpf(0), mpmath.mpf(1)
        t = (ym - x1m) / (x2m - x1m)
        tol = mpmath.mpf(10) ** (-(dps - 8))
        for _ in range(20 * dps):
            ft = f(t)
            if ft == 0:
                return +t
            if ft < 0:
                lo = t
            else:
                hi = t
            fp = fprime(t)
            t_new = t - ft / fp if fp != 0 else (lo + hi) / 2
            if not (lo < t_new < hi):
                t_new = (lo + hi) / 2
            if abs(t_new - t) <= tol * abs(t_new) or hi - lo <= tol * lo:
                return +t_new
            t = t_new
        raise RuntimeError("inverse_exact did not converge")  # pragma: no cover


#: Exponents of the double format: the smallest normal binade is 2^-1022, the
#: largest 2^1023; doubles carry 53 significant bits.
_EMIN, _EMAX, _PREC = -1022, 1023, 53


def _exact_mpf(x):
    """x as an mpf with no rounding (call under ``workdps``).

    ``mpmath.mpf(v)`` rounds an mpf ``v`` to the *current* precision (it
    normalises ``v._mpf_`` at ``mp.prec``), so an mpf computed at 60 digits
    and passed through ``mpmath.mpf`` at the default 15 digits comes back as
    a double.  An mpf is therefore used as it is; a float (or int) converts
    exactly at any precision >= 53 bits; a string is parsed at the working
    precision.
    """
    if isinstance(x, mpmath.mpf):
        return x
    if isinstance(x, (float, np.floating)):
        return mpmath.mpf(float(x))
    return mpmath.mpf(x)


def ulp_spacing_exponent(t_exact):
    """k such that 2^k is the spacing of doubles in the binade of |t_exact|.

    The binade of |t*| is [2^e, 2^(e+1)) with e = floor(log2 |t*|), exactly,
    read from the mpf's mantissa and exponent (no rounding of t* to a double
    first); the spacing there is 2^(e - 52), and 2^-1074 for subnormal t*
    and t* = 0.  At a power of two 2^e the spacing *above* (2^(e-52)) is used,
    since 2^e belongs to [2^e, 2^(e+1)); for t* just below 2^e it is the
    spacing below, 2^(e-53), even where t* rounds to 2^e.  (This is the
    binade of t* itself, not of the double nearest t*: the two differ only
    within half an ulp below a power of two, and ``float(t*)`` is not even
    reliable there for subnormals -- mpmath rounds to 53 bits and then
    ``ldexp`` rounds again.)  With this choice an error <= 0.5 ulp means
    that t is a double nearest t* (ties included), i.e. t is correctly
    rounded -- save at t* exactly 2^e, where the double below, 2^e - 2^(e-53),
    is also at 0.5 ulp.  |t*| >= 2^1024 uses the top binade's spacing.
    """
    sign, man, exp, bc = t_exact._mpf_
    if not man:                          # zero (inf and nan are handled by the caller)
        return _EMIN - _PREC + 1
    e = int(exp) + int(bc) - 1           # 2^e <= |t*| < 2^(e+1), exactly
    return min(max(e, _EMIN), _EMAX) - _PREC + 1


def _ulp_error_mp(t, t_exact):
    # Under workdps(DEFAULT_DPS).
    t_exact = _exact_mpf(t_exact)
    if not mpmath.isfinite(t_exact):
        return float("nan")
    diff = abs(mpmath.mpf(float(t)) - t_exact)      # one rounding, at the working precision
    # Division by a power of two is exact; float() then rounds once to nearest.
    return float(mpmath.ldexp(diff, -ulp_spacing_exponent(t_exact)))


def ulp_error(t, t_exact):
    """|t - t*| in units of the spacing of doubles at t* (a float), t a double.

    Exact to the working precision: t* (an mpf, e.g. from
    :func:`inverse_exact`, or a float or a decimal string) is not rounded to
    a double; the difference is taken at ``DEFAULT_DPS`` digits and divided
    by the spacing 2^k of :func:`ulp_spacing_exponent` (the spacing of the
    binade containing |t*|, 2^-1074 for t* = 0 or subnormal), so
    ``ulp_error(fl(1/3), 1/3)`` is about 0.33, not 0.  NaN when t or t* is
    NaN, or t* is infinite; inf when only t is.
    """
    with mpmath.workdps(DEFAULT_DPS):
        return _ulp_error_mp(t, t_exact)


def inverse_exact_array(x0, x1, x2, x3, y, dps=DEFAULT_DPS, eps=0.0):
    """:func:`inverse_exact` over broadcast arrays, as an object array of mpf."""
    arrays = np.broadcast_arrays(*[np.asarray(a, dtype=float) for a in (x0, x1, x2, x3, y)])
    out = np.empty(arrays[0].shape, dtype=object)
    for idx in np.ndindex(out.shape):
        out[idx] = inverse_exact(*(a[idx] for a in arrays), dps=dps, eps=eps)
    return out


def ulp_errors(t, t_exact):
    """:func:`ulp_error` elementwise over arrays (t floats, t_exact mpf).

    One ``workdps`` block for the whole array (entering it per element costs
    more than the arithmetic).
    """
    t = np.asarray(t, dtype=float)
    exact = np.asarray(t_exact, dtype=object).ravel()
    flat = t.ravel()
    if exact.size != flat.size:
        raise ValueError(f"t has {flat.size} elements, t_exact {exact.size}")
    out = np.empty(flat.size, dtype=float)
    with mpmath.workdps(DEFAULT_DPS):
        for i in range(flat.size):
            out[i] = _ulp_error_mp(flat[i], exact[i])
    return out.reshape(t.shape)
