"""Two inverse solvers in the Hermite form the study measures, ``f(x1, x2, m1, m2, y) -> t``:
the README's example of ``pchip.study.evaluate`` and of ``python -m pchip evaluate``::

    python -m pchip evaluate pchip.examples.solvers:bisect20 --n 1000 --plot mine.png

Copy this file to write your own (``python -m pchip evaluate mysolvers:mine`` imports
``mysolvers.py`` from the current folder).
"""
import pchip

__all__ = ["bisect20", "accurate"]


def bisect20(x1, x2, m1, m2, y):
    """A deliberately poor solver: 20 halvings of [0, 1] on the Hermite cubic from x1 to x2
    (floats in, a float out: ``evaluate`` calls it once a case)."""
    lo, hi = 0.0, 1.0
    for _ in range(20):
        t = (lo + hi) / 2
        h = x1 + t * (m1 + t * (3 * (x2 - x1) - 2 * m1 - m2 + t * (m1 + m2 - 2 * (x2 - x1))))
        lo, hi = (t, hi) if (h < y) == (x2 > x1) else (lo, t)
    return (lo + hi) / 2


def accurate(x1, x2, m1, m2, y):
    """This project's correctly rounded inverse (takes NumPy arrays: ``evaluate`` detects it)."""
    return pchip.inverse_hermite(x1, x2, m1, m2, y, method="accurate")
