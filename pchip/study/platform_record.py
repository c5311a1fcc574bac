"""What machine a run was made on: written into the machine and timing files.

The CPU model, the instruction-set level NumPy dispatches its SIMD code to,
the C library, and the versions of Python, NumPy, JAX and gmpy2.  These are
what the platform-dependent rows depend on (see :mod:`pchip.study.correctly_rounded`).
"""
from __future__ import annotations

import os
import platform
from importlib import metadata

import numpy as np

__all__ = ["describe"]


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.lower().startswith(("model name", "hardware", "cpu model")):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _numpy_dispatch():
    """The most capable CPU feature group NumPy's dispatched code runs here (e.g. AVX512_SPR)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:                                   # pragma: no cover - older NumPy layout
        return "unknown"
    usable = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    return usable[-1] if usable else "baseline"


def _version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def describe():
    """The platform record (a JSON-ready dict)."""
    libc, libc_version = platform.libc_ver()
    return {
        "cpu": _cpu_model(),
        "machine": platform.machine(),
        "cores": os.cpu_count(),
        "numpy_simd": _numpy_dispatch(),
        "npy_disable_cpu_features": os.environ.get("NPY_DISABLE_CPU_FEATURES") or None,
        "libc": f"{libc} {libc_version}".strip() or None,
        "long_double_bits": int(np.finfo(np.longdouble).nmant) + 1,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "jax": _version("jax"),
        "gmpy2": _version("gmpy2"),
    }
