"""The random inputs of the paper's experiments (Section III).

The paper does not say how it drew its "randomized values".  These two
distributions reproduce its root-selection percentages (see
:func:`pchip.experiments.root_selection` and ``results/REPORT.md``):

* ``"unordered"``: x0..x3 independent U(0, 1), t0 ~ U(0, 1).
  Gives t1 / t2 / t3 = 3.9 / 96.0 / 0.07 % (paper: 4 / 96 / ~0.1).
* ``"increasing"``: x_k the partial sums of four independent U(0, 1) steps,
  so x0 < x1 < x2 < x3, t0 ~ U(0, 1).
  Gives 44.1 / 55.5 / 0.42 % (paper: 44 / 56 / ~0.4).  Sorting four
  uniforms instead gives 46 / 53 / 0.8 %, further from the paper.
"""
from __future__ import annotations

import numpy as np

DISTRIBUTIONS = ("unordered", "increasing")


def sample(distribution, n, rng):
    """(x, t0): x of shape (4, n) and t0 of shape (n,), drawn from ``rng``."""
    if distribution == "unordered":
        x = rng.random((4, n))
    elif distribution == "increasing":
        x = np.cumsum(rng.random((4, n)), axis=0)
    else:
        raise ValueError(f"distribution must be one of {DISTRIBUTIONS}, got {distribution!r}")
    return x, rng.random(n)
