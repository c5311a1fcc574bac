"""The inverse of a piecewise curve, for any backend: segment search, then the segment's inverse.

This is the kernel behind :meth:`pchip.Spline.inverse` and
:func:`pchip._jax.spline_inverse`.  A curve hands over its
:class:`InverseTables` (computed once, when the curve is built); the kernel
finds the segment whose keys bracket y by a binary search, inverts that
Hermite segment with the solver of :mod:`pchip.solver`, and maps the
segment's t back to the curve's parameter u.  The clamping rule (y beyond
the range gives the end knots, a plateau its first u, NaN stays NaN) is
described in :mod:`pchip.spline`.
"""
from __future__ import annotations

import math
from typing import NamedTuple


__all__ = ["InverseTables", "segment_of", "clamp_to_range", "locate", "curve_parameter", "curve_inverse"]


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


def segment_of(be, tables, y, log, decreasing):
    """(k, w, target): the segment whose keys bracket y, the value to invert on it
    (log y for LPCHIP; y <= 0 lies below every positive key: -inf), and the
    search's oriented target."""
    if log:
        positive = be.less(0.0, y)               # (ordered from the bits in JAX: subnormals too)
        w = be.where(positive, be.log(be.where(positive, y, 1.0)), -math.inf)
    else:
        w = y
    w = be.where(be.isnan(y), math.nan, w)
    target = -w if decreasing else w
    k = be.clip(be.searchsorted(tables.search, target) - 1, 0, tables.keys.shape[0] - 2)
    return k, w, target


def clamp_to_range(be, tables, k, t, w, target):
    """(k, t) with the clamping rule applied to the segment's t (see :func:`locate`)."""
    keys, search = tables.keys, tables.search
    # Keep the first u of a plateau that spans the target.
    t = be.where(be.equal(keys[k], keys[k + 1]), 0.0, t)
    # The clamping rule, also where an end segment is a plateau: beyond the
    # range, the end knots (k and t chosen so that u is that knot exactly).
    # (be.less orders subnormals too, which XLA's comparisons read as 0.)
    below, above = be.less(target, search[0]), be.less(search[-1], target)
    k = be.where(below, 0, be.where(above, keys.shape[0] - 2, k))
    t = be.where(below, 0.0, be.where(above, 1.0, t))
    return k, be.where(be.isnan(w), math.nan, t)


def locate(be, tables, y, *, method, log, decreasing, hermite_solver):
    """Segment search plus the per-segment inverse: (k, t), in backend ``be``.

    ``log``: LPCHIP (the tables hold log-values, y is a value); ``decreasing``:
    the keys decrease (``tables.search`` holds them negated);
    ``hermite_solver(be, x1, x2, m1, m2, y, method=...)`` is
    :func:`pchip.solver.inverse_hermite_on` or, in :mod:`pchip.jax`, its
    differentiable wrapper.  The compiled kernel
    (:mod:`pchip._core.compiled`) runs :func:`segment_of`, the Hermite
    inversion and :func:`clamp_to_range` element by element.
    """
    k, w, target = segment_of(be, tables, y, log, decreasing)
    t = hermite_solver(be, tables.keys[k], tables.keys[k + 1], tables.m_left[k], tables.m_right[k], w,
                       method=method)
    return clamp_to_range(be, tables, k, t, w, target)


def curve_parameter(be, tables, k, t, uniform):
    """u = u_k + h_k t, exactly u_k or u_(k+1) at t = 0 or 1, NaN kept."""
    u = tables.knots[k] + t if uniform else tables.knots[k] + tables.steps[k] * t
    u = be.where(t == 0, tables.knots[k], be.where(t == 1, tables.knots[k + 1], u))
    return be.where(be.isnan(t), math.nan, u)


def curve_inverse(be, tables, y, *, method, log, uniform, decreasing, hermite_solver):
    """The u with s(u) = y: :func:`locate`, then :func:`curve_parameter`."""
    k, t = locate(be, tables, y, method=method, log=log, decreasing=decreasing,
                  hermite_solver=hermite_solver)
    return curve_parameter(be, tables, k, t, uniform)
