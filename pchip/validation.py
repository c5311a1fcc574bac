"""The one input contract of the public API: real numbers in, float64 out.

Every numerical argument of every public entry point (``inverse``,
``inverse_hermite``, ``Spline`` and its methods, ``CubicBezier``, the
``pchip.jax`` functions) goes through :func:`real_array` (or its fast
scalar route :func:`real_float`, which accepts exactly the same scalars and
gives the same float).  The table :data:`CONTRACT` says what each kind of
input gives; ``docs/contract.md`` prints it and ``tests/test_contract.py``
checks every entry point against it, cell by cell.

The rules, in short:

* Real numbers -- Python ``bool``/``int``/``float``, ``Fraction``,
  ``Decimal``, NumPy booleans, integers and floats, lists and tuples of them,
  object arrays holding them -- become float64, each value rounded to the
  nearest double (``float()``'s rule: exact for float16, float32 and
  integers up to 2^53), the same as a scalar or inside a list.
* Refused with :class:`NotRealError` (a ``TypeError`` and a ``ValueError``,
  so either ``except`` catches it), naming the argument: ``None``, strings,
  bytes, complex numbers, dates and time spans, ragged lists, anything else.
* Refused with ``ValueError``, naming the argument: an integer beyond the
  double range; a ``longdouble`` value that float64 cannot hold exactly
  (its precision was chosen: round it yourself with ``.astype(float)``); a
  masked array with masked elements (fill or drop them: a result computed
  from the data under the mask would be wrong silently).
* All scalar (0-d) arguments give a Python ``float``; any array argument
  gives a float64 array of the broadcast shape (zero-size included).
* **float32 in, float32 out.**  Where NumPy's promotion of the arguments
  gives float32 (float32 arrays or scalars, alone or with Python numbers,
  which NumPy 2 treats as weak: :func:`promotes_to_float32`), the result is
  float32 (a NumPy float32 scalar when every argument is a scalar), the
  exact root of the float32 values correctly rounded to float32.  A Python
  float beside them is rounded to float32 first, as NumPy rounds it; one
  beyond float32's range is refused, naming the argument.
"""
from __future__ import annotations

import decimal
import math
import numbers
import warnings

import numpy as np

__all__ = ["NotRealError", "CONTRACT", "real_float", "real_array", "real_arrays", "promotes_to_float32",
           "float32_arrays", "broadcast", "check_order", "check_finite", "check_unit"]


class NotRealError(TypeError, ValueError):
    """An argument that is not a real number (nor an array of them)."""


#: What each kind of input gives, at every public entry point (the docs' table).
CONTRACT = {
    "Python float, int, bool": "a float (bool as 0 or 1)",
    "Fraction, Decimal": "a float, the value rounded to the nearest double",
    "NumPy float16, float64 scalar or 0-d array": "a float",
    "NumPy integer or bool scalar": "a float",
    "list, tuple (nested)": "a float64 array, elements as their scalars",
    "NumPy array of bool, integers, float16/64": "a float64 array of the broadcast shape",
    "object array of real numbers (Fraction, Decimal, int)": "a float64 array",
    "zero-size array": "a zero-size float64 array",
    "longdouble that float64 holds exactly": "a float or float64 array",
    "longdouble that float64 cannot hold": "ValueError naming the argument",
    "a number beyond the double range (int, Fraction, Decimal; alone or in a list)": "ValueError naming the argument",
    "masked array without masked elements": "as its data",
    "masked array with masked elements": "ValueError naming the argument",
    "complex (scalar, array, or complex128 with zero imaginary part)": "NotRealError naming the argument",
    "None, str, bytes, object": "NotRealError naming the argument",
    "datetime64, timedelta64": "NotRealError naming the argument",
    "ragged list": "NotRealError naming the argument",
    "arguments that do not broadcast": "ValueError naming the arguments",
    "float32 arrays or scalars, alone or with Python numbers (NumPy's promotion gives float32)":
        "float32: an array, or a NumPy float32 scalar when every argument is a scalar",
    "float32 beside a float64 argument (array, NumPy scalar, or a curve's float64 keys)": "float64, as NumPy promotes",
    "a Python float beyond float32's range beside float32 arguments": "ValueError naming the argument",
}

_REAL_KINDS = "biuf"


def real_float(value):
    """``value`` as a Python float when it is a real scalar that needs no further check, else None
    (the caller takes the array route, which accepts or refuses it under the same rules)."""
    if type(value) is float:
        return value
    if isinstance(value, np.generic):            # timedelta64 is an np.integer: read the kind
        kind = value.dtype.kind
        return float(value) if kind in "biu" or (kind == "f" and value.dtype.itemsize <= 8) else None
    if isinstance(value, (bool, int)):
        try:
            return float(value)
        except OverflowError:       # an int beyond the double range: the array route says so
            return None
    return None


def _too_big(name, value):
    return ValueError(f"{name}: an integer of {value.bit_length()} bits is beyond the double range")


def _not_real(name, value, what=None):
    what = what or type(value).__name__
    return NotRealError(f"{name} must be a real number or an array of real numbers, got {what}")


def _short(v):
    text = repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _element(name, v):
    """One element of an object array as a float (the scalar rules)."""
    if isinstance(v, np.ma.MaskedArray):
        raise _masked(name)
    if isinstance(v, np.generic):                # NumPy scalars by their kind (timedelta64 is an integer)
        if v.dtype.kind not in _REAL_KINDS:
            raise _not_real(name, v, f"an element of dtype {v.dtype}")
        if v.dtype.kind == "f" and v.dtype.itemsize > 8:
            return float(_exact_float64(name, np.asarray(v)))
        return float(v)
    if isinstance(v, (bool, np.bool_)):
        return float(v)
    if isinstance(v, int):
        try:
            return float(v)
        except OverflowError:
            raise _too_big(name, v) from None
    if isinstance(v, decimal.Decimal) and v.is_snan():
        raise ValueError(f"{name}: a signalling NaN ({_short(v)}) is not a number to compute with")
    if isinstance(v, (numbers.Real, decimal.Decimal)):
        try:
            f = float(v)
        except OverflowError:                    # a huge Fraction
            raise ValueError(f"{name}: the value {_short(v)} is beyond the double range") from None
        if math.isinf(f) and _finite(v):         # Decimal('1e400'), sympy's Float('1e400'), ...
            raise ValueError(f"{name}: the value {_short(v)} is beyond the double range")
        return f
    raise _not_real(name, v, f"an element of type {type(v).__name__}")


def _finite(v):
    try:
        return bool(abs(v) < math.inf)
    except Exception:
        return False


def _masked(name):
    return ValueError(f"{name} has masked elements: fill them ({name}.filled(np.nan)) or drop them "
                      f"({name}.compressed()) first")


def _has_masked(value, depth=0):
    """True when a list or tuple holds masked arrays with masked elements (np.asarray would drop the mask)."""
    if isinstance(value, np.ma.MaskedArray):
        return bool(np.ma.is_masked(value)) or value is np.ma.masked
    if isinstance(value, (list, tuple)) and depth < 64:
        return any(_has_masked(v, depth + 1) for v in value)
    return False


def _exact_float64(name, array):
    """A longdouble array as float64, refused when a value would be rounded."""
    with np.errstate(invalid="ignore", over="ignore"):
        out = array.astype(np.float64)
        lost = (out.astype(array.dtype) != array) & ~np.isnan(array)
    if np.any(lost):
        raise ValueError(f"{name}: the {array.dtype} value {array[lost].flat[0]!r} is not a double; "
                         f"round it yourself (e.g. {name}.astype(float)) to accept float64")
    return out


def real_array(name, value):
    """``value`` as a float64 array under the contract (:data:`CONTRACT`), naming ``name`` when refused."""
    if type(value) is float:
        return np.array(value)
    if isinstance(value, int) and not isinstance(value, bool):
        try:
            return np.array(float(value))
        except OverflowError:
            raise _too_big(name, value) from None
    if value is None or isinstance(value, (str, bytes)):
        raise _not_real(name, value)
    if isinstance(value, np.ma.MaskedArray):
        if np.ma.is_masked(value) or value is np.ma.masked:
            raise _masked(name)
        value = value.data
    elif isinstance(value, (list, tuple)) and _has_masked(value):
        raise _masked(name)
    elif not isinstance(value, (np.ndarray, np.generic, list, tuple)) and isinstance(value, numbers.Real):
        return np.array(_element(name, value))   # Fraction, sympy numbers, ...: the scalar rules
    try:
        array = np.asarray(value)
    except Exception:                   # ragged lists and the like
        raise _not_real(name, value, f"a {type(value).__name__} that is not a regular array") from None
    kind = array.dtype.kind
    if kind in _REAL_KINDS:
        if kind == "f" and array.dtype.itemsize > 8:
            return _exact_float64(name, array)
        with np.errstate(invalid="ignore"):         # a signalling NaN widens to a quiet one
            return array.astype(np.float64)
    if kind == "O":
        out = np.empty(array.shape)
        for index, v in np.ndenumerate(array):
            out[index] = _element(name, v)
        return out
    if kind == "c":
        raise _not_real(name, value, f"complex values ({array.dtype})")
    if kind in "mM":
        raise _not_real(name, value, f"{array.dtype} (a date or time span: convert it to a number of "
                                     f"seconds first, e.g. {name} / np.timedelta64(1, 's'))")
    raise _not_real(name, value, f"dtype {array.dtype} ({type(value).__name__})")


def promotes_to_float32(values):
    """Whether NumPy's promotion of ``values`` gives float32 (Python bool, int and float weak, as in NumPy 2).

    Fractions, Decimals and other real numbers count as float64, as before.
    """
    operands = []
    for v in values:
        if isinstance(v, np.ma.MaskedArray):
            v = v.data
        if isinstance(v, (np.ndarray, np.generic)):
            operands.append(v.dtype)
        elif type(v) in (bool, int, float):
            operands.append(v)
        elif isinstance(v, np.dtype):
            operands.append(v)
        elif isinstance(v, (list, tuple)):
            try:
                with warnings.catch_warnings():            # masked elements: real_array refuses them
                    warnings.simplefilter("ignore")
                    operands.append(np.asarray(v).dtype)
            except Exception:
                return False
        else:
            return False
    try:
        return np.result_type(*operands) == np.float32
    except (TypeError, ValueError):
        return False


def float32_arrays(names, values):
    """Like :func:`real_arrays`, each value rounded to float32 (and held exactly as float64)."""
    arrays = real_arrays(names, values)
    out = []
    with np.errstate(all="ignore"):
        for name, a in zip(names, arrays):
            single = a.astype(np.float32)
            lost = np.isinf(single) & np.isfinite(a)
            if np.any(lost):
                raise ValueError(f"{name} = {float(a[lost].flat[0])!r} is beyond float32's range, and the other "
                                 f"arguments are float32: pass float64 arrays to compute in float64")
            out.append(single.astype(np.float64))
    return out


def broadcast(names, arrays, xp=np):
    """``arrays`` broadcast to one shape; ValueError naming the arguments and their shapes otherwise."""
    try:
        return xp.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n} {tuple(np.shape(a))}" for n, a in zip(names, arrays))
        raise ValueError(f"{', '.join(names)} do not broadcast to one shape: {shapes}") from None


def real_arrays(names, values):
    """Float64 arrays of one broadcast shape (read-only views), one per name."""
    return broadcast(names, [real_array(n, v) for n, v in zip(names, values)])


def check_order(nu):
    """``nu`` as an int, the order of a derivative; ValueError naming it unless a non-negative integer."""
    if isinstance(nu, (bool, np.bool_)) or not isinstance(nu, (int, np.integer)) or nu < 0:
        raise ValueError(f"nu must be a non-negative integer (the order of the derivative), got {nu!r}")
    return int(nu)


def check_finite(name, values):
    """ValueError naming ``name`` unless every value is finite (a control point must be a number)."""
    values = np.asarray(values)
    bad = ~np.isfinite(values)
    if np.any(bad):
        raise ValueError(f"{name} must be finite; got {name} = {float(values[bad].flat[0])!r}")


def check_unit(name, values, allow_nan=True):
    """ValueError naming ``name`` unless every value lies in [0, 1] (or is NaN, where allowed)."""
    values = np.asarray(values)
    bad = (values < 0) | (values > 1) | (False if allow_nan else np.isnan(values))
    if np.any(bad):
        raise ValueError(f"{name} must lie in [0, 1]; got {name} = {float(values[bad].flat[0])!r}")
