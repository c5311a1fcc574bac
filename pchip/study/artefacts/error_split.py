"""Artefact ``error_split``: eps split into forward rounding and each solver's error (portable).

The summaries go to ``error_split.json``; the per-case errors and condition
numbers behind the study's two figures to ``error_split.npz``, so the figures
render without rerunning mpmath.
"""
from __future__ import annotations

from .. import experiments
from ..scales import SCALES, SEED
from ._store import load, load_arrays, save, save_arrays

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "DISTRIBUTIONS", "compute", "splits"]

NAME = "error_split"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("error_split.json", "error_split.npz")
DISTRIBUTIONS = ("unordered", "increasing")


def compute(scale, results_dir, progress=False):
    n = SCALES[scale]["split"]
    splits = {d: experiments.error_split(d, n, seed=SEED, progress=progress) for d in DISTRIBUTIONS}
    summaries = {d: {k: v for k, v in s.items() if k != "arrays"} for d, s in splits.items()}
    arrays = {f"{d}.{key}": values for d, s in splits.items() for key, values in s["arrays"].items()}
    return [save(results_dir, NAME, scale, summaries), save_arrays(results_dir, NAME, arrays)]


def splits(results_dir):
    """The stored splits as :func:`pchip.study.experiments.error_split` returns them (with ``"arrays"``)."""
    summaries = load(results_dir, NAME)["data"]
    arrays = load_arrays(results_dir, NAME)
    return {d: {**s, "arrays": {key.split(".", 1)[1]: v for key, v in arrays.items() if key.startswith(d + ".")}}
            for d, s in summaries.items()}
