"""CSS ``cubic-bezier()`` timing functions with a correctly rounded inverse.

A CSS timing function is the Bezier curve from (0, 0) to (1, 1) with control
points (p1x, p1y) and (p2x, p2y), p1x and p2x in [0, 1]:

    x(t) = 3 (1 - t)^2 t p1x + 3 (1 - t) t^2 p2x + t^3,

and y(t) likewise.  A browser maps an input progress x to t with x(t) = x
(the inverse problem of the paper, on a cubic with end tangents 3 p1x and
3 (1 - p2x)) and outputs y(t).

:meth:`CubicBezier.parameter` returns the double nearest the exact root of
the curve with the given doubles: 3 p1x and 1 - p2x are never rounded.  How:

1. a candidate t: the safeguarded Halley iteration of the Hermite segment
   with the tangents rounded to doubles (:mod:`pchip._core.candidates`);
2. a double-double Newton step on the exact curve (3 p1x as an exact pair,
   3 (1 - p2x) to about 2^-105), and the residual's sign at the midpoints to
   the two neighbouring doubles, read with the package's one bound: the
   candidate is the correctly rounded root exactly when the sign changes
   between them (x(t) increases on [0, 1]); up to three more certified
   steps where the first is not decided;
3. where a sign is too close to call (a tie, a flat point of inflection, a
   root below 2^-960), it is decided with exact integer arithmetic
   (:func:`pchip.exact_roots.bezier_root`: galloping from the candidate and
   bisection on the doubles).

The same certificate as every inversion of the package
(:mod:`pchip._core.certificate`): the curve is the Hermite segment
(0, 1, 3 p1x, 3 (1 - p2x)) with tangents given as double-double pairs;
compiled with numba for NumPy and Python floats, traced in
:func:`pchip.jax.bezier_parameter`.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._core import compiled
from ._core.binary32 import run_float32
from ._core.css import bezier_slope, bezier_x
from .validation import check_finite, check_unit
from .validation import float32_arrays, promotes_to_float32, real_arrays

__all__ = ["CubicBezier", "bezier_x", "bezier_slope"]



class CubicBezier:
    """A CSS ``cubic-bezier(p1x, p1y, p2x, p2y)`` timing function.

    Parameters
    ----------
    p1x, p1y, p2x, p2y : float or array_like
        The two inner control points; p1x and p2x in [0, 1] (then x(t)
        increases on [0, 1] and the inverse is unique), p1y and p2y any
        finite reals (overshoot is allowed, as in CSS).  Arrays broadcast
        with each other and with the x given to the methods.

    Raises
    ------
    ValueError
        p1x or p2x outside [0, 1], or a control point not finite.
    TypeError
        A control point is not real.

    Examples
    --------
    >>> from pchip import CubicBezier
    >>> ease = CubicBezier(0.25, 0.1, 0.25, 1.0)
    >>> ease.parameter(0.0), ease.parameter(1.0)
    (0.0, 1.0)
    >>> linear = CubicBezier(0.0, 0.0, 1.0, 1.0)
    >>> float(linear(0.5))
    0.5
    """

    def __init__(self, p1x: ArrayLike, p1y: ArrayLike, p2x: ArrayLike, p2y: ArrayLike):
        names = ("p1x", "p1y", "p2x", "p2y")
        self._float32 = promotes_to_float32((p1x, p1y, p2x, p2y))
        arrays = (float32_arrays if self._float32 else real_arrays)(names, (p1x, p1y, p2x, p2y))
        for name, a in zip(names, arrays):
            check_finite(name, a)
        check_unit("p1x", arrays[0])
        check_unit("p2x", arrays[2])
        self._points = arrays       # read-only views, checked once
        self._scalar_points = ((float(arrays[0]), float(arrays[2])) if arrays[0].ndim == 0 and arrays[2].ndim == 0
                               else None)

    p1x = property(lambda self: self._points[0], doc="The first control point's x, in [0, 1].")
    p1y = property(lambda self: self._points[1], doc="The first control point's y.")
    p2x = property(lambda self: self._points[2], doc="The second control point's x, in [0, 1].")
    p2y = property(lambda self: self._points[3], doc="The second control point's y.")

    def __repr__(self):
        def show(a):
            return repr(float(a)) if a.ndim == 0 else repr(a)
        return (f"CubicBezier({show(self.p1x)}, {show(self.p1y)}, {show(self.p2x)}, "
                f"{show(self.p2y)})")

    def _inputs(self, x):
        p1x, p2x, xa = real_arrays(("p1x", "p2x", "x"), (self.p1x, self.p2x, x))
        check_unit("x", xa)
        return p1x, p2x, xa

    def parameter(self, x: ArrayLike, *, backend: str = "numpy") -> float | np.ndarray:
        """The curve parameter t in [0, 1] with x(t) = x, correctly rounded.

        Parameters
        ----------
        x : float or array_like
            Input progress, in [0, 1] (NaN gives NaN).
        backend : {"numpy", "jax"}, keyword-only
            ``"jax"`` runs :func:`pchip.jax.bezier_parameter` (the same
            doubles; needs JAX's 64-bit mode) and returns its array.

        Returns
        -------
        float or numpy.ndarray
            The double nearest the exact root of the exact curve (a float
            when every input is a scalar).

        Raises
        ------
        ValueError
            x outside [0, 1], or an unknown backend.

        Examples
        --------
        >>> from pchip import CubicBezier
        >>> CubicBezier(1/3, 0.0, 2/3, 1.0).parameter(0.25)  # 3 * (1/3) is not 1 in doubles
        0.25
        >>> CubicBezier(0.0, 0.0, 1.0, 1.0).parameter([0.0, 0.5])
        array([0. , 0.5])
        """
        if backend == "jax":
            from . import _jax as pj
            return pj.bezier_parameter(self.p1x, self.p2x, x)
        if backend != "numpy":
            raise ValueError(f"backend must be 'numpy' or 'jax', got {backend!r}")
        if self._float32 and promotes_to_float32([np.float32(0), x]):
            return run_float32(compiled.BEZIER, ("p1x", "p2x", "x"), (self.p1x, self.p2x, x), True,
                               lambda p1x, p2x, xa: check_unit("x", xa))
        if self._scalar_points is not None and type(x) is float and (0.0 <= x <= 1.0 or x != x):
            return compiled.BEZIER.scalar(self._scalar_points + (x,), True)
        p1x, p2x, xa = self._inputs(x)
        t = compiled.BEZIER.run((p1x, p2x, xa), True)
        return float(t) if t.ndim == 0 else t

    def __call__(self, x: ArrayLike) -> float | np.ndarray:
        """y(t) at the parameter t of input progress ``x``: the eased output.

        Parameters
        ----------
        x : float or array_like
            Input progress, in [0, 1].

        Returns
        -------
        float or numpy.ndarray
            y(t), evaluated in double from the correctly rounded t.
        """
        t = np.asarray(self.parameter(x))
        y = bezier_x(self.p1y, self.p2y, t.astype(np.float64))
        if t.dtype == np.float32:
            y = y.astype(np.float32)
            return y if y.ndim else y[()]
        return float(y) if y.ndim == 0 else y
