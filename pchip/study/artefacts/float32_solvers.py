"""Artefact ``float32_solvers``: the solvers that compute in float32, on the study's cases rounded to float32.

REPORT section 8's float32 rows: this project's float32 ``fast`` and
``accurate`` (NumPy and JAX) and Blender's float ``solve_cubic`` (as ported),
against the float32 nearest the exact root of the float32 inputs, errors in
float32 ulps.  (The browsers' solvers compute in double: they have no float32 row.)
Portable: every solver here is deterministic integer-exact or IEEE float32 arithmetic.
"""
from __future__ import annotations

from .. import solvers
from ..scales import SCALES, SEED
from ._store import save

__all__ = ["NAME", "PORTABLE", "INPUTS", "OUTPUTS", "compute"]

NAME = "float32_solvers"
PORTABLE = True
INPUTS = ()
OUTPUTS = ("float32_solvers.json",)


def compute(scale, results_dir, progress=False):
    return [save(results_dir, NAME, scale, solvers.float32_study(SCALES[scale]["solvers"], SEED))]
