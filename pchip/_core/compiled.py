"""The certified kernel compiled with numba, for NumPy arrays and Python floats.

Interpreted NumPy runs each of the solver's many array operations as its own
pass over memory, and a Python-float call pays NumPy's (or the
interpreter's) overhead on every operation.  Here the *same functions*
(:mod:`pchip._core.candidates`, :mod:`pchip._core.certificate`,
:mod:`pchip._core.inversions`, :mod:`pchip.doubledouble`,
:mod:`pchip.piecewise`) are compiled by numba, element by element, with a
backend whose primitives are scalar: ``where`` is a conditional expression
(both branches still evaluated, as in an array), ``some`` and ``every`` are
the element's own flags, so the rare branches (the tiny-target root, the
extra certified steps) run only for the elements that need them.  Every
operation is the IEEE operation of the NumPy backend, in the same order,
without fused multiply-adds or reassociation (numba's default, no
fast-math), so the compiled kernel gives the interpreted one's bits
(``tests/test_compiled.py``).

* NumPy arrays are broadcast, flattened and run through one compiled loop
  over the elements (loading a compiled ``numba.vectorize`` ufunc from the
  cache costs about 0.7 s a process, a loop 10 ms); Python floats go
  through the compiled scalar function (no array is made).
* The undecided elements (encoded -1 - t) are settled by :mod:`pchip.exact`
  afterwards, as on every backend.
* **First use.**  ``import pchip`` does not import numba.  The first call of a
  kernel in a process imports numba and loads the machine code from the
  on-disk cache; the first call on a machine compiles it (tens of seconds
  for all the kernels together, README "Speed").  The cache is a folder named
  by a hash of the compiled sources and numba's version, under
  ``$PCHIP_CACHE_DIR`` or ``$XDG_CACHE_HOME/pchip`` (``~/.cache/pchip``), so
  a changed source can never load stale code.
* Without numba (``PCHIP_NO_NUMBA=1``, or a platform without its wheels),
  :data:`AVAILABLE` is False and the front ends run the interpreted
  backends of :mod:`pchip.backend`: the same bits, slower.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import threading
from pathlib import Path
from typing import Callable, NamedTuple

import numpy as np

from .. import exact
from . import inversions

__all__ = ["AVAILABLE", "Problem", "PCHIP", "HERMITE", "BEZIER", "kernels", "cache_folder"]


class Problem(NamedTuple):
    """One inversion of the package: its encoded solver (any backend), its exact
    fallback, and the names of its compiled kernels."""

    name: str
    encoded: Callable
    fix_name: str

    @property
    def fix(self):
        """The exact fallback, :mod:`pchip.exact`'s vectorised root (looked up on each use)."""
        return getattr(exact, self.fix_name)

    def scalar(self, compiled_kernels):
        """The compiled scalar kernel ``(*args, accurate) -> encoded``."""
        return getattr(compiled_kernels, self.name + "_scalar")

    def array(self, compiled_kernels):
        """The compiled loop ``(*flat_arrays, accurate, out)`` over 1-d float64 arrays."""
        return getattr(compiled_kernels, f"{self.name}_array")

    def run(self, arrays, accurate):
        """The encoded results over float64 arrays that broadcast (compiled)."""
        arrays = np.broadcast_arrays(*arrays)
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(a, dtype=np.float64).reshape(-1) for a in arrays]
        out = np.empty(flat[0].shape)
        self.array(kernels())(*flat, accurate, out)
        return out.reshape(shape)


PCHIP = Problem("pchip", inversions.pchip_encoded, "pchip_roots")
HERMITE = Problem("hermite", inversions.hermite_encoded, "hermite_roots")
BEZIER = Problem("bezier", inversions.bezier_encoded, "bezier_roots")


def _numba_importable():
    if os.environ.get("PCHIP_NO_NUMBA"):
        return False
    return importlib.util.find_spec("numba") is not None


#: Whether the compiled kernels can be used (numba installed, not disabled).
AVAILABLE = _numba_importable()

_LOCK = threading.Lock()
_KERNELS = None

# The entry points, compiled in a module of their own whose file lives in the
# cache folder: numba's on-disk cache checks only the defining file's time
# stamp, and this file's folder name is the hash of every compiled source.
_ENTRY_SOURCE = '''
import math
import numba
import numpy as np
from pchip._core.compiled_backend import SCALAR_NB as NB
from pchip._core.inversions import bezier_encoded, hermite_encoded, pchip_encoded
from pchip.piecewise import clamp_to_range, segment_of, curve_parameter, InverseTables

_JIT = dict(error_model="numpy", cache=True)


@numba.njit(**_JIT)
def pchip_scalar(x0, x1, x2, x3, y, accurate):
    return pchip_encoded(NB, x0, x1, x2, x3, y, accurate)


@numba.njit(**_JIT)
def hermite_scalar(x1, x2, m1, m2, y, accurate):
    return hermite_encoded(NB, x1, x2, m1, m2, y, accurate)


@numba.njit(**_JIT)
def bezier_scalar(p1x, p2x, x, accurate):
    return bezier_encoded(NB, p1x, p2x, x, accurate)


@numba.njit(**_JIT)
def pchip_array(x0, x1, x2, x3, y, accurate, out):
    for i in range(out.shape[0]):
        out[i] = pchip_encoded(NB, x0[i], x1[i], x2[i], x3[i], y[i], accurate)


@numba.njit(**_JIT)
def hermite_array(x1, x2, m1, m2, y, accurate, out):
    for i in range(out.shape[0]):
        out[i] = hermite_encoded(NB, x1[i], x2[i], m1[i], m2[i], y[i], accurate)


@numba.njit(**_JIT)
def bezier_array(p1x, p2x, x, accurate, out):
    for i in range(out.shape[0]):
        out[i] = bezier_encoded(NB, p1x[i], p2x[i], x[i], accurate)


@numba.njit(**_JIT)
def curve_locate(keys, search, m_left, m_right, knots, steps, y, accurate, log, decreasing, uniform,
                 k_out, t_out, w_out, u_out):
    """Per element: segment search, Hermite inversion (encoded), clamping, and u
    (NaN where t is undecided); flat float64 arrays."""
    tables = InverseTables(keys, search, m_left, m_right, knots, steps)
    for i in range(y.shape[0]):
        k, w, target = segment_of(NB, tables, y[i], log, decreasing)
        t = hermite_encoded(NB, keys[k], keys[k + 1], m_left[k], m_right[k], w, accurate)
        k, t = clamp_to_range(NB, tables, k, t, w, target)
        k_out[i], t_out[i], w_out[i] = k, t, w
        u_out[i] = curve_parameter(NB, tables, k, t, uniform) if not t < 0.0 else math.nan
'''


def _sources_digest():
    import numba
    from .. import doubledouble, piecewise
    from . import candidates, certificate, compiled_backend, inversions
    h = hashlib.sha256()
    h.update(numba.__version__.encode())
    h.update(sys.version.encode())
    h.update(_ENTRY_SOURCE.encode())
    for module in (doubledouble, piecewise, candidates, certificate, inversions, compiled_backend):
        h.update(Path(module.__file__).read_bytes())
    return h.hexdigest()[:20]


def cache_folder():
    """The folder of the compiled kernels' cache (see the module docstring)."""
    root = os.environ.get("PCHIP_CACHE_DIR")
    if not root:
        root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "pchip"
    return Path(root) / f"kernels-{_sources_digest()}"


def _writable_folder():
    folder = cache_folder()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".probe-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
        return folder
    except OSError:          # a read-only home: a per-process folder (compiles each time)
        return Path(tempfile.mkdtemp(prefix="pchip-kernels-"))


def _load():
    from . import compiled_backend
    compiled_backend.register()
    folder = _writable_folder()
    path = folder / "pchip_kernels.py"
    if not path.exists() or path.read_text() != _ENTRY_SOURCE:
        staging = folder / f".pchip_kernels.{os.getpid()}.tmp"
        staging.write_text(_ENTRY_SOURCE)
        os.replace(staging, path)
    name = f"pchip_kernels_{folder.name.replace('-', '_')}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module          # numba's cache finds the functions' globals by module name
    spec.loader.exec_module(module)
    return module


def kernels():
    """The compiled kernels' module (imported, and compiled or loaded, on first use)."""
    global _KERNELS
    if _KERNELS is None:
        with _LOCK:
            if _KERNELS is None:
                _KERNELS = _load()
    return _KERNELS

