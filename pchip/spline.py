"""Keyframe curves: PCHIP through many keys, uniform or not, and LPCHIP.

``Spline(values, knots=None, tangents="monotone", log=False)``

* ``knots=None``: the keys stand at u = 0, 1, ..., n-1, the paper's constant
  step, and the tangents follow the paper's rules (Eqs. 1-4, with its 1e-20
  thresholds), so every interior segment equals :func:`pchip.paper.pchip` on
  the four surrounding keys.  At the two ends the missing neighbour is the
  end key itself (d = 0 there), so the end tangent is 0 for the harmonic and
  monotone rules and d/2 for the regular one.
* ``knots=`` (strictly increasing): the non-uniform PCHIP of Fritsch and
  Butland (1984), as in MATLAB's ``pchip`` and SciPy's ``PchipInterpolator``:
  a weighted harmonic mean of the neighbouring slopes, zero where they differ
  in sign.  Interior segments agree with SciPy; the end tangents are 0 as in
  the uniform case (SciPy uses a one-sided three-point formula instead).
  "harmonic" drops the sign test; "regular" is the mean of the two slopes.
* ``log=True``: the paper's LPCHIP, exp of the PCHIP of log(values), for
  exponential zooms (values must be positive).

Outside [u_first, u_last] the curve holds its end values.  ``inverse(y)``
returns the u with s(u) = y (monotone keys and tangents only), by a segment
search and the per-segment solver of :mod:`pchip.solver`; y beyond the
range clamps to the end knots, and on a plateau the first u is returned.
"""
from __future__ import annotations

import numpy as np

from .hermite import TANGENT_RULES, hermite
from .solver import METHODS, solve_hermite


class Spline:
    """A piecewise cubic Hermite curve through keys (see the module docstring)."""

    def __init__(self, values, knots=None, tangents="monotone", log=False):
        values = np.asarray(values, dtype=float)
        if values.ndim != 1:
            raise ValueError(f"values must be one-dimensional, got shape {values.shape}")
        if values.size < 2:
            raise ValueError(f"need at least two keys, got {values.size}")
        if not np.all(np.isfinite(values)):
            raise ValueError("values must be finite (found NaN or infinity)")
        if tangents not in TANGENT_RULES:
            raise ValueError(f"tangents must be one of {sorted(TANGENT_RULES)}, got {tangents!r}")
        if log and np.any(values <= 0):
            raise ValueError("log=True (LPCHIP) needs strictly positive values")
        if knots is None:
            knots_arr = np.arange(values.size, dtype=float)
        else:
            knots_arr = np.asarray(knots, dtype=float)
            if knots_arr.shape != values.shape:
                raise ValueError(f"knots and values differ in length: {knots_arr.shape} vs {values.shape}")
            if not np.all(np.isfinite(knots_arr)):
                raise ValueError("knots must be finite")
            if np.any(np.diff(knots_arr) <= 0):
                raise ValueError("knots must be strictly increasing")
        self.values = values
        self.knots = knots_arr
        self.uniform = knots is None
        self.tangents = tangents
        self.log = bool(log)
        keys = np.log(values) if log else values
        self._keys = keys
        h = np.diff(knots_arr)
        if self.uniform:
            m = _uniform_tangents(keys, tangents)
            self._m_left, self._m_right = m[:-1], m[1:]
        else:
            m = _knot_tangents(keys, h, tangents)
            self._m_left, self._m_right = h * m[:-1], h * m[1:]
        self._h = h

    def __repr__(self):
        kind = "LPCHIP" if self.log else "PCHIP"
        return f"Spline({kind}, {self.values.size} keys, tangents={self.tangents!r})"

    def _segment(self, u):
        k = np.clip(np.searchsorted(self.knots, u, side="right") - 1, 0, self.knots.size - 2)
        return k

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        uc = np.clip(u, self.knots[0], self.knots[-1])
        k = self._segment(uc)
        t = (uc - self.knots[k]) / self._h[k] if not self.uniform else uc - self.knots[k]
        out = hermite(self._keys[k], self._keys[k + 1], self._m_left[k], self._m_right[k], t)
        if self.log:
            # exp(log(v)) may miss v by an ulp: at a key, return the key itself.
            out = np.where(t == 0, self.values[k], np.where(t == 1, self.values[k + 1], np.exp(out)))
        out = np.where(np.isnan(u), np.nan, out)
        return out if out.ndim else float(out)

    def is_monotone(self):
        """True when the keys never change direction and the tangents are monotone."""
        d = np.diff(self._keys)
        return self.tangents == "monotone" and (np.all(d >= 0) or np.all(d <= 0))

    def inverse(self, y, method="accurate", backend="numpy"):
        """The u with s(u) = y, for arrays of y (see the module docstring).

        ``method`` is the per-segment solver's ("accurate": within 1 ulp of the
        segment's exact inverse; "fast").  ``backend="jax"`` runs the segment
        search and the solver in JAX (float64) and returns a JAX array.
        """
        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {method!r}")
        if backend not in ("numpy", "jax"):
            raise ValueError(f"backend must be 'numpy' or 'jax', got {backend!r}")
        if not self.is_monotone():
            raise ValueError("inverse needs monotone keys and tangents='monotone'")
        if backend == "jax":
            from . import jax as pj
            return pj.spline_inverse(self._inverse_tables(), y, method=method, log=self.log,
                                     uniform=self.uniform, decreasing=self._decreasing())
        y = np.asarray(y, dtype=float)
        with np.errstate(all="ignore"):
            u = _inverse(np, self._inverse_tables(), y, method, self.log, self.uniform,
                         self._decreasing())
        return u if u.ndim else float(u)

    def _decreasing(self):
        return bool(self._keys[-1] < self._keys[0])

    def _inverse_tables(self):
        """(keys, search keys, left tangents, right tangents, knots, steps) for inversion."""
        keys = self._keys
        search = -keys if self._decreasing() else keys
        return keys, search, self._m_left, self._m_right, self.knots, self._h


def _inverse(xp, tables, y, method, log, uniform, decreasing):
    """Segment search plus the per-segment inverse, in the array namespace ``xp``."""
    keys, search, m_left, m_right, knots, h = tables
    w = xp.log(y) if log else y
    target = -w if decreasing else w
    k = xp.clip(xp.searchsorted(search, target, side="left") - 1, 0, keys.shape[0] - 2)
    t = solve_hermite(xp, keys[k], keys[k + 1], m_left[k], m_right[k], w, method=method)
    # Keep the first u of a plateau that spans the target.
    t = xp.where(keys[k] == keys[k + 1], 0.0, t)
    u = knots[k] + t if uniform else knots[k] + h[k] * t
    return xp.where(xp.isnan(w), xp.nan, u)


def _uniform_tangents(keys, rule):
    """The paper's tangents at every key; the end keys are their own neighbours."""
    d = np.diff(keys)
    d_prev = np.concatenate([[0.0], d])
    d_next = np.concatenate([d, [0.0]])
    return TANGENT_RULES[rule](d_prev, d_next)


def _knot_tangents(keys, h, rule):
    """Non-uniform tangents (derivatives in u) at every key; 0 at the ends,
    except for the regular rule, where the missing slope counts as 0."""
    delta = np.diff(keys) / h
    m = np.zeros(keys.size)
    dp, dn = delta[:-1], delta[1:]
    hp, hn = h[:-1], h[1:]
    if rule == "regular":
        m[1:-1] = 0.5 * (dp + dn)
        m[0], m[-1] = 0.5 * delta[0], 0.5 * delta[-1]
        return m
    w1, w2 = 2.0 * hn + hp, hn + 2.0 * hp
    with np.errstate(all="ignore"):
        inner = (w1 + w2) / (w1 / dp + w2 / dn)
    ok = (dp != 0) & (dn != 0) & np.isfinite(inner)
    if rule == "monotone":
        ok &= np.sign(dp) == np.sign(dn)
    m[1:-1] = np.where(ok, inner, 0.0)
    return m
