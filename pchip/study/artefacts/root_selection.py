"""Artefact ``root_selection``: which of Poly3's roots answers (Section III, last paragraph).

Portable: Poly3's transcendental functions are correctly rounded.
"""
from __future__ import annotations

from .. import experiments
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "root_selection"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("root_selection.json",)


def compute(scale, results_dir, progress=False):
    """{distribution: shares} for unordered, increasing and sorted keys, and the paper's."""
    n = SCALES[scale]["roots"]
    roots = {d: experiments.root_selection(d, n, seed=SEED, progress=progress)
             for d in ("unordered", "increasing", "sorted")}
    roots["paper"] = experiments.PAPER_ROOT_SELECTION
    return [save(results_dir, NAME, scale, roots)]
