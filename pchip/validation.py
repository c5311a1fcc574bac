"""Argument checks shared by the public functions: real numbers only.

A numerical argument may be a Python or NumPy real number (bool, int,
float) or an array of them.  None, strings, bytes, complex numbers and
object arrays are refused with a ``TypeError`` that names the argument,
never read as NaN or parsed.
"""
from __future__ import annotations

import numbers

import numpy as np

__all__ = ["real_float", "real_array", "real_arrays", "check_unit"]

_REAL_KINDS = "biuf"


def real_float(value):
    """``value`` as a Python float when it is a real scalar, else None (use the array route)."""
    if type(value) is float:
        return value
    if isinstance(value, (numbers.Real, np.bool_)):
        try:
            return float(value)
        except OverflowError:       # an int beyond the double range
            return None
    return None


def real_array(name, value):
    """``value`` as a float64 array; TypeError naming ``name`` unless it is real."""
    if isinstance(value, int) and not isinstance(value, bool):
        try:
            float(value)
        except OverflowError:
            raise ValueError(f"{name}: an integer of {value.bit_length()} bits is beyond the double range") from None
    if value is None or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a real number or an array of them, got {type(value).__name__}")
    try:
        array = np.asarray(value)
    except Exception as err:            # ragged lists and the like
        raise TypeError(f"{name} must be a real number or an array of them: {err}") from None
    if array.dtype.kind not in _REAL_KINDS:
        raise TypeError(f"{name} must be real, got dtype {array.dtype} ({type(value).__name__})")
    try:
        return array.astype(np.float64)
    except OverflowError as err:
        raise TypeError(f"{name}: {err}") from None


def real_arrays(names, values):
    """Float64 arrays of one broadcast shape (read-only views), one per name."""
    arrays = [real_array(n, v) for n, v in zip(names, values)]
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError as err:
        raise ValueError(f"{', '.join(names)} do not broadcast: {err}") from None


def check_unit(name, values, allow_nan=True):
    """ValueError naming ``name`` unless every value lies in [0, 1] (or is NaN, where allowed)."""
    values = np.asarray(values)
    bad = (values < 0) | (values > 1) | (False if allow_nan else np.isnan(values))
    if np.any(bad):
        raise ValueError(f"{name} must lie in [0, 1]; got {name} = {float(values[bad].flat[0])!r}")
