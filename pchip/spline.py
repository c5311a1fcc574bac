"""Keyframe curves: PCHIP through many keys, uniform or not, and LPCHIP.

``Spline(values, knots=None, tangents="monotone", log=False, ends=None)``,
``Spline.from_scipy(piecewise_polynomial)``

* ``knots=None``: the keys stand at u = 0, 1, ..., n-1, the paper's constant
  step, and the tangents follow the paper's rules (Eqs. 1-4).  By default
  without the paper's absolute 1e-20 thresholds, so the curve is scale-free
  (keys times 2^k give the same u); ``paper_thresholds=True`` keeps them, and
  then every interior segment equals :func:`pchip.paper.pchip` on the four
  surrounding keys (the figures use it where they reproduce the paper).  At the two ends the missing neighbour is the
  end key itself (d = 0 there), so the end tangent is 0 for the harmonic and
  monotone rules and d/2 for the regular one.
* ``knots=`` (strictly increasing): the non-uniform PCHIP of Fritsch and
  Butland (1984), as in MATLAB's ``pchip`` and SciPy's ``PchipInterpolator``:
  a weighted harmonic mean of the neighbouring slopes, zero where they differ
  in sign.  At the two ends (``ends="one-sided"``, the default with knots)
  the one-sided three-point estimate of SciPy and MATLAB, made zero where its
  sign differs from the end slope's and limited to 3 times that slope where
  the first two slopes differ in sign (Moler, *Numerical Computing with
  MATLAB*, 3.6); two keys give the straight line.  So the curve is SciPy's
  ``PchipInterpolator`` to within a few ulps, ends included.
  ``ends="flat"`` gives the paper's zero end tangents instead.  "harmonic"
  drops the sign tests; "regular" is the mean of the two slopes, with the
  unlimited three-point estimate (one-sided) or half the end slope (flat) at
  the ends.
* ``log=True``: the paper's LPCHIP, exp of the PCHIP of log(values), for
  exponential zooms (values must be positive).
* ``values`` of shape (n, d): d curves at once over the same knots (the same
  bits as d scalar curves); evaluation returns a trailing axis of length d.
  Only scalar keys are inverted.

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
from numpy.typing import ArrayLike

from .backend import NUMPY
from .hermite import PAPER_EPS, TANGENT_RULES, hermite
from ._core import compiled, tangents
from .piecewise import InverseTables, curve_inverse, curve_parameter, locate
from .solver import DEFAULT_METHOD, check_method, solve_hermite
from .validation import real_array

__all__ = ["Spline"]


class Spline:
    """A piecewise cubic Hermite curve through keys (see the module docstring).

    Parameters
    ----------
    values : array_like, shape (n,) or (n, d)
        The keys (finite; n >= 2).  Shape (n, d) gives d curves at once.
    knots : array_like, shape (n,), optional
        Strictly increasing parameters of the keys.  Without them the keys
        stand at u = 0, 1, ..., n-1 and follow the paper's rules.
    tangents : {"monotone", "harmonic", "regular"}
        The tangent rule (Figs. 1-3); "monotone" is PCHIP.
    log : bool
        LPCHIP: interpolate log(values) and exponentiate (values > 0).
    ends : {"one-sided", "flat"}, optional
        With knots: SciPy's and MATLAB's one-sided end rule (the default) or
        the paper's zero end tangents.
    paper_thresholds : bool
        Without knots: apply the paper's absolute thresholds (a tangent is 0
        where |d| or |Delta| is below 1e-20, Fig. 11).  The default, False,
        is scale-free.

    Raises
    ------
    ValueError
        Keys of the wrong shape, not finite, non-positive with ``log``;
        knots not strictly increasing or of another length; an unknown rule;
        tangents that overflow the double range.
    TypeError
        Values or knots that are not real; ``log`` not a bool.

    Examples
    --------
    >>> from pchip import Spline
    >>> s = Spline([0.0, 1.0, 4.0, 9.0])        # keys at u = 0, 1, 2, 3
    >>> s(1.5)
    2.21875
    >>> s.inverse(2.21875)
    1.5
    >>> Spline([[0.0, 10.0], [1.0, 20.0]])(0.5)  # two curves at once
    array([ 0.5, 15. ])
    """

    def __init__(self, values: ArrayLike, knots: ArrayLike | None = None, tangents: str = "monotone",
                 log: bool = False, ends: str | None = None, paper_thresholds: bool = False) -> None:
        values = np.array(real_array("values", values), dtype=float)   # a copy
        if values.ndim not in (1, 2):
            raise ValueError(f"values must have shape (n,) or (n, d), got shape {values.shape}")
        if values.shape[0] < 2:
            raise ValueError(f"need at least two keys, got {values.shape[0]}")
        if not np.all(np.isfinite(values)):
            raise ValueError("values must be finite (found NaN or infinity)")
        if not isinstance(tangents, str) or tangents not in TANGENT_RULES:
            raise ValueError(f"tangents must be one of {sorted(TANGENT_RULES)}, got {tangents!r}")
        if not isinstance(log, (bool, np.bool_)):
            raise TypeError(f"log must be True or False, got {log!r}")
        if not isinstance(paper_thresholds, (bool, np.bool_)):
            raise TypeError(f"paper_thresholds must be True or False, got {paper_thresholds!r}")
        if paper_thresholds and knots is not None:
            raise ValueError("paper_thresholds=True applies to the paper's uniform rules (knots=None)")
        if log and np.any(values <= 0):
            raise ValueError("log=True (LPCHIP) needs strictly positive values")
        if ends is not None and (not isinstance(ends, str) or ends not in ("one-sided", "flat")):
            raise ValueError(f"ends must be 'one-sided' or 'flat', got {ends!r}")
        if knots is None and ends == "one-sided":
            raise ValueError("ends='one-sided' needs knots: the uniform form keeps the paper's end rule")
        ends = ends or ("flat" if knots is None else "one-sided")
        if knots is None:
            knots_arr = np.arange(values.shape[0], dtype=float)
        else:
            knots_arr = np.array(real_array("knots", knots), dtype=float)
            if knots_arr.shape != values.shape[:1]:
                raise ValueError(f"knots and values differ in length: {knots_arr.shape} vs {values.shape}")
            if not np.all(np.isfinite(knots_arr)):
                raise ValueError("knots must be finite")
            with np.errstate(over="ignore"):
                steps = np.diff(knots_arr)
            if np.any(steps <= 0):
                raise ValueError("knots must be strictly increasing")
            if not np.all(np.isfinite(steps)):
                raise ValueError("knots must be closer than the double range allows (a step overflows)")
        keys = np.log(values) if log else values
        with np.errstate(over="ignore"):
            if not np.all(np.isfinite(np.diff(keys, axis=0))):
                raise ValueError("the differences of successive values overflow the double range: "
                                 "scale the values down")
        h = _columns(np.diff(knots_arr), keys)
        if knots is None:
            m = _uniform_tangents(keys, tangents, PAPER_EPS if paper_thresholds else 0.0)
            m_left, m_right = m[:-1], m[1:]
        else:
            m = _knot_tangents(keys, h, tangents, ends)
            m_left, m_right = h * m[:-1], h * m[1:]
        if not (np.all(np.isfinite(m_left)) and np.all(np.isfinite(m_right))):
            raise ValueError("the tangents overflow the double range (keys too far apart for their "
                             "knots): scale the values down")
        self._finish(values, knots_arr, knots is None, tangents, ends, bool(log), keys, m_left, m_right)

    def _finish(self, values, knots, uniform, tangents, ends, log, keys, m_left, m_right):
        """Store the curve and compute, once, what evaluation and the inverse need."""
        self.values, self.knots, self.uniform = values, knots, uniform
        self.tangents, self.ends, self.log = tangents, ends, log
        self._keys, self._m_left, self._m_right, self._h = keys, m_left, m_right, np.diff(knots)
        self._device_tables = None
        for array in (self.values, self.knots, self._keys, self._m_left, self._m_right, self._h):
            array.flags.writeable = False
        d = np.diff(keys, axis=0)
        ordered = bool(keys.ndim == 1 and (np.all(d >= 0) or np.all(d <= 0)))
        if tangents == "given":
            # Given tangents: monotone where each has the sign of its segment's
            # step and at most 3 times it (the solver's Hermite guarantee).
            with np.errstate(all="ignore"):
                ratios = np.concatenate([m_left / d, m_right / d])[np.concatenate([d, d]) != 0]
            flat_ok = np.all((m_left == 0) & (m_right == 0) | (d != 0))
            self._monotone = bool(ordered and flat_ok and np.all((ratios >= 0) & (ratios <= 3)))
        else:
            self._monotone = bool(tangents == "monotone" and ordered)
        if keys.ndim > 1:                     # d curves at once: evaluation only
            self._decreasing, self._tables = False, None
            return
        self._decreasing = bool(keys[-1] < keys[0])
        search = -keys if self._decreasing else keys
        search.flags.writeable = False
        self._tables = InverseTables(keys, search, self._m_left, self._m_right, self.knots, self._h)
        # The compiled kernel's one argument: the tables as rows of one array (short rows padded).
        self._packed = np.zeros((6, keys.shape[0]))
        for row, table in zip(self._packed, self._tables):
            row[:table.shape[0]] = table

    @classmethod
    def from_scipy(cls, curve):
        """The same curve as a SciPy cubic piecewise polynomial, with :meth:`inverse`.

        ``curve`` is a ``PchipInterpolator``, ``Akima1DInterpolator``,
        ``CubicHermiteSpline`` or any continuous ``PPoly`` of degree at most 3
        with one piece per knot interval and scalar values.  The keys are its
        values at the knots and each segment's end tangents its derivatives
        there, so the Hermite form evaluates the same cubics (to within a few
        ulps of the data's scale).  Outside the knots the curve holds its end
        values, whatever the SciPy object's ``extrapolate``.  The inverse needs
        monotone keys and tangents with the sign of their segment and at most
        3 times its slope (``is_monotone``).

        Parameters
        ----------
        curve : scipy.interpolate.PPoly
            A cubic piecewise polynomial with scalar values.

        Returns
        -------
        Spline
            The same curve (``tangents == "given"``).

        Raises
        ------
        TypeError
            ``curve`` is not a piecewise polynomial.
        ValueError
            Vector values, degree above 3, knots out of order, non-finite
            coefficients, or a jump at a knot.

        Examples
        --------
        >>> from scipy.interpolate import PchipInterpolator
        >>> from pchip import Spline
        >>> curve = PchipInterpolator([0.0, 1.0, 3.0], [0.0, 2.0, 3.0])
        >>> s = Spline.from_scipy(curve)
        >>> bool(abs(s(2.0) - curve(2.0)) < 1e-15), s.inverse(2.0)
        (True, 1.0)
        """
        from scipy.interpolate import PPoly
        if not isinstance(curve, PPoly):         # a BPoly has .c and .x too, in another basis
            raise TypeError(f"curve must be a SciPy PPoly (PchipInterpolator, Akima1DInterpolator, "
                            f"CubicHermiteSpline, ...), got {type(curve).__name__}")
        c, x = real_array("curve.c", curve.c), real_array("curve.x", curve.x)
        if c.ndim != 2:
            raise ValueError(f"curve must have scalar values, got coefficients of shape {c.shape}")
        if c.shape[0] > 4:
            raise ValueError(f"curve must be cubic (degree <= 3), got degree {c.shape[0] - 1}")
        if x.ndim != 1 or x.size != c.shape[1] + 1 or not np.all(np.diff(x) > 0):
            raise ValueError("curve must have strictly increasing knots, one piece per interval")
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(x))):
            raise ValueError("curve must have finite coefficients and knots")
        c = np.concatenate([np.zeros((4 - c.shape[0], c.shape[1])), c])
        h = np.diff(x)
        left = c[3]
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            right = ((c[0] * h + c[1]) * h + c[2]) * h + c[3]
            # Continuity to rounding: within 64 ulps of the pieces' largest term.
            terms = np.max(np.abs([((c[0] * h) * h) * h, (c[1] * h) * h, c[2] * h, c[3]]), axis=0)
        if not np.all(np.isfinite(right)):
            raise ValueError("curve's values overflow the double range between its knots")
        scale = np.maximum(terms[:-1], terms[1:])
        if np.any(np.abs(right[:-1] - left[1:]) > 64 * np.spacing(np.maximum(scale, np.finfo(float).tiny))):
            raise ValueError("curve must be continuous at its knots (a PPoly with jumps is not a Hermite curve)")
        keys = np.concatenate([left, right[-1:]])
        m_left = c[2] * h
        m_right = ((3.0 * c[0] * h + 2.0 * c[1]) * h + c[2]) * h
        # A zero end derivative comes back from the power form as rounding
        # noise (say -3e-16 of the step): read it as the zero it is.
        noise = 64 * np.spacing(np.maximum(terms, np.finfo(float).tiny))
        m_right = np.where(np.abs(m_right) <= noise, 0.0, m_right)
        self = cls.__new__(cls)
        self._finish(keys.copy(), x.copy(), False, "given", "given", False, keys.copy(), m_left, m_right)
        return self

    def __repr__(self):
        kind = "LPCHIP" if self.log else "PCHIP"
        shape = "" if self.values.ndim == 1 else f" of dimension {self.values.shape[1]}"
        return f"Spline({kind}, {self.values.shape[0]} keys{shape}, tangents={self.tangents!r})"

    def _segment(self, u):
        k = np.clip(np.searchsorted(self.knots, u, side="right") - 1, 0, self.knots.size - 2)
        return k

    def __call__(self, u):
        u = real_array("u", u)
        uc = np.clip(u, self.knots[0], self.knots[-1])
        k = self._segment(uc)
        t = (uc - self.knots[k]) / self._h[k] if not self.uniform else uc - self.knots[k]
        nan = np.isnan(u)
        if self.values.ndim > 1:              # d curves: a trailing axis of length d
            t, nan = t[..., None], nan[..., None]
        # A curve that overshoots the double range (a non-monotone rule between huge keys)
        # evaluates to +-inf there, as IEEE arithmetic rounds an overflow: no warning.
        with np.errstate(over="ignore", invalid="ignore"):
            out = hermite(self._keys[k], self._keys[k + 1], self._m_left[k], self._m_right[k], t)
            if self.log:
                # exp(log(v)) may miss v by an ulp: at a key, return the key itself.
                out = np.where(t == 0, self.values[k], np.where(t == 1, self.values[k + 1], np.exp(out)))
        out = np.where(nan, np.nan, out)
        return out if out.ndim else float(out)

    def is_monotone(self):
        """True when the keys never change direction and the tangents are monotone
        (scalar keys only: d curves at once are never inverted)."""
        return self._monotone

    def _check_invertible(self):
        if self.values.ndim > 1:
            raise ValueError(f"inverse needs scalar keys (values of shape (n,)), got shape {self.values.shape}")
        if self._monotone:
            return
        if self.tangents == "given":
            raise ValueError("inverse needs a monotone curve: this one's values change direction, or a tangent "
                             "has the wrong sign or exceeds 3 times its segment's slope")
        if self.tangents != "monotone":
            raise ValueError(f"inverse needs the monotone rule: build the curve with tangents='monotone' "
                             f"(this one has tangents={self.tangents!r})")
        raise ValueError("inverse needs monotone values: these change direction")

    @property
    def inverse_tables(self):
        """The :class:`InverseTables` of this curve (read-only arrays)."""
        return self._tables

    def inverse(self, y: ArrayLike, *, method: str = DEFAULT_METHOD, backend: str = "numpy"):
        """The u with s(u) = y (see the module docstring for the clamping rule).

        Parameters
        ----------
        y : float or array_like
            Values of the curve to invert.
        method : {"accurate", "fast"}, keyword-only
            The per-segment solver: "accurate" (the default; t correctly
            rounded on its segment, then u = u_k + h_k t) or "fast".
        backend : {"numpy", "jax"}, keyword-only
            "jax" runs the segment search and the solver in JAX (float64;
            JAX's 64-bit mode must be on, see :mod:`pchip.jax`).

        Returns
        -------
        float, numpy.ndarray or jax.Array
            u, of y's shape (a float for a scalar y with NumPy).  y beyond
            the curve's range gives the end knot; on a plateau the first u;
            NaN gives NaN.

        Raises
        ------
        ValueError
            The curve is not monotone or has vector keys; an unknown method
            or backend.
        TypeError
            y is not real.

        Examples
        --------
        >>> from pchip import Spline
        >>> s = Spline([0.0, 1.0, 4.0, 9.0], knots=[0.0, 0.5, 2.0, 2.5])
        >>> u = s.inverse([0.0, 4.0, 100.0])
        >>> u
        array([0. , 2. , 2.5])
        >>> s.inverse(s(1.2))
        1.2
        """
        check_method(method)
        if backend not in ("numpy", "jax"):
            raise ValueError(f"backend must be 'numpy' or 'jax', got {backend!r}")
        self._check_invertible()
        if backend == "jax":
            from . import jax as pj
            y = pj.real_jax_array("y", y)
            if self._device_tables is None:          # sent to the device once, kept there
                self._device_tables = pj.device_tables(self._tables)
            return pj.spline_inverse(self._device_tables, y, method=method, log=self.log,
                                     uniform=self.uniform, decreasing=self._decreasing)
        if type(y) is not float:
            y = real_array("y", y)
            if y.ndim == 0:
                y = float(y)
        if not compiled.AVAILABLE:
            with np.errstate(all="ignore"):
                u = curve_inverse(NUMPY, self._tables, np.asarray(y), method=method, log=self.log,
                                  uniform=self.uniform, decreasing=self._decreasing, hermite_solver=solve_hermite)
            return u if u.ndim else float(u)
        if type(y) is float:
            k, t, w, u = compiled.kernels().curve_scalar(self._packed, y, method == "accurate", self.log,
                                                         self._decreasing, self.uniform)
            if t < 0.0:
                _, _, u = self._settle(np.array([k]), np.array([t]), np.array([w]), np.array([u]))
                return float(u[0])
            return u
        _, _, u = self._compiled_locate(y, method)
        return u.reshape(y.shape)

    def _compiled_locate(self, y, method):
        """(k, t, u) as flat arrays, from the compiled kernel; undecided t settled exactly."""
        flat = np.array(y, dtype=np.float64, order="C").reshape(-1)
        out = np.empty((4, flat.size))
        compiled.run_loop("curve_locate", flat.size, self._packed, flat, method == "accurate", self.log,
                          self._decreasing, self.uniform, out)
        k, t, w, u = out
        if (t < 0.0).any():
            return self._settle(k.astype(np.int64), t, w, u)
        return k, t, u

    def _settle(self, k, t, w, u):
        """The undecided t (encoded -1 - t) settled by the exact fallback, and their u."""
        todo = np.flatnonzero(t < 0)
        if todo.size:
            tables = self._tables
            kt = k[todo]
            t[todo] = compiled.HERMITE.fix(tables.keys[kt], tables.keys[kt + 1], tables.m_left[kt],
                                           tables.m_right[kt], w[todo], -1.0 - t[todo])
            u[todo] = curve_parameter(NUMPY, tables, kt, t[todo], self.uniform)
        return k, t, u

    def locate(self, y, *, method=DEFAULT_METHOD):
        """(k, t): the segment index and the segment's parameter of :meth:`inverse`.

        u = knots[k] + steps[k] t; t is what the per-segment solver returns (NumPy).
        """
        check_method(method)
        self._check_invertible()
        y = real_array("y", y)
        if not compiled.AVAILABLE:
            with np.errstate(all="ignore"):
                k, t = locate(NUMPY, self._tables, y, method=method, log=self.log, decreasing=self._decreasing,
                              hermite_solver=solve_hermite)
            if y.ndim == 0:
                return int(k), float(t)
            return k, t
        k, t, _ = self._compiled_locate(y, method)
        if y.ndim == 0:
            return int(k[0]), float(t[0])
        return k.astype(np.int64).reshape(y.shape), t.reshape(y.shape)


def _columns(h, keys):
    """The steps h shaped to broadcast against keys of shape (n,) or (n, d)."""
    return h.reshape(h.shape + (1,) * (keys.ndim - 1))


def _uniform_tangents(keys, rule, eps):
    """The paper's tangents at every key; the end keys are their own neighbours
    (``eps``: the paper's absolute threshold, or 0 for the scale-free rule)."""
    d = np.diff(keys, axis=0)
    zero = np.zeros((1,) + keys.shape[1:])
    d_prev = np.concatenate([zero, d])
    d_next = np.concatenate([d, zero])
    if rule == "regular":
        return TANGENT_RULES[rule](d_prev, d_next)
    if eps == 0:
        return tangents.harmonic(np, d_prev, d_next, monotone=rule == "monotone")
    return TANGENT_RULES[rule](d_prev, d_next, eps)


def _one_sided(h0, h1, m0, m1, monotone):
    """The end derivative from the end slope m0 and the next one m1 (SciPy's
    PchipInterpolator._edge_case when ``monotone``)."""
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if monotone:
        steep = (np.sign(m0) != np.sign(m1)) & (np.abs(d) > 3.0 * np.abs(m0))
        d = np.where(np.sign(d) != np.sign(m0), 0.0, np.where(steep, 3.0 * m0, d))
    return d


def _knot_tangents(keys, h, rule, ends):
    """Non-uniform tangents (derivatives in u) at every key.  Ends: the
    one-sided estimate, or (flat) 0, except for the regular rule, where the
    missing slope counts as 0."""
    with np.errstate(over="ignore", invalid="ignore"):
        delta = np.diff(keys, axis=0) / h
    m = np.zeros(keys.shape)
    if ends == "one-sided" and keys.shape[0] == 2:
        m[:] = delta[0]                     # two keys: the straight line, as SciPy
        return m
    dp, dn = delta[:-1], delta[1:]
    hp, hn = h[:-1], h[1:]
    if rule == "regular":
        m[1:-1] = 0.5 * (dp + dn)
        m[0], m[-1] = 0.5 * delta[0], 0.5 * delta[-1]
    else:
        with np.errstate(over="ignore"):
            w1, w2 = 2.0 * hn + hp, hn + 2.0 * hp
        if not (np.all(np.isfinite(w1)) and np.all(np.isfinite(w2))):
            raise ValueError("knots must be closer than the double range allows (the weights 2 h_k + h_(k-1) "
                             "overflow): scale the knots down")
        with np.errstate(all="ignore"):
            inner = tangents.harmonic(np, dp, dn, monotone=rule == "monotone", weights=(w1, w2))
        m[1:-1] = np.where(np.isfinite(inner), inner, 0.0)
    if ends == "one-sided":
        with np.errstate(all="ignore"):
            m[0] = _one_sided(h[0], h[1], delta[0], delta[1], rule == "monotone")
            m[-1] = _one_sided(h[-1], h[-2], delta[-1], delta[-2], rule == "monotone")
    return m
