"""A Hermite segment in the forms the ported software takes: a CSS timing function, Blender's Bezier.

The study hands one Hermite segment (x1, x2, m1, m2; the derivatives with
respect to t in [0, 1]) and a target y to every solver; the browsers and
Blender each see it in their own form, and these are the maps, in double, as
a user of that software would write them.  Rounding the normalised control
points and target is part of what a browser user gets.
"""
from __future__ import annotations

__all__ = ["css_control_points", "css_target", "blender_control_points"]


def css_control_points(x1, x2, m1, m2):
    """A monotone Hermite segment as a CSS ``cubic-bezier`` timing function: its (p1x, p2x).

    The segment P(t), t in [0, 1], from x1 to x2 with end derivatives m1, m2
    (with respect to t) is the Bezier with control values x1, x1 + m1/3,
    x2 - m2/3, x2.  Normalised to [0, 1], as a browser sees a timing
    function, its inner control points are p1x = m1 / (3 (x2 - x1)) and
    p2x = 1 - m2 / (3 (x2 - x1)); a target y maps to :func:`css_target`.

    Parameters
    ----------
    x1, x2 : float
        The segment's end values (x1 != x2).
    m1, m2 : float
        Its end derivatives with respect to t.

    Returns
    -------
    tuple of float
        ``(p1x, p2x)``, computed in double as ``m1 / (3.0 * (x2 - x1))`` and
        ``1.0 - m2 / (3.0 * (x2 - x1))``.

    Raises
    ------
    ValueError
        If x1 == x2 (a constant segment has no timing function).
    """
    x1, x2, m1, m2 = float(x1), float(x2), float(m1), float(m2)
    if x1 == x2:
        raise ValueError("css_control_points needs x1 != x2")
    h = 3.0 * (x2 - x1)
    return m1 / h, 1.0 - m2 / h


def css_target(x1, x2, y):
    """The target y of a segment from x1 to x2, normalised as its CSS timing function's input.

    Parameters
    ----------
    x1, x2 : float
        The segment's end values (x1 != x2).
    y : float
        The value whose parameter t is sought.

    Returns
    -------
    float
        ``(y - x1) / (x2 - x1)`` in double.

    Raises
    ------
    ValueError
        If x1 == x2.
    """
    x1, x2, y = float(x1), float(x2), float(y)
    if x1 == x2:
        raise ValueError("css_target needs x1 != x2")
    return (y - x1) / (x2 - x1)


def blender_control_points(x1, x2, m1, m2):
    """A Hermite segment as Blender's F-curve segment: the control values (q0, q1, q2, q3).

    Parameters
    ----------
    x1, x2 : float
        The segment's end values.
    m1, m2 : float
        Its end derivatives with respect to t in [0, 1].

    Returns
    -------
    tuple of float
        ``(x1, x1 + m1/3, x2 - m2/3, x2)`` in double (the key, its right
        handle, the next key's left handle, the next key), for
        :func:`pchip.study.ports.blender.blender_findzero`.
    """
    x1, x2, m1, m2 = float(x1), float(x2), float(m1), float(m2)
    return x1, x1 + m1 / 3.0, x2 - m2 / 3.0, x2
