"""The reproduction of the paper's study: the layer between the library and the command line.

Everything here uses the library (:mod:`pchip`) and nothing in the library
uses it.  It needs the ``study`` extra (matplotlib, tqdm, sympy, jax).

Modules
-------
ground_truth       the exact root t* to 60 digits with mpmath: the study's reference
sampling           the random inputs of the experiments
experiments        Section III: root selection, robustness, hypotheses, error split
count_test         the verdict rule for counts: an exact test at the sample sizes drawn
scales             the sample sizes of a full and a quick run, and the one seed
artefacts          one module per stored result, each with a compute() (results/<artefact>.json)
verdicts           every verdict, computed once from the stored results
timing             Section III timings: the compiled C++ listing's builds, JAX loops, batches
toolchain          the C++ compiler, the listing's build and run (csrc/paper_listing.cpp), arithmetic probes
clock              median wall times, the one timer of every timing
jax_scope          JAX's 64-bit mode on for the duration of each of the study's JAX runs
paper_jax          the paper's Newton and Poly3 traced in JAX (the library's JAX backend)
sharded            Section III counts with shard_map over all JAX devices
correctly_rounded  the correctly rounded libm of the portable numbers (arrays and scalars)
solvers            the solvers-in-use study: this project, the paper, the ports, NumPy, SciPy
evaluation         ``evaluate(solver)``: anyone's solver measured as that study measures its own
exhaustive         ``python -m pchip exhaustive``: every float32 input of a workload, NumPy or JAX float32, on Dask
exhaustive_bezier  the exhaustive check's ``ease`` workload: every float32 x in [0, 1] of CSS's ease
segment_forms      a Hermite segment as a CSS timing function and as Blender's Bezier
ports              our ports of the browsers' and Blender's solvers, one interface, by name
fig4_readings      the readings of Fig. 4's base: the largest safe base under each
figures            Figures 1-6 and the accuracy study's figures (style: pchip.mplstyle)
camera_figures     the camera application's figures (path, time warp, zoom GIF)
report             the prose of results/REPORT.md, machine.md and README's generated block
render             ``python -m pchip render``: every figure and text from the stored results
reproduce          ``python -m pchip reproduce``: the computing steps, then the rendering ones
compare            numbers exactly and figures within a tolerance, against committed results
verify             ``python -m pchip verify``: a fresh run compared with the committed one
platform_record    what machine a run was made on
durations          how long the commands take: the one file of measured times (data/durations.json)
paths              where a run writes (OUT/results, OUT/figures, OUT/README.md)
publish            atomic file writes, used for every file written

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
