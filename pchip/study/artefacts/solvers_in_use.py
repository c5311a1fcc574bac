"""Artefact ``solvers_in_use``: the inverse solvers real software uses, against the exact root.

One computation, two files: ``solvers_in_use.json`` holds the portable rows
(REPORT section 8); ``solvers_in_use_machine.json`` the two rows that call
LAPACK (its kernels depend on the CPU) and the times per inversion.
"""
from __future__ import annotations

from .. import solvers
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "MACHINE_NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "solvers_in_use"
MACHINE_NAME = "solvers_in_use_machine"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("solvers_in_use.json", "solvers_in_use_machine.json")


def compute(scale, results_dir, progress=False):
    n = SCALES[scale]
    study = solvers.study(n["solvers"], SEED, progress=progress)
    portable = {k: v for k, v in study.items() if k != "platform"}
    machine = {"cases_per_set": study["cases_per_set"], "rows": study["platform"],
               "timing": solvers.timings(n["solver_timing"], SEED)}
    return [save(results_dir, NAME, scale, portable), save(results_dir, MACHINE_NAME, scale, machine)]
