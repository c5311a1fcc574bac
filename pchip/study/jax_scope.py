"""The study's JAX runs in float64, with JAX's 64-bit mode on for each run only.

The library (:mod:`pchip.jax`) leaves the 64-bit flag to the program and
refuses to run without it; the study is a program, and turns it on around
each of its JAX runs (the timings, the sharded counts) without changing the
setting for whoever imported it.  JAX is imported on the first call, so
importing this module needs no JAX.
"""
from __future__ import annotations

import functools

__all__ = ["in_x64"]


def in_x64(function):
    """Run ``function`` with JAX's 64-bit mode on for its duration only (a scoped
    ``jax.enable_x64``): the study's JAX timings are float64, like the solver."""
    @functools.wraps(function)
    def run(*args, **kwargs):
        import jax
        with jax.enable_x64(True):
            return function(*args, **kwargs)
    return run
