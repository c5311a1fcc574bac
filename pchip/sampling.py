"""The random inputs of the paper's experiments (Section III).

The paper does not say how it drew its "randomized values".  These two
distributions reproduce its root-selection percentages (see
:func:`pchip.experiments.root_selection` and ``results/REPORT.md``):

* ``"unordered"``: x0..x3 independent U(0, 1), t0 ~ U(0, 1).
  Gives t1 / t2 / t3 = 3.9 / 96.0 / 0.07 % (paper: 4 / 96 / ~0.1).
* ``"increasing"``: x_k the partial sums of four independent U(0, 1) steps,
  so x0 < x1 < x2 < x3, t0 ~ U(0, 1).
  Gives 44.1 / 55.5 / 0.42 % (paper: 44 / 56 / ~0.4).
* ``"sorted"``: four U(0, 1) sorted, the other natural way to draw increasing
  keys; reported beside the others in results/REPORT.md (it is further from
  the paper's numbers).
"""
from __future__ import annotations

import numpy as np

DISTRIBUTIONS = ("unordered", "increasing", "sorted")


def _draw(distribution, n, uniform):
    if distribution == "unordered":
        x = uniform((4, n))
    elif distribution == "increasing":
        x = np.cumsum(uniform((4, n)), axis=0)
    elif distribution == "sorted":
        x = np.sort(uniform((4, n)), axis=0)
    else:
        raise ValueError(f"distribution must be one of {DISTRIBUTIONS}, got {distribution!r}")
    return x, uniform(n)


def sample(distribution, n, rng):
    """(x, t0): x of shape (4, n) and t0 of shape (n,), drawn from ``rng``."""
    return _draw(distribution, n, rng.random)


#: RAND_MAX of the Microsoft C runtime (15-bit rand()), for the
#: "rand()/RAND_MAX" hypothesis of results/REPORT.md.
RAND_MAX_15 = 32767


def sample_rand15(distribution, n, rng):
    """As :func:`sample`, but every uniform is rand()/RAND_MAX with 15-bit rand()."""
    def uniform(shape):
        return rng.integers(0, RAND_MAX_15 + 1, size=shape) / RAND_MAX_15

    return _draw(distribution, n, uniform)


def sample_rand15_open(distribution, n, rng):
    """As :func:`sample_rand15` with rand()/(RAND_MAX + 1): uniforms in [0, 1)."""
    def uniform(shape):
        return rng.integers(0, RAND_MAX_15 + 1, size=shape) / (RAND_MAX_15 + 1.0)

    return _draw(distribution, n, uniform)


SAMPLERS = {"uniform": sample, "rand15": sample_rand15, "rand15_open": sample_rand15_open}
