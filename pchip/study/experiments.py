"""The experiments of Section III, one function each, seeds fixed.

* :func:`root_selection` -- which of Poly3's roots answers (Section III, last
  paragraph).
* :func:`robustness` -- Eq. (26): eps = |t - t0| counted above thresholds.
* :func:`error_split` -- beyond the paper: eps split into the forward
  rounding of y and the solver's own error, against the exact inverse.

Timing lives in :mod:`pchip.study.timing` (it needs JAX).  Each function returns
plain dicts of numbers (JSON-ready); percentages are 0-100.

Two choices make every number depend on the seed and the sample size alone:

* **Inputs** are drawn in blocks of :data:`BLOCK` cases, block b from its own
  generator (child b of ``SeedSequence(seed)``), whatever the chunk size
  the work is done in (:data:`CHUNK`, for memory).
* **The paper's analytic method** evaluates pow, atan2, cos and sin with
  ``libm="correctly-rounded"`` (the default, :mod:`pchip.study.correctly_rounded`),
  the same bits on every machine; ``libm="platform"`` uses NumPy's own
  functions, which depend on the CPU (the machine rows of ``reproduce``).
  float32 and long double arithmetic always use the platform's.
"""
from __future__ import annotations

import numpy as np

import math

from .. import paper
from ..backend import NUMPY
from . import correctly_rounded
from .sampling import SAMPLERS

__all__ = ["CHUNK", "BLOCK", "LIBMS", "draw", "THRESHOLDS", "PAPER_ROBUSTNESS", "PAPER_ROOT_SELECTION", "PAPER", "DTYPES", "HYPOTHESES",
           "SPLIT_METHODS", "QUANTILES", "root_selection", "robustness", "portable", "hypotheses", "ulp_condition",
           "error_split"]

#: Cases per chunk of work in the large runs (bounded memory; the results do
#: not depend on it).
CHUNK = 1_000_000

#: Cases per block of drawn inputs (each block has its own generator).
BLOCK = 1 << 16

#: The backends of the paper's kernels, by ``libm`` choice.
LIBMS = {"correctly-rounded": correctly_rounded.BACKEND, "platform": NUMPY}


def draw(distribution, samples, seed, inputs="uniform"):
    """Chunks (x, t0) of the ``samples`` cases of ``seed``: at most about
    :data:`CHUNK` cases each, drawn block by block (see the module docstring)."""
    blocks = math.ceil(samples / BLOCK)
    children = np.random.SeedSequence(seed).spawn(blocks)
    per_chunk = max(1, CHUNK // BLOCK)
    for first in range(0, blocks, per_chunk):
        parts = []
        for b in range(first, min(first + per_chunk, blocks)):
            n = min(BLOCK, samples - b * BLOCK)
            parts.append(SAMPLERS[inputs](distribution, n, np.random.default_rng(children[b])))
        yield np.concatenate([x for x, _ in parts], axis=1), np.concatenate([t for _, t in parts])


def _chunk_count(samples):
    return math.ceil(math.ceil(samples / BLOCK) / max(1, CHUNK // BLOCK))


def _backend(libm, dtype="float64"):
    if libm not in LIBMS:
        raise ValueError(f"libm must be one of {sorted(LIBMS)}, got {libm!r}")
    if libm == "correctly-rounded" and dtype != "float64":
        raise ValueError(f"libm='correctly-rounded' is for float64 only, got dtype {dtype!r}")
    return LIBMS[libm]


def _progress(iterable, total, desc, progress):
    if not progress:
        return iterable
    from tqdm.auto import tqdm
    return tqdm(iterable, total=total, desc=desc, unit="chunk", leave=False)


def root_selection(distribution, samples, seed=0, libm="correctly-rounded", progress=False):
    """Poly3's branch on Eq. (26): y = PCHIP(x, t0), then Poly3 on its cubic.

    Returns t1, t2, t3 as percentages of the cases that Poly3 itself solved
    (the paper's "where one of the three roots had a feasible solution, i.e.
    Poly2 was not called"), and poly2 and none as percentages of all samples.
    """
    be = _backend(libm)
    counts = dict.fromkeys((paper.ROOT_T1, paper.ROOT_T2, paper.ROOT_T3,
                            paper.ROOT_POLY2, paper.ROOT_NONE), 0)
    chunks = draw(distribution, samples, seed)
    for x, t0 in _progress(chunks, _chunk_count(samples), f"roots/{distribution}", progress):
        with np.errstate(all="ignore"):
            y = paper.pchip.kernel(NUMPY, *x, t0)
            _, code = paper.poly3.kernel(be, *paper.cubic_coefficients.kernel(NUMPY, *x, y), return_root=True)
        values, k = np.unique(code, return_counts=True)
        for v, c in zip(values, k):
            counts[int(v)] += int(c)
    solved = counts[1] + counts[2] + counts[3]
    pair = counts[1] + counts[2]
    return {
        "samples": int(samples),
        "libm": libm,
        "t1": 100.0 * counts[1] / solved,
        "t2": 100.0 * counts[2] / solved,
        "t3": 100.0 * counts[3] / solved,
        "poly2": 100.0 * counts[0] / samples,
        "none": 100.0 * counts[-1] / samples,
        # The paper's t1 and t2 sum to exactly 100 while t3 is "also selected":
        # t1 and t2 as shares of the cases answered by t1 or t2.
        "t1_of_t1_t2": 100.0 * counts[1] / pair,
        "t2_of_t1_t2": 100.0 * counts[2] / pair,
        "counts": {"t1": counts[1], "t2": counts[2], "t3": counts[3], "poly2": counts[0], "none": counts[-1]},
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

#: Every number the paper reports that the study compares with, in one table.
PAPER = {
    "root_selection": PAPER_ROOT_SELECTION,
    "robustness": PAPER_ROBUSTNESS,
    "robustness_samples": 1_000_000,
    "analytic_over_newton": 2.0,       # Section III: Newton about twice as fast
    "fig4_base": 3.146,                # Fig. 4: the largest base without a singularity
}

DTYPES = {"float64": np.float64, "longdouble": np.longdouble, "float32": np.float32}


def _newton_residual_stop(x, y, delta=1e-9, max_iter=paper.NEWTON_MAX_ITER):
    """Hypothesis: Newton stopped when |f(t_n)| < delta instead of |t_{n+1} - t_n| < delta."""
    m1, m2 = paper.tangents.kernel(NUMPY, *x)
    t = np.full_like(y, 0.5)
    active = np.ones(np.shape(y), dtype=bool)
    for _ in range(max_iter):
        f = paper.hermite(x[1], x[2], m1, m2, t) - y
        active &= ~(np.abs(f) < delta)
        if not active.any():
            break
        t_new, flat = paper.newton_step.kernel(NUMPY, x[1], x[2], m1, m2, y, t)
        t = np.where(active, t_new, t)
        active &= ~flat
    return np.clip(t, 0.0, 1.0)


def _methods(dtype, libm="correctly-rounded"):
    from ..solver import inverse
    be = _backend(libm, dtype)
    methods = {
        "analytic": lambda x, y: paper.inv_pchip_poly3.kernel(be, *x, y),
        "newton": lambda x, y: paper.inv_pchip_newton.kernel(NUMPY, *x, y, delta=1e-9),
        "newton_delta_1e-8": lambda x, y: paper.inv_pchip_newton.kernel(NUMPY, *x, y, delta=1e-8),
        "newton_delta_1e-10": lambda x, y: paper.inv_pchip_newton.kernel(NUMPY, *x, y, delta=1e-10),
    }
    if dtype == "float64":
        methods["fast"] = lambda x, y: inverse(*x, y, method="fast")
        methods["accurate"] = lambda x, y: inverse(*x, y, method="accurate")
    return methods


def robustness(distribution, samples, seed=0, inputs="uniform", dtype="float64",
               methods=None, newton_residual=False, libm=None, progress=False):
    """Eq. (26): counts of eps = |t - t0| above each threshold, per method.

    ``inputs`` picks the sampler (:data:`pchip.study.sampling.SAMPLERS`: NumPy
    uniforms, or 15-bit rand()/RAND_MAX); ``dtype`` the arithmetic of both
    the forward PCHIP and the paper's solvers ("longdouble" is x87 80-bit on
    x86-64 Linux); ``libm`` the analytic method's functions (default:
    correctly rounded for float64, the platform's otherwise).  Cases with
    x1 == x2 (t = 0.5 by design, which the paper excludes) are counted apart
    as ``flat_segments``.
    """
    if libm is None:
        libm = "correctly-rounded" if dtype == "float64" else "platform"
    table = _methods(dtype, libm)
    if newton_residual:
        table["newton_residual_stop"] = _newton_residual_stop
    chosen = list(table) if methods is None else list(methods)
    counts = {m: dict.fromkeys(THRESHOLDS, 0) for m in chosen}
    limits = np.array([float(s) for s in THRESHOLDS])
    flat = 0
    # Where Newton's tail lives: eps > 1e-9 cases with t0 exactly 0 or 1, and of
    # those, how many have a flat tangent at that end (a double root there).
    tail = {"cases": 0, "t0_at_end": 0, "flat_tangent_at_t0": 0}
    chunks = draw(distribution, samples, seed, inputs)
    with np.errstate(all="ignore"):
        for x, t0 in _progress(chunks, _chunk_count(samples), f"robustness/{distribution}", progress):
            x, t0 = x.astype(DTYPES[dtype]), t0.astype(DTYPES[dtype])
            keep = x[1] != x[2]
            flat += int((~keep).sum())
            y = paper.pchip.kernel(NUMPY, *x, t0)
            for m in chosen:
                eps_all = np.abs(table[m](x, y) - t0).astype(np.float64)
                eps = eps_all[keep]
                above = (eps[:, None] > limits[None, :]).sum(axis=0)
                for key, c in zip(THRESHOLDS, above):
                    counts[m][key] += int(c)
                if m == "newton":
                    bad = keep & (eps_all > 1e-9)
                    m1, m2 = paper.tangents.kernel(NUMPY, *x)
                    at0, at1 = bad & (t0 == 0), bad & (t0 == 1)
                    tail["cases"] += int(bad.sum())
                    tail["t0_at_end"] += int(at0.sum() + at1.sum())
                    tail["flat_tangent_at_t0"] += int((at0 & (m1 == 0)).sum() + (at1 & (m2 == 0)).sum())
    out = {"samples": int(samples), "distribution": distribution, "inputs": inputs,
           "dtype": dtype, "libm": libm, "flat_segments": flat, **counts}
    if "newton" in chosen:
        out["newton_tail"] = tail
    return out


#: The hypotheses for the robustness discrepancies (see results/REPORT.md).
HYPOTHESES = (
    ("as published: float64, NumPy uniforms", dict(inputs="uniform", dtype="float64")),
    ("x87 80-bit intermediates (longdouble)", dict(inputs="uniform", dtype="longdouble")),
    ("float32 arithmetic", dict(inputs="uniform", dtype="float32")),
    ("15-bit rand()/RAND_MAX inputs", dict(inputs="rand15", dtype="float64")),
    ("15-bit rand()/(RAND_MAX+1) inputs", dict(inputs="rand15_open", dtype="float64")),
    ("15-bit rand()/RAND_MAX and x87 80-bit", dict(inputs="rand15", dtype="longdouble")),
)


def portable(hypothesis):
    """True for a row of :data:`HYPOTHESES` whose numbers are the same on every
    machine: float64 (its analytic method correctly rounded).  float32 and
    long double rows measure the platform (NumPy's float32 functions, the x87
    unit and its library), so ``reproduce`` writes them to the machine file."""
    return dict(hypothesis[1]).get("dtype", "float64") == "float64"


def hypotheses(samples, seed=0, distribution="unordered", which="portable", progress=False):
    """Robustness counts of the paper's two methods under each hypothesis
    (``which``: "portable", "machine" or "all" rows, see :func:`portable`)."""
    if which not in ("portable", "machine", "all"):
        raise ValueError(f"which must be 'portable', 'machine' or 'all', got {which!r}")
    rows = []
    for label, kwargs in HYPOTHESES:
        if which != "all" and portable((label, kwargs)) != (which == "portable"):
            continue
        r = robustness(distribution, samples, seed=seed, newton_residual=True,
                       methods=("analytic", "newton", "newton_delta_1e-8", "newton_residual_stop"),
                       progress=progress, **kwargs)
        rows.append({"hypothesis": label, "samples": int(samples), **kwargs, "libm": r["libm"],
                     **{k: r[k] for k in ("flat_segments", "analytic", "newton", "newton_delta_1e-8",
                                          "newton_residual_stop", "newton_tail")}})
    return rows


# --- Beyond the paper: split eps into forward rounding and solver error --------

SPLIT_METHODS = ("analytic", "newton", "fast", "accurate")
QUANTILES = (50, 90, 99, 99.9)


def _summary(values, in_ulps=True):
    """Quantiles and max of ``values``; for errors in ulps of t* (exact, not
    rounded to integers: :func:`pchip.study.ground_truth.ulp_error`) also
    ``within_1_ulp`` (% with error <= 1) and ``correctly_rounded`` (% with
    error <= 0.5 ulp, i.e. t is a double nearest t*)."""
    values = np.asarray(values, dtype=float)
    out = {f"q{q:g}": float(np.percentile(values, q)) for q in QUANTILES}
    out["max"] = float(values.max())
    if in_ulps:
        out["within_1_ulp"] = 100.0 * float(np.mean(values <= 1.0))
        out["correctly_rounded"] = 100.0 * float(np.mean(values <= 0.5))
    return out


def ulp_condition(x, t_exact):
    """How many ulps of t one ulp of y moves the root: spacing(y) / (P'(t) spacing(t))."""
    from ..hermite import hermite_derivative
    m1, m2 = paper.tangents.kernel(NUMPY, *x)
    y = paper.hermite(x[1], x[2], m1, m2, t_exact)
    slope = np.abs(hermite_derivative(x[1], x[2], m1, m2, t_exact))
    with np.errstate(all="ignore"):
        return np.spacing(np.abs(y)) / (slope * np.spacing(np.maximum(t_exact, 2.0 ** -1022)))


def error_split(distribution, samples, seed=0, libm="correctly-rounded", progress=False):
    """eps = |t - t0| split into |t* - t0| (forward rounding of y) and |t - t*|
    (each solver's own error, in ulps of t*), t* the exact inverse of the double y.

    Also locates the worst 1% of each method's cases: the share with a flat
    end tangent (m1 = 0 or m2 = 0), a near-quadratic cubic (|A| < 1e-3 |x2 - x1|),
    or t* within 0.01 of an end.  Returns the summaries and the raw arrays
    (for the study's figures) under ``"arrays"``.
    """
    from . import ground_truth
    chunks = list(draw(distribution, samples, seed))
    x, t0 = np.concatenate([c[0] for c in chunks], axis=1), np.concatenate([c[1] for c in chunks])
    y = paper.pchip(*x, t0)
    table = _methods("float64", libm)
    iterator = range(samples)
    if progress:
        from tqdm.auto import tqdm
        iterator = tqdm(iterator, desc=f"mpmath/{distribution}", leave=False)
    exact = np.empty(samples, dtype=object)
    for i in iterator:
        exact[i] = ground_truth.inverse_exact(x[0, i], x[1, i], x[2, i], x[3, i], y[i])
    t_exact = np.array([float(v) for v in exact])
    forward = np.array([float(abs(v - ground_truth.as_mpf(a))) for v, a in zip(exact, t0)])
    m1, m2 = paper.tangents.kernel(NUMPY, *x)
    A = paper.cubic_coefficients.kernel(NUMPY, *x, y)[0]
    flat_end = (m1 == 0) | (m2 == 0)
    near_quadratic = np.abs(A) < 1e-3 * np.abs(x[2] - x[1])
    near_end = (t_exact < 0.01) | (t_exact > 0.99)
    result = {"samples": int(samples), "distribution": distribution,
              "forward_abs": _summary(forward, in_ulps=False), "methods": {}, "arrays": {
                  "t_exact": t_exact, "condition": ulp_condition(x, t_exact)}}
    n_worst = max(1, samples // 100)
    for m in SPLIT_METHODS:
        with np.errstate(all="ignore"):
            t = table[m](x, y)
        ulps = ground_truth.ulp_errors(t, exact)
        # The top 1% by error (ties broken by index, so the count is exact).
        worst = np.zeros(samples, dtype=bool)
        worst[np.argsort(-ulps, kind="stable")[:n_worst]] = True
        result["methods"][m] = {
            "ulps": _summary(ulps),
            "eps_abs": _summary(np.abs(t - t0), in_ulps=False),
            "worst_1pct": {
                "cases": int(worst.sum()),
                "flat_end_tangent": 100.0 * float(flat_end[worst].mean()),
                "near_quadratic": 100.0 * float(near_quadratic[worst].mean()),
                "t_near_end": 100.0 * float(near_end[worst].mean()),
            },
        }
        result["arrays"][m] = ulps
    result["population"] = {"flat_end_tangent": 100.0 * float(flat_end.mean()),
                            "near_quadratic": 100.0 * float(near_quadratic.mean()),
                            "t_near_end": 100.0 * float(near_end.mean())}
    return result
