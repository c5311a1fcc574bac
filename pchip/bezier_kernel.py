"""The certified inverse of CSS timing functions, for any array namespace.

The kernel of :class:`pchip.CubicBezier` (see :mod:`pchip.bezier` for the
method): the candidate's Newton step and the midpoint certificate run on
NumPy arrays here and on ``jax.numpy`` arrays in
:func:`pchip.jax.bezier_parameter`; :func:`exact_parameter` settles the rest
with integer arithmetic (:mod:`pchip.exact`).
"""
from __future__ import annotations

import numpy as np

from . import doubledouble as ddm
from . import exact

__all__ = ["check_unit", "bezier_x", "bezier_slope", "BRACKET_STEPS", "bracketed_start", "newton_step", "certify", "exact_parameter",
           "settle_exactly", "CERTIFY_STEPS"]

#: Ulp moves the vectorised certificate makes before handing an element to
#: the exact path (the candidate is within a few ulps; one or two suffice).
CERTIFY_STEPS = 4

_RELATIVE = 2.0 ** -96
_ABSOLUTE = 2.0 ** -1000
_SMALLEST_CERTIFIED = 2.0 ** -960


def check_unit(name, values, allow_nan=True):
    """ValueError naming ``name`` unless every value lies in [0, 1] (or is NaN, where allowed)."""
    values = np.asarray(values)
    bad = (values < 0) | (values > 1) | (False if allow_nan else np.isnan(values))
    if np.any(bad):
        raise ValueError(f"{name} must lie in [0, 1]; got {name} = {float(values[bad].flat[0])!r}")


def bezier_x(p1x, p2x, t):
    """x(t) in double (Bernstein form), for plotting and the solvers' residuals."""
    u = 1.0 - t
    return 3.0 * t * u * (p1x * u + p2x * t) + t * t * t


def bezier_slope(p1x, p2x, t):
    """x'(t) in double."""
    u = 1.0 - t
    return 3.0 * (p1x * u * (u - 2.0 * t) + p2x * t * (2.0 * u - t)) + 3.0 * t * t


def _residual(xp, p1x, p2x, x, a, b, opaque=None):
    """x(m) - x at m = (a + b) / 2 in double-double: (its high part, an error bound).

    ``opaque`` hides the constant 1 from a compiler: XLA folds (1 + v) - 1
    to v, which would cancel TwoSum's error term (``lax.optimization_barrier``).
    """
    m = ddm.dd_scale(ddm.two_sum(a, b), 0.5)
    one = 1.0 if opaque is None else opaque(xp.ones_like(m[0]))
    u = ddm.dd_add(ddm.two_sum(one, -m[0]), (-m[1], 0.0 * m[1]))
    inner = ddm.dd_add(ddm.dd_mul_d(u, p1x), ddm.dd_mul_d(m, p2x))
    product = ddm.dd_mul(ddm.dd_mul(m, u), inner)
    cubic = ddm.dd_add(ddm.dd_scale(product, 2.0), product)      # times 3, no constant to fold
    total = ddm.dd_add(cubic, ddm.dd_mul(ddm.dd_mul(m, m), m))
    f = ddm.dd_add(total, (-x, 0.0 * x))
    return f[0], _RELATIVE * total[0] + _ABSOLUTE


def _midpoint_sign(xp, p1x, p2x, x, a, b, opaque=None):
    """Sign of x(m) - x at m = (a + b) / 2: -1, +1, or 0 where too close to call."""
    f, bound = _residual(xp, p1x, p2x, x, a, b, opaque)
    return xp.where(f > bound, 1, xp.where(f < -bound, -1, 0))


#: Bisection steps of :func:`bracketed_start`: geometric midpoints while the
#: bracket spans more than a factor 4 (about 10 from [2^-1000, 1]), then
#: halvings down to about 2^-30 of t.
BRACKET_STEPS = 44
_LOWEST_START = 2.0 ** -1000


def bracketed_start(xp, p1x, p2x, x, steps=BRACKET_STEPS):
    """A start for Newton's method, for any control points: bisection of
    x(t) <= x on [2^-1000, 1] in double (roots below 2^-1000 are left to
    the exact path), to about 2^-30 relative, where one double-double
    Newton step is within an ulp or so.  No division, no branch."""
    lo = 0.0 * x + _LOWEST_START
    hi = 0.0 * x + 1.0
    for _ in range(steps):
        mid = xp.where(hi > 4.0 * lo, xp.sqrt(lo) * xp.sqrt(hi), 0.5 * (lo + hi))
        below = bezier_x(p1x, p2x, mid) <= x
        lo = xp.where(below, mid, lo)
        hi = xp.where(below, hi, mid)
    return xp.where(x == 0.0, 0.0, 0.5 * (lo + hi))


def newton_step(xp, p1x, p2x, x, t):
    """One Newton step on the double-double residual: the fast candidate (a
    few ulps off where x'(t) is small) to within about an ulp."""
    f, _ = _residual(xp, p1x, p2x, x, t, t)
    slope = bezier_slope(p1x, p2x, t)
    step = xp.where(slope > 0, f / xp.where(slope > 0, slope, 1.0), 0.0)
    return xp.clip(t - step, 0.0, 1.0)


def certify(xp, p1x, p2x, x, t, steps=CERTIFY_STEPS, opaque=None):
    """Move the candidates ``t`` to the correctly rounded roots where the
    double-double signs allow; returns (t, settled).

    ``x`` must lie in [0, 1] (NaN elements come back unsettled with NaN t);
    ``opaque``: see :func:`_residual` (JAX passes ``lax.optimization_barrier``).
    """
    settled = xp.zeros(t.shape, dtype=bool)
    for _ in range(steps):
        below = xp.nextafter(t, -1.0)
        above = xp.nextafter(t, 2.0)
        lower = xp.where(t == 0.0, -1, _midpoint_sign(xp, p1x, p2x, x, below, t, opaque))
        # x(m) >= m^3 > 0 for m > 0, so the root of x = 0 is 0
        upper = xp.where((t == 1.0) | ((t == 0.0) & (x == 0.0)), 1, _midpoint_sign(xp, p1x, p2x, x, t, above, opaque))
        # roots below 2^-960 go to the exact path (XLA flushes subnormals to zero)
        done = (lower < 0) & (upper > 0) & ((t == 0.0) | (t >= _SMALLEST_CERTIFIED))
        settled = settled | done
        t = xp.where(settled, t, xp.where(upper < 0, above, xp.where(lower > 0, below, t)))
        if xp is np and settled.all():   # (a traced array cannot be asked)
            break
    return t, settled


#: The exact fallback: :func:`pchip.exact.bezier_root` (integer arithmetic on
#: the doubles' bits, so also right on a JAX callback's flush-to-zero thread).
exact_parameter = exact.bezier_root


def settle_exactly(p1x, p2x, x, t, settled):
    """``t`` with its unsettled (non-NaN) elements replaced by :func:`exact_parameter`."""
    t = np.array(t, dtype=np.float64)
    flat = t.reshape(-1)
    p1x, p2x, x = (np.broadcast_to(a, t.shape).reshape(-1) for a in (p1x, p2x, x))
    todo = ~np.asarray(settled).reshape(-1) & ~np.isnan(x)
    for i in np.flatnonzero(todo):
        flat[i] = exact_parameter(float(p1x[i]), float(p2x[i]), float(x[i]), start=float(flat[i]))
    return t
