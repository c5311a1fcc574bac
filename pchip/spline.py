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
search and the per-segment solver of :mod:`pchip.solver` (correctly rounded
t on the segment with ``method="accurate"``, then u = u_k + h_k t).  One
rule covers every y the curve does not take: **y is clamped to the curve's
range** -- a y beyond the first key's value gives the first knot, beyond the
last key's value the last knot; for LPCHIP every key is positive, so y <= 0
lies below the range and is clamped like any such y.  On a plateau (equal
keys) spanning y the plateau's first u is returned; NaN gives NaN.

The curve copies its keys and knots, so changing the caller's arrays
afterwards does not change it; its tables (tangents, the segment search's
keys) are computed once, at construction.
"""
from __future__ import annotations

import numpy as np

from .backend import NUMPY
from .hermite import TANGENT_RULES, hermite
from .piecewise import InverseTables, curve_inverse, locate
from .solver import DEFAULT_METHOD, check_method
from .validation import real_array

__all__ = ["Spline"]


class Spline:
    """A piecewise cubic Hermite curve through keys (see the module docstring)."""

    def __init__(self, values, knots=None, tangents="monotone", log=False):
        values = np.array(real_array("values", values), dtype=float)   # a copy
        if values.ndim != 1:
            raise ValueError(f"values must be one-dimensional, got shape {values.shape}")
        if values.size < 2:
            raise ValueError(f"need at least two keys, got {values.size}")
        if not np.all(np.isfinite(values)):
            raise ValueError("values must be finite (found NaN or infinity)")
        if not isinstance(tangents, str) or tangents not in TANGENT_RULES:
            raise ValueError(f"tangents must be one of {sorted(TANGENT_RULES)}, got {tangents!r}")
        if not isinstance(log, (bool, np.bool_)):
            raise TypeError(f"log must be True or False, got {log!r}")
        if log and np.any(values <= 0):
            raise ValueError("log=True (LPCHIP) needs strictly positive values")
        if knots is None:
            knots_arr = np.arange(values.size, dtype=float)
        else:
            knots_arr = np.array(real_array("knots", knots), dtype=float)
            if knots_arr.shape != values.shape:
                raise ValueError(f"knots and values differ in length: {knots_arr.shape} vs {values.shape}")
            if not np.all(np.isfinite(knots_arr)):
                raise ValueError("knots must be finite")
            if np.any(np.diff(knots_arr) <= 0):
                raise ValueError("knots must be strictly increasing")
            if not np.all(np.isfinite(np.diff(knots_arr))):
                raise ValueError("knots must be closer than the double range allows (a step overflows)")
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
        for array in (self.values, self.knots, self._keys, self._m_left, self._m_right, self._h):
            array.flags.writeable = False
        self._monotone = bool(self.tangents == "monotone" and (np.all(np.diff(keys) >= 0)
                                                              or np.all(np.diff(keys) <= 0)))
        self._decreasing = bool(keys[-1] < keys[0])
        search = -keys if self._decreasing else keys
        search.flags.writeable = False
        self._tables = InverseTables(keys, search, self._m_left, self._m_right, self.knots, self._h)

    def __repr__(self):
        kind = "LPCHIP" if self.log else "PCHIP"
        return f"Spline({kind}, {self.values.size} keys, tangents={self.tangents!r})"

    def _segment(self, u):
        k = np.clip(np.searchsorted(self.knots, u, side="right") - 1, 0, self.knots.size - 2)
        return k

    def __call__(self, u):
        u = real_array("u", u)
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
        return self._monotone

    @property
    def inverse_tables(self):
        """The :class:`InverseTables` of this curve (read-only arrays)."""
        return self._tables

    def inverse(self, y, *, method=DEFAULT_METHOD, backend="numpy"):
        """The u with s(u) = y (see the module docstring for the clamping rule).

        ``method`` is the per-segment solver's: "accurate" (the default; t
        correctly rounded on its segment) or "fast".  ``backend="jax"`` runs
        the segment search and the solver in JAX (float64; JAX's 64-bit mode
        must be on, see :mod:`pchip.jax`) and returns a JAX array.  Raises ``ValueError`` for a curve that is not monotone,
        ``TypeError`` for a y that is not real.
        """
        check_method(method)
        if backend not in ("numpy", "jax"):
            raise ValueError(f"backend must be 'numpy' or 'jax', got {backend!r}")
        if not self.is_monotone():
            raise ValueError("inverse needs monotone keys and tangents='monotone'")
        if backend == "jax":
            from . import jax as pj
            y = pj.real_jax_array("y", y)
            return pj.spline_inverse(self._tables, y, method=method, log=self.log,
                                     uniform=self.uniform, decreasing=self._decreasing)
        y = real_array("y", y)
        with np.errstate(all="ignore"):
            u = curve_inverse(NUMPY, self._tables, y, method=method, log=self.log,
                              uniform=self.uniform, decreasing=self._decreasing)
        return u if u.ndim else float(u)

    def locate(self, y, *, method=DEFAULT_METHOD):
        """(k, t): the segment index and the segment's parameter of :meth:`inverse`.

        u = knots[k] + steps[k] t; t is what the per-segment solver returns (NumPy).
        """
        check_method(method)
        if not self.is_monotone():
            raise ValueError("inverse needs monotone keys and tangents='monotone'")
        with np.errstate(all="ignore"):
            return locate(NUMPY, self._tables, real_array("y", y), method=method, log=self.log,
                          decreasing=self._decreasing)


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
