"""What C returns where Python raises: the IEEE results the ports must give.

A C port divides by zero and calls libm outside its domain without a second
thought; Python raises ``ZeroDivisionError``, ``ValueError`` or
``OverflowError`` instead.  These wrappers map each back to the infinity or
NaN the C code gets, so that a port never raises where upstream returns.
The libm functions take the ``libm`` object the port was given (the
:mod:`math` module, or :data:`pchip.study.correctly_rounded.SCALAR_LIBM`).
"""
from __future__ import annotations

import math

__all__ = ["divide", "sqrt", "exp", "log", "acos", "cos"]


def divide(a, b):
    """a / b with IEEE semantics (Python raises on a zero divisor; C returns inf or NaN)."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def sqrt(libm, v):
    """``libm.sqrt(v)``; NaN for v < 0, as C's sqrt."""
    try:
        return float(libm.sqrt(v))
    except ValueError:
        return math.nan


def exp(libm, v):
    """``libm.exp(v)``; +inf on overflow, as C's exp."""
    try:
        return float(libm.exp(v))
    except OverflowError:
        return math.inf


def log(libm, v):
    """``libm.log(v)``; -inf at +-0 and NaN below 0, as C's log."""
    try:
        return float(libm.log(v))
    except ValueError:
        return -math.inf if v == 0.0 else math.nan


def acos(libm, v):
    """``libm.acos(v)``; NaN for |v| > 1, as C's acos."""
    try:
        return float(libm.acos(v))
    except ValueError:
        return math.nan


def cos(libm, v):
    """``libm.cos(v)``; NaN at +-inf, as C's cos."""
    try:
        return float(libm.cos(v))
    except ValueError:
        return math.nan
