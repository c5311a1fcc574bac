"""The study's sample sizes and its one seed: the paper's scale, and a quick run (``reproduce --quick``)."""
from __future__ import annotations

__all__ = ["SCALES", "SEED", "check_scale"]

SCALES = {
    "full": dict(roots=10_000_000, robustness=1_000_000, hypotheses=1_000_000, split=10_000,
                 calls=1_000_000_000, jax_calls=2_000_000, batch=2_000_000,
                 solvers=8_000, solver_timing=2_000, configuration_calls=100_000_000),
    "quick": dict(roots=1_000_000, robustness=200_000, hypotheses=100_000, split=1_000,
                  calls=10_000_000, jax_calls=20_000, batch=200_000,
                  solvers=500, solver_timing=200, configuration_calls=2_000_000),
}
SEED = 20140513


def check_scale(scale):
    """``scale`` itself; ValueError naming the scales unless it is one."""
    if scale not in SCALES:
        raise ValueError(f"scale must be one of {sorted(SCALES)}, got {scale!r}")
    return scale
