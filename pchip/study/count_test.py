"""The verdict rule for counts: an exact test at the sample sizes the counts were drawn at.

The paper reports counts out of 10^6 cases (Eq. 26); a run of ours may use
fewer (``reproduce --quick``) or as many.  Two Poisson counts k (ours, out
of n) and c (the paper's, out of N) come from the same rate exactly when,
given their sum k + c, k is Binomial(k + c, n / (n + N)); :func:`compare`
computes that exact two-sided p-value (the conditional test of Przyborowski
and Wilenski, 1940) and says:

* where the paper's rate predicts at least :data:`MIN_EXPECTED` cases in
  our sample (c n / N >= 5): ``"agrees"`` when p >= :data:`ALPHA`,
  ``"differs"`` when p < ALPHA;
* where it predicts fewer, the test has too little power to say "agrees"
  (a quick run's 10^5 cases expect 1.7 of the paper's 17 in 10^6: neither
  0 nor 5 tells the hypotheses apart), and only an overwhelming difference,
  p < :data:`STRONG`, is called ``"differs"`` (79916 against the paper's 1
  expected); otherwise ``"too few cases to decide"``.  So a smaller run
  never reaches the opposite verdict of a larger one, only none
  (``tests/test_report.py`` checks it on the committed results).

:func:`log_likelihood` ranks hypotheses: the Poisson log-likelihood of the
paper's counts under the rates a hypothesis measured (k + 1/2 over n, so
that a zero count still predicts a small rate), summed over the thresholds.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

__all__ = ["ALPHA", "MIN_EXPECTED", "STRONG", "PAPER_SAMPLES", "Comparison", "compare", "log_likelihood", "TOO_FEW"]

#: The level of the exact test.
ALPHA = 0.05
#: A count is tested at ALPHA only where the paper's rate predicts at least this many cases ...
MIN_EXPECTED = 5
#: ... and below that, a difference counts only at this level.
STRONG = 1e-6
#: Eq. (26)'s counts in the paper are out of 10^6 cases.
PAPER_SAMPLES = 1_000_000
TOO_FEW = "too few cases to decide"


class Comparison(NamedTuple):
    """One count against the paper's: the verdict, the p-value, and our count
    scaled to the paper's sample size."""

    verdict: str
    p_value: float
    scaled: float


def _binomial_pmf(total, p):
    """Binomial(total, p) probabilities of 0..total (from their logarithms: totals reach 10^6)."""
    i = np.arange(total, dtype=float)
    # log pmf(i + 1) - log pmf(i) = log((total - i) / (i + 1)) + log(p / (1 - p))
    steps = np.log((total - i) / (i + 1)) + (math.log(p) - math.log1p(-p))
    return np.exp(total * math.log1p(-p) + np.concatenate([[0.0], np.cumsum(steps)]))


def _two_sided(pmf, k):
    """Sum of the probabilities no larger than that of k (the exact two-sided p-value)."""
    level = pmf[k] * (1 + 1e-7)
    return float(min(1.0, pmf[pmf <= level].sum()))


def compare(ours, n_ours, paper, n_paper=PAPER_SAMPLES, alpha=ALPHA):
    """:class:`Comparison` of our count (out of ``n_ours``) with the paper's (out of ``n_paper``)."""
    total = ours + paper
    scaled = ours * n_paper / n_ours
    p_value = _two_sided(_binomial_pmf(total, n_ours / (n_ours + n_paper)), ours) if total else 1.0
    if paper * n_ours / n_paper >= MIN_EXPECTED:
        return Comparison("agrees" if p_value >= alpha else "differs", p_value, scaled)
    return Comparison("differs" if p_value < STRONG else TOO_FEW, p_value, scaled)


def log_likelihood(pairs, n_ours, n_paper=PAPER_SAMPLES):
    """Poisson log-likelihood of the paper's counts under our measured rates.

    ``pairs``: (our count, the paper's count) per threshold.
    """
    total = 0.0
    for ours, paper in pairs:
        mu = (ours + 0.5) * n_paper / n_ours
        total += paper * math.log(mu) - mu - math.lgamma(paper + 1)
    return total
