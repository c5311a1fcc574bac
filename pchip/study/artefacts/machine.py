"""Artefact ``machine``: the rows that measure this machine (its own libm and SIMD, x87 long
double, float32) and the platform record.  Not portable."""
from __future__ import annotations

from .. import experiments, platform_record
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "machine"
PORTABLE = False
INPUTS = ()
OUTPUTS = ("machine.json",)


def compute(scale, results_dir, progress=False):
    n = SCALES[scale]
    roots = {d: experiments.root_selection(d, n["roots"], seed=SEED, libm="platform", progress=progress)
             for d in ("unordered", "increasing")}
    rob = {d: experiments.robustness(d, n["robustness"], seed=SEED, libm="platform", methods=("analytic",),
                                     progress=progress)
           for d in ("unordered", "increasing")}
    hyps = experiments.hypotheses(n["hypotheses"], seed=SEED, which="machine", progress=progress)
    data = {"platform": platform_record.describe(), "platform_libm": {"root_selection": roots, "robustness": rob},
            "hypotheses": hyps}
    return [save(results_dir, NAME, scale, data)]
