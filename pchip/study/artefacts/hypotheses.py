"""Artefact ``hypotheses``: Eq. (26) rerun under each portable float64 hypothesis for the paper's counts."""
from __future__ import annotations

from .. import experiments
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "hypotheses"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("hypotheses.json",)


def compute(scale, results_dir, progress=False):
    rows = experiments.hypotheses(SCALES[scale]["hypotheses"], seed=SEED, which="portable", progress=progress)
    return [save(results_dir, NAME, scale, rows)]
