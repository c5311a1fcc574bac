"""One command for every figure and number of the paper: ``python -m pchip reproduce``.

A run is a table of steps (:data:`STEPS`), each naming its inputs and its
outputs under OUT (:mod:`pchip.study.paths`): first every artefact of
:mod:`pchip.study.artefacts` is computed into ``OUT/results`` (one JSON file
each, and the arrays behind the study's figures), then everything is
rendered from those files alone by the steps of :mod:`pchip.study.render`
(Figures 1-6, the study's and the camera's figures, REPORT.md and
machine.md), and after a full run README's generated block.
``--only ARTEFACT`` recomputes one artefact, keeps the others as they are
and renders again what reads it; ``--only exhaustive`` runs the exhaustive
float32 campaign (``make exhaustive``), which a run without ``--only``
keeps as it is.

Seeds are fixed and the portable artefacts are the same on every machine.
Everything is written into a staging folder inside OUT first and published
at the end, so an interrupted or failed run leaves every existing output as
it was.  A figure whose fresh drawing differs from the existing file by no
more than :data:`pchip.study.compare.IMAGE_TOLERANCE` (the LPCHIP figures
plot NumPy's exp and log, whose last bits depend on the CPU) is left as it
was, with its PDF.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from . import artefacts, figures, paths, render
from .publish import publish_tree
from .render import Step
from .scales import SCALES, SEED, check_scale

__all__ = ["SCALES", "SEED", "STEPS", "COMPUTE_STEPS", "steps_table", "figures_only", "run", "render_report",
           "render_readme"]


def _compute_step(module):
    def run(source, target, scale, progress):
        return module.compute(scale, paths.results(target), progress=progress)
    return Step(module.NAME, module.INPUTS, tuple(f"results/{name}" for name in module.OUTPUTS), run, "compute")


def _exhaustive(source, target, scale, progress):
    """``make exhaustive``: every run of the exhaustive check (each workload through each backend), its
    shards kept in SOURCE/build/exhaustive (an interrupted campaign resumes there), the result copied
    to TARGET/results."""
    from . import exhaustive, exhaustive_bezier
    work = Path(source) / "build" / "exhaustive"
    for name in exhaustive.RUNS:
        workload, backend = name.split("-")
        exhaustive.run(work, workload=exhaustive_bezier.WORKLOADS[workload], backend=backend, progress=progress)
    written = paths.results(target) / "exhaustive.json"
    shutil.copyfile(work / "exhaustive.json", written)
    return [written]


#: Every step, in the order a run takes them: one per artefact (computed by ``reproduce``), the
#: exhaustive campaign (run by its own command: hours; ``reproduce`` keeps its result and the report
#: renders it where it is present), then the rendering steps.
STEPS = tuple(_compute_step(m) for m in artefacts.ARTEFACTS.values()) + (
    Step("exhaustive", ("pchip/study/data/exhaustive_segments.json",), ("results/exhaustive.json",), _exhaustive,
         "campaign"),) + render.STEPS
#: The steps ``reproduce`` computes.
COMPUTE_STEPS = tuple(s for s in STEPS if s.kind == "compute")


def steps_table():
    """The steps as text: name, inputs, outputs (``python -m pchip reproduce --list``)."""
    lines = []
    for step in STEPS:
        kind = {"campaign": "campaign: `reproduce --only exhaustive` (make exhaustive); a plain "
                            "reproduce keeps its result"}.get(step.kind, step.kind)
        lines.append(f"{step.name} ({kind})")
        lines.append("  reads:  " + (", ".join(step.inputs) or "the library and the seed"))
        lines.append("  writes: " + ", ".join(step.outputs))
    lines += ["README block (render, full scale only)", "  reads:  the portable results, README.md",
              "  writes: README.md (between its results markers)"]
    return "\n".join(lines)


def figures_only(out=None, progress=False):
    """Figures 1-6 under ``out`` (its ``figures/``), through the same staging and the same
    rule as :func:`run`: a committed figure within the tolerance of the fresh one is kept,
    so a machine whose libm moves a few pixels leaves the tree as it was.  Returns the
    paths written."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".figures-", dir=out))
    try:
        figures_dir = paths.figures(stage)
        figures_dir.mkdir()
        figures.write_all(figures_dir, progress=progress)
        return publish_tree(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def run(scale="full", out=None, progress=True, only=None):
    """Every step (or, with ``only``, one artefact and what renders from it) under ``out``;
    returns the paths written."""
    check_scale(scale)
    runnable = [s.name for s in STEPS if s.kind != "render"]
    if only is not None and only not in runnable:
        raise ValueError(f"unknown artefact {only!r}: choose one of {', '.join(runnable)}")
    out = Path(paths.default_out(scale) if out is None else out)
    if only is not None:
        _check_the_others(out, only, scale)
    if scale == "full" and paths.readme(out).exists():  # a README without its block: refused before computing
        from . import report
        readme = paths.readme(out)
        if readme.is_dir():
            raise IsADirectoryError(f"{readme} is a directory, not a README")
        report.replace_block(readme.read_text(errors="replace"), "results", "", source=readme)
    out.mkdir(parents=True, exist_ok=True)
    stage = render.stage_in(out, ".reproduce-")
    try:
        results_dir = paths.results(stage)
        results_dir.mkdir()
        paths.figures(stage).mkdir()
        computing = COMPUTE_STEPS if only is None else [s for s in STEPS if s.kind != "render" and s.name == only]
        for name in _kept(computing):                   # what the steps not run made, as it is
            if (out / name).is_file():
                shutil.copy2(out / name, stage / name)
        items = computing
        if progress:
            from tqdm.auto import tqdm
            items = tqdm(computing, desc="artefacts", leave=False)
        for step in items:
            step.run(out, stage, scale, progress)
        produced = {name for step in computing for name in step.outputs}
        rendering = [s for s in render.STEPS if only is None or produced & set(s.inputs)]
        render.run_steps(rendering, stage, stage, parallel=False)
        render.stage_readme(paths.results(stage), paths.readme(out), stage, out)
        return publish_tree(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _kept(computing):
    """The stored outputs of the computing and campaign steps that this run does not run."""
    return [name for step in STEPS if step.kind != "render" and step not in computing for name in step.outputs]


def _others(only):
    return [name for step in COMPUTE_STEPS if step.name != only for name in step.outputs]


def _check_the_others(out, only, scale):
    """``--only`` renders with the other artefacts: they must be there, and of the run's scale."""
    missing = [name for name in _others(only) if not (out / name).is_file()]
    if missing:
        raise FileNotFoundError(f"--only {only} renders with the other artefacts, and {out / missing[0]} "
                                "is missing: run `python -m pchip reproduce` first")
    kept = {artefacts.load(paths.results(out), step.name)["scale"] for step in COMPUTE_STEPS if step.name != only}
    if kept != {scale}:
        raise ValueError(f"{paths.results(out)} holds {'/'.join(sorted(kept))}-scale results: --only at the "
                         f"{scale} scale would mix them (give the matching scale, or another --out)")


def render_report(out=None):
    """(Re)write OUT/results/REPORT.md and machine.md from the JSON results there; returns the paths."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    return render.render_text(out, out)


def render_readme(out=None, required=False):
    """Rewrite the generated block of OUT/README.md from OUT/results (full scale only;
    without a README nothing, or FileNotFoundError when ``required``).  Returns the paths written."""
    return render.render_readme(out, required=required)
