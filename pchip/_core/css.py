"""The CSS timing function's curve in double: x(t) and x'(t) (plots, residuals, derivatives)."""
from __future__ import annotations

__all__ = ["bezier_x", "bezier_slope"]


def bezier_x(p1x, p2x, t):
    """x(t) = 3 (1 - t)^2 t p1x + 3 (1 - t) t^2 p2x + t^3 in double (Bernstein form)."""
    u = 1.0 - t
    return 3.0 * t * u * (p1x * u + p2x * t) + t * t * t


def bezier_slope(p1x, p2x, t):
    """x'(t) in double."""
    u = 1.0 - t
    return 3.0 * (p1x * u * (u - 2.0 * t) + p2x * t * (2.0 * u - t)) + 3.0 * t * t
