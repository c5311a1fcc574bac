"""The calling convention shared by every numerical function of the package.

Functions take Python floats (and return a float) or NumPy arrays that
broadcast against each other (and return an array).  Both routes run the same
vectorised code, so a scalar call and the matching element of an array call
give the same bits.
"""
from __future__ import annotations

import functools

import numpy as np


def float_or_array(func):
    """Broadcast the positional arguments to float64 arrays; unwrap 0-d results.

    The wrapped function receives float64 arrays of one common shape.  When
    every argument was 0-d (a Python or NumPy scalar) each returned array is
    turned back into a Python ``float`` (or ``int`` for integer results).
    """

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        arrays = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in args])
        scalar = all(a.ndim == 0 for a in arrays)
        if scalar:
            # NumPy scalars take other code paths than arrays (np.float64.__pow__
            # is the C library's pow, arrays use NumPy's loops): compute on
            # one-element arrays so that both routes give the same bits.
            arrays = [a.reshape(1) for a in arrays]
        with np.errstate(all="ignore"):
            out = func(*arrays, **kwargs)
        if not scalar:
            return out
        if isinstance(out, tuple):
            return tuple(_to_python(o) for o in out)
        return _to_python(out)

    return wrapper


def _to_python(value):
    value = np.asarray(value).reshape(())
    if np.issubdtype(value.dtype, np.integer):
        return int(value)
    return float(value)
