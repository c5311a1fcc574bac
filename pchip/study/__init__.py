"""The reproduction of the paper's study: the layer between the library and the command line.

Everything here uses the library (:mod:`pchip`) and nothing in the library
uses it.  It needs the ``study`` extra (matplotlib, tqdm, sympy, jax).

Modules
-------
sampling        the random inputs of the experiments
experiments     Section III: root selection, robustness, hypotheses, error split
timing          Section III: compiled C++ (csrc/paper_listing.cpp) and JAX timings
sharded         Section III counts with shard_map over all JAX devices
solvers         the solvers in use (browsers, Blender, SciPy) against the exact root (REPORT section 8)
evaluation      ``evaluate(solver)``: anyone's solver measured as that study measures its own
figures         Figures 1-6 and the accuracy study's figures (style: pchip.mplstyle)
camera_figures  the camera application's figures (path, time warp, zoom GIF)
report          results/REPORT.md and README's generated block
reproduce       ``python -m pchip reproduce``: every number and figure
paths           where a run writes (OUT/results, OUT/figures, OUT/README.md)
publish         atomic file writes, used for every file written

The package exports :func:`~pchip.study.evaluation.evaluate` and
:class:`~pchip.study.evaluation.SolverError`, loaded on first use (so that
``import pchip.study.publish`` loads none of the study's extras).
"""


def __getattr__(name):
    if name in ("evaluate", "SolverError"):
        from . import evaluation
        return getattr(evaluation, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["evaluate", "SolverError"]
