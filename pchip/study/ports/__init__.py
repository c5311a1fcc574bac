"""Our ports of the inverse solvers real software uses, behind one interface, found by name.

The study compares the paper's inverse with what browsers and Blender do when
they must invert a cubic segment.  Each port follows one upstream source and
lives in the module of its origin; each configured solver the study reports
is an instance of :class:`~pchip.study.ports.protocol.PortedSolver` in
:data:`SOLVERS`, under its row name.

Modules
-------
protocol  the interface: ``name``, ``origin``, ``source``, ``kind``, ``solve(...)``
browsers  WebKit classic, Chromium ``gfx::CubicBezier``, WebKit current (``UnitBezier``)
blender   Blender's ``findzero`` / ``solve_cubic`` / ``sqrt3d``
ieee      C's infinities and NaNs where Python would raise
"""
from __future__ import annotations

import types

from .blender import BlenderSolveCubic
from .browsers import Chromium, WebKitClassic, WebKitCurrent
from .protocol import PortedSolver

__all__ = ["BROWSER_EPSILONS", "PortedSolver", "SOLVERS", "solver"]

#: The classic WebKit/Chromium solver's tolerances: Chromium's default, and two more.
BROWSER_EPSILONS = (1e-7, 1e-6, 1e-12)

#: Every configured port the study runs, by row name, in the study's order.
SOLVERS = types.MappingProxyType({s.name: s for s in (
    BlenderSolveCubic("float"),
    BlenderSolveCubic("double"),
    *(WebKitClassic(eps) for eps in BROWSER_EPSILONS),
    Chromium(1e-7),
    WebKitCurrent(1e-7),
)})


def solver(name):
    """The configured port with row name ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`SOLVERS`, e.g. "Blender solve_cubic, float".

    Returns
    -------
    PortedSolver
        The port (call its ``solve``).

    Raises
    ------
    ValueError
        For an unknown name; the message lists the known ones.
    """
    try:
        return SOLVERS[name]
    except (KeyError, TypeError):
        raise ValueError(f"no ported solver named {name!r}; the names are: "
                         + ", ".join(repr(n) for n in SOLVERS)) from None
