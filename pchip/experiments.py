"""The experiments of Section III, one function each, seeds fixed.

* :func:`root_selection` -- which of Poly3's roots answers (Section III, last
  paragraph).
* :func:`robustness` -- Eq. (26): eps = |t - t0| counted above thresholds.
* :func:`error_split` -- beyond the paper: eps split into the forward
  rounding of y and the solver's own error, against the exact inverse.

Timing lives in :mod:`pchip.timing` (it needs JAX).  Each function returns
plain dicts of numbers (JSON-ready); percentages are 0-100.
"""
from __future__ import annotations

import numpy as np

from . import paper
from .sampling import sample

#: Chunk size for the large runs (bounded memory; results do not depend on
#: the machine, only on the seed and this constant).
CHUNK = 1_000_000


def _chunks(n):
    sizes = [CHUNK] * (n // CHUNK)
    if n % CHUNK:
        sizes.append(n % CHUNK)
    return sizes


def _progress(iterable, total, desc, progress):
    if not progress:
        return iterable
    from tqdm.auto import tqdm
    return tqdm(iterable, total=total, desc=desc, unit="chunk", leave=False)


def root_selection(distribution, samples, seed=0, progress=False):
    """Poly3's branch on Eq. (26): y = PCHIP(x, t0), then Poly3 on its cubic.

    Returns t1, t2, t3 as percentages of the cases that Poly3 itself solved
    (the paper's "where one of the three roots had a feasible solution, i.e.
    Poly2 was not called"), and poly2 and none as percentages of all samples.
    """
    rng = np.random.default_rng(seed)
    counts = dict.fromkeys((paper.ROOT_T1, paper.ROOT_T2, paper.ROOT_T3,
                            paper.ROOT_POLY2, paper.ROOT_NONE), 0)
    sizes = _chunks(samples)
    for n in _progress(sizes, len(sizes), f"roots/{distribution}", progress):
        x, t0 = sample(distribution, n, rng)
        y = paper.pchip(*x, t0)
        _, code = paper.poly3(*paper.cubic_coefficients(*x, y), return_root=True)
        values, k = np.unique(code, return_counts=True)
        for v, c in zip(values, k):
            counts[int(v)] += int(c)
    solved = counts[1] + counts[2] + counts[3]
    return {
        "samples": int(samples),
        "t1": 100.0 * counts[1] / solved,
        "t2": 100.0 * counts[2] / solved,
        "t3": 100.0 * counts[3] / solved,
        "poly2": 100.0 * counts[0] / samples,
        "none": 100.0 * counts[-1] / samples,
    }
