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


# --- Eq. (26): robustness -----------------------------------------------------

#: The thresholds of Section III (eps = |t - t0| above each).
THRESHOLDS = ("1e-16", "1e-15", "1e-14", "1e-9", "1e-8", "1e-7")

#: The paper's counts out of 1e6 (Section III).  ``None`` where not reported.
PAPER_ROBUSTNESS = {
    "analytic": {"1e-16": 10, "1e-15": 2, "1e-14": 0},
    "newton": {"1e-9": 17, "1e-8": 2, "1e-7": 0},
    "newton_delta_1e-8": {"1e-9": 23},
}
PAPER_ROOT_SELECTION = {
    "unordered": {"t1": 4.0, "t2": 96.0, "t3": 0.1},
    "increasing": {"t1": 44.0, "t2": 56.0, "t3": 0.4},
}

DTYPES = {"float64": np.float64, "longdouble": np.longdouble, "float32": np.float32}


def _forward(x, t0):
    m1, m2 = paper.tangents(*x)
    return paper.hermite(x[1], x[2], m1, m2, t0)


def _analytic(x, y):
    t, _ = paper._poly3(*paper._cubic_coefficients(*x, y))
    return np.clip(t, 0.0, 1.0)


def _newton_residual_stop(x, y, delta=1e-9, max_iter=paper.NEWTON_MAX_ITER):
    """Hypothesis: Newton stopped when |f(t_n)| < delta instead of |t_{n+1} - t_n| < delta."""
    m1, m2 = paper.tangents(*x)
    t = np.full_like(y, 0.5)
    active = np.ones(np.shape(y), dtype=bool)
    for _ in range(max_iter):
        f = paper.hermite(x[1], x[2], m1, m2, t) - y
        active &= ~(np.abs(f) < delta)
        if not active.any():
            break
        t_new, flat = paper.newton_step(x[1], x[2], m1, m2, y, t)
        t = np.where(active, t_new, t)
        active &= ~flat
    return np.clip(t, 0.0, 1.0)


def _methods(dtype):
    from .inverse import inverse
    methods = {
        "analytic": _analytic,
        "newton": lambda x, y: paper._inv_pchip_newton(*x, y, delta=1e-9),
        "newton_delta_1e-8": lambda x, y: paper._inv_pchip_newton(*x, y, delta=1e-8),
        "newton_delta_1e-10": lambda x, y: paper._inv_pchip_newton(*x, y, delta=1e-10),
    }
    if dtype == "float64":
        methods["fast"] = lambda x, y: inverse(*x, y, method="fast")
        methods["accurate"] = lambda x, y: inverse(*x, y, method="accurate")
    return methods


def robustness(distribution, samples, seed=0, inputs="uniform", dtype="float64",
               methods=None, newton_residual=False, progress=False):
    """Eq. (26): counts of eps = |t - t0| above each threshold, per method.

    ``inputs`` picks the sampler (:data:`pchip.sampling.SAMPLERS`: NumPy
    uniforms, or 15-bit rand()/RAND_MAX); ``dtype`` the arithmetic of both
    the forward PCHIP and the paper's solvers ("longdouble" is x87 80-bit on
    x86-64 Linux).  Cases with x1 == x2 (t = 0.5 by design, which the paper
    excludes) are counted apart as ``flat_segments``.
    """
    from .sampling import SAMPLERS
    rng = np.random.default_rng(seed)
    table = _methods(dtype)
    if newton_residual:
        table["newton_residual_stop"] = _newton_residual_stop
    chosen = list(table) if methods is None else list(methods)
    counts = {m: dict.fromkeys(THRESHOLDS, 0) for m in chosen}
    limits = np.array([float(s) for s in THRESHOLDS])
    flat = 0
    sizes = _chunks(samples)
    with np.errstate(all="ignore"):
        for n in _progress(sizes, len(sizes), f"robustness/{distribution}", progress):
            x, t0 = SAMPLERS[inputs](distribution, n, rng)
            x, t0 = x.astype(DTYPES[dtype]), t0.astype(DTYPES[dtype])
            keep = x[1] != x[2]
            flat += int((~keep).sum())
            y = _forward(x, t0)
            for m in chosen:
                eps = np.abs(table[m](x, y) - t0)[keep].astype(np.float64)
                above = (eps[:, None] > limits[None, :]).sum(axis=0)
                for key, c in zip(THRESHOLDS, above):
                    counts[m][key] += int(c)
    return {"samples": int(samples), "distribution": distribution, "inputs": inputs,
            "dtype": dtype, "flat_segments": flat, **counts}


#: The hypotheses for the robustness discrepancies (see results/REPORT.md).
HYPOTHESES = (
    ("as published: float64, NumPy uniforms", dict(inputs="uniform", dtype="float64")),
    ("x87 80-bit intermediates (longdouble)", dict(inputs="uniform", dtype="longdouble")),
    ("float32 arithmetic", dict(inputs="uniform", dtype="float32")),
    ("15-bit rand()/RAND_MAX inputs", dict(inputs="rand15", dtype="float64")),
    ("15-bit rand()/(RAND_MAX+1) inputs", dict(inputs="rand15_open", dtype="float64")),
    ("15-bit rand()/RAND_MAX and x87 80-bit", dict(inputs="rand15", dtype="longdouble")),
)


def hypotheses(samples, seed=0, distribution="unordered", progress=False):
    """Robustness counts of the paper's two methods under each hypothesis."""
    rows = []
    for label, kwargs in HYPOTHESES:
        r = robustness(distribution, samples, seed=seed, newton_residual=True,
                       methods=("analytic", "newton", "newton_delta_1e-8", "newton_residual_stop"),
                       progress=progress, **kwargs)
        rows.append({"hypothesis": label, **kwargs, **{k: r[k] for k in (
            "flat_segments", "analytic", "newton", "newton_delta_1e-8", "newton_residual_stop")}})
    return rows
