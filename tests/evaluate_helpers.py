"""Solvers for tests/test_evaluate.py, importable as ``tests.evaluate_helpers:NAME`` from the root."""
import time

import numpy as np

import pchip
from pchip.examples.solvers import bisect20  # noqa: F401 -- README's shipped example, tested here


def hermite(x1, x2, m1, m2, t):
    """The Hermite cubic H(t) (Eq. 9) from x1 to x2 with end tangents m1, m2."""
    return x1 + t * (m1 + t * (3 * (x2 - x1) - 2 * m1 - m2 + t * (m1 + m2 - 2 * (x2 - x1))))


def bisect20_vectorised(x1, x2, m1, m2, y):
    """The same 20 steps on NumPy arrays."""
    lo, hi = np.zeros_like(y), np.ones_like(y)
    rising = x2 > x1
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        below = (hermite(x1, x2, m1, m2, mid) < y) == rising
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def bezier_bisect(p1x, p2x, x):
    """40 bisection steps on the CSS timing function x(t) (scalar)."""
    lo, hi = 0.0, 1.0
    for _ in range(40):
        t = 0.5 * (lo + hi)
        if 3 * (1 - t) ** 2 * t * p1x + 3 * (1 - t) * t * t * p2x + t ** 3 < x:
            lo = t
        else:
            hi = t
    return 0.5 * (lo + hi)


def accurate(x1, x2, m1, m2, y):
    """This project's accurate solver on the Hermite form."""
    return pchip.inverse_hermite(x1, x2, m1, m2, y, method="accurate")


def raises(x1, x2, m1, m2, y):
    raise RuntimeError("this solver always fails")


def wrong_shape(x1, x2, m1, m2, y):
    return np.zeros(3)


def sleeps(x1, x2, m1, m2, y):
    time.sleep(3.0)
    return np.full(np.shape(y), 0.5)


not_callable = 42


def mutating_accurate(x0, x1, x2, x3, y):
    """A correct solver that then writes over its inputs (the evaluation must not care)."""
    t = pchip.inverse(x0, x1, x2, x3, y)
    y[:] = x1
    return t
