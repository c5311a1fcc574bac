"""The one interface every ported solver has, so the study finds a port by name.

Modelled on mpmath's ``calculus/optimization.py`` (each root finder a class
with one interface): a port is an instance of a :class:`PortedSolver`
subclass, configured once (a tolerance, a precision), with the study's row
name, where it comes from, and one method, :meth:`PortedSolver.solve`.  The
``kind`` says which segment form ``solve`` takes, since the software it
follows sees the segment in that form:

* ``"bezier"``: a CSS timing function, ``solve(p1x, p2x, x)`` (the browsers;
  :func:`pchip.study.segment_forms.css_control_points` maps a Hermite
  segment to it);
* ``"hermite"``: a Hermite segment, ``solve(x1, x2, m1, m2, y)``, which the
  port maps to its own form itself (Blender, through
  :func:`pchip.study.segment_forms.blender_control_points`).
"""
from __future__ import annotations

__all__ = ["KINDS", "ORIGINS", "PortedSolver"]

#: The segment forms a port's ``solve`` can take (see the module).
KINDS = ("bezier", "hermite")
#: Where the ported code comes from.
ORIGINS = ("browser", "blender")


class PortedSolver:
    """A port of one inverse solver, configured: its row name, origin, source and kind.

    Attributes
    ----------
    name : str
        The study's row name (:data:`pchip.study.solvers.PORTABLE_SOLVERS`),
        which says the configuration too, e.g. "WebKit/Chromium classic, eps 1e-7".
    origin : {"browser", "blender"}
        Whose code it follows.
    source : str
        The upstream file (and function) the port was written from.
    kind : {"bezier", "hermite"}
        The arguments :meth:`solve` takes (see the module).
    """

    name: str
    origin: str
    source: str
    kind: str

    def solve(self, *args, trace=None):
        """The t in [0, 1] the ported code returns for one segment and target.

        Parameters
        ----------
        *args : float
            ``(p1x, p2x, x)`` for ``kind == "bezier"``, ``(x1, x2, m1, m2, y)``
            for ``kind == "hermite"``.
        trace : callable, optional
            Passed to the ported function (its docstring lists the events).

        Returns
        -------
        float
            The t the upstream code would use; NaN where it finds none.
        """
        raise NotImplementedError

    def __repr__(self):
        return f"<{type(self).__name__} {self.name!r}>"
