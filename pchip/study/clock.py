"""Wall-clock medians: the one timer of the study's timings (Section III, the solvers in use).

One warm-up call first (compilation, caches), then the median of the
repeats, so that one slow run (a page fault, another process) does not move
the number.
"""
from __future__ import annotations

import time

import numpy as np

__all__ = ["median_seconds"]


def median_seconds(call, repeats):
    """Median wall time of ``call()`` over ``repeats`` runs, after one warm-up run."""
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return float(np.median(times))
