"""Shipped examples: the camera's key files (``*.json``, read by ``python -m pchip camera NAME``)
and the example solvers of README's "Measure your own solver" (:mod:`pchip.examples.solvers`)."""

__all__ = []           # data and an example module, nothing to export
