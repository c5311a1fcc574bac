"""The inverse of a piecewise curve, for any backend: segment search, then the segment's inverse.

This is the kernel behind :meth:`pchip.Spline.inverse` and
:func:`pchip.jax.spline_inverse`.  A curve hands over its
:class:`InverseTables` (computed once, when the curve is built); the kernel
finds the segment whose keys bracket y by a binary search, inverts that
Hermite segment with the solver of :mod:`pchip.solver`, and maps the
segment's t back to the curve's parameter u.  The clamping rule (y beyond
the range gives the end knots, a plateau its first u, NaN stays NaN) is
described in :mod:`pchip.spline`.
"""
from __future__ import annotations

from typing import NamedTuple

from .solver import solve_hermite

__all__ = ["InverseTables", "locate", "curve_parameter", "curve_inverse"]


class InverseTables(NamedTuple):
    """What the inverse needs of a monotone curve: one entry per key or segment.

    keys (log-values for LPCHIP), search (keys oriented increasing), the
    segments' left and right tangents (in units of the segment), knots, steps.
    """

    keys: object
    search: object
    m_left: object
    m_right: object
    knots: object
    steps: object


def locate(be, tables, y, *, method, log, decreasing, hermite_solver=solve_hermite):
    """Segment search plus the per-segment inverse: (k, t), in backend ``be``.

    ``log``: LPCHIP (the tables hold log-values, y is a value); ``decreasing``:
    the keys decrease (``tables.search`` holds them negated);
    ``hermite_solver(be, x1, x2, m1, m2, y, method=...)`` is
    :func:`pchip.solver.solve_hermite` or, in :mod:`pchip.jax`, its
    differentiable wrapper.
    """
    xp = be.xp
    keys, search, m_left, m_right = tables.keys, tables.search, tables.m_left, tables.m_right
    # LPCHIP: y <= 0 is below every (positive) key: -inf clamps it.
    w = xp.where(y > 0, xp.log(xp.where(y > 0, y, 1.0)), -xp.inf) if log else y
    w = xp.where(xp.isnan(y), xp.nan, w)
    target = -w if decreasing else w
    k = xp.clip(xp.searchsorted(search, target, side="left") - 1, 0, keys.shape[0] - 2)
    t = hermite_solver(be, keys[k], keys[k + 1], m_left[k], m_right[k], w, method=method)
    # Keep the first u of a plateau that spans the target.
    t = xp.where(keys[k] == keys[k + 1], 0.0, t)
    # The clamping rule, also where an end segment is a plateau: beyond the
    # range, the end knots (k and t chosen so that u is that knot exactly).
    below, above = target < search[0], target > search[-1]
    k = xp.where(below, 0, xp.where(above, keys.shape[0] - 2, k))
    t = xp.where(below, 0.0, xp.where(above, 1.0, t))
    return k, xp.where(xp.isnan(w), xp.nan, t)


def curve_parameter(be, tables, k, t, *, uniform):
    """u = u_k + h_k t, exactly u_k or u_(k+1) at t = 0 or 1, NaN kept."""
    xp = be.xp
    u = tables.knots[k] + t if uniform else tables.knots[k] + tables.steps[k] * t
    u = xp.where(t == 0, tables.knots[k], xp.where(t == 1, tables.knots[k + 1], u))
    return xp.where(xp.isnan(t), xp.nan, u)


def curve_inverse(be, tables, y, *, method, log, uniform, decreasing, hermite_solver=solve_hermite):
    """The u with s(u) = y: :func:`locate`, then :func:`curve_parameter`."""
    k, t = locate(be, tables, y, method=method, log=log, decreasing=decreasing,
                  hermite_solver=hermite_solver)
    return curve_parameter(be, tables, k, t, uniform=uniform)
