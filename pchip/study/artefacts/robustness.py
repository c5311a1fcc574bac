"""Artefact ``robustness``: Eq. (26)'s counts of eps = |t - t0| above each threshold (portable)."""
from __future__ import annotations

from .. import experiments
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "robustness"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("robustness.json",)


def compute(scale, results_dir, progress=False):
    """The unordered counts at the top level, both distributions under ``by_distribution``, the paper's."""
    n = SCALES[scale]["robustness"]
    rob = {d: experiments.robustness(d, n, seed=SEED, progress=progress) for d in ("unordered", "increasing")}
    data = {**rob["unordered"], "paper": experiments.PAPER_ROBUSTNESS, "by_distribution": rob}
    return [save(results_dir, NAME, scale, data)]
