"""Artefact ``timing``: the paper's compiled listing, its compiler configurations, and JAX and
NumPy throughput, on this machine.  Not portable."""
from __future__ import annotations

from .. import platform_record, timing
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "timing"
PORTABLE = False
INPUTS = ()
OUTPUTS = ("timing.json",)


def compute(scale, results_dir, progress=False):
    n = SCALES[scale]
    times = timing.timing(n["calls"], n["jax_calls"], batch=n["batch"], seed=SEED, progress=progress,
                          configuration_calls=n["configuration_calls"])
    return [save(results_dir, NAME, scale, {"platform": platform_record.describe(), **times})]
