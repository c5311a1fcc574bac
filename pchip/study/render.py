"""``python -m pchip render``: every figure and text of the study from the stored results, no experiment rerun.

Rendering is a table of steps (:data:`STEPS`), each naming the stored files
it reads and the files it writes, as ``reproduce``'s computing steps do:

* Figures 1-6 and the camera's figures draw the library's curves (their
  inputs are the paper's equations and ``pchip/examples``);
* the study's figures read ``error_split.npz`` and ``solvers_in_use.json``;
* REPORT.md and machine.md read every JSON artefact, with their verdicts
  computed once (:mod:`pchip.study.verdicts`);
* README's generated block reads the portable artefacts (full scale only).

The steps run in parallel processes (one per core) into a staging folder and
are published all or nothing, with ``reproduce``'s rule for figures: one
within :data:`pchip.study.compare.IMAGE_TOLERANCE` of the existing file keeps
the existing file.  Rendered from committed results, the output equals what is
committed (text byte for byte, figures within the tolerance):
``tests/test_render.py`` checks it.
"""
from __future__ import annotations

import multiprocessing
import os
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from . import artefacts, durations, paths, publish, verdicts
from .publish import publish_tree, write_text

__all__ = ["Step", "StepRun", "STEPS", "CAMERA_EXAMPLES", "render", "render_text", "render_readme", "readme_text",
           "stage_readme", "check_inputs", "stage_in", "run_steps"]


class StepRun(Protocol):
    def __call__(self, source: Path, target: Path, scale: str | None, progress: bool) -> list[Path]:
        """Read the step's inputs under ``source``, write its outputs under ``target`` (the ``scale``
        of a computing step; None for one that renders), and return the paths written."""


@dataclass(frozen=True)
class Step:
    """One step of a run: its name, the files it reads and writes (relative to OUT), what it does,
    and its kind: ``"compute"`` (``reproduce`` computes it), ``"campaign"`` (its own command runs it,
    ``make exhaustive``) or ``"render"`` (drawn and written from stored results).  A step that a run
    does not run keeps its outputs as they are."""
    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    run: StepRun
    kind: str = "render"


#: The camera examples drawn (pchip/examples/<name>.json -> figures/camera_<name>.png/.pdf), at their fps.
CAMERA_EXAMPLES = {"flythrough": 24, "zoom_1e-16_to_1e26": 12}


def _both(stem):
    return (f"figures/{stem}.png", f"figures/{stem}.pdf")


def _paper_figures(source, target, scale=None, progress=False):
    from . import figures
    return figures.write_all(paths.figures(target))


def _camera_figures(source, target, scale=None, progress=False):
    from .. import camera
    from . import camera_figures, figures
    written, out = [], paths.figures(target)
    for name, fps in CAMERA_EXAMPLES.items():
        path = camera.CameraPath(camera.example_keyframes(name))
        written += figures.save(camera_figures.plot(path, fps), out / f"camera_{name}")
    zoom = camera.CameraPath(camera.example_keyframes("zoom_1e-16_to_1e26"))
    written.append(camera_figures.animate(zoom, 12, out / "camera_zoom.gif"))
    return written


def _split_figures(source, target, scale=None, progress=False):
    from . import figures
    splits = artefacts.error_split.splits(paths.results(source))
    out = paths.figures(target)
    return (figures.save(figures.ulp_histogram(splits), out / "study_ulp_histogram")
            + figures.save(figures.error_vs_conditioning(splits), out / "study_error_vs_conditioning"))


def _solvers_figure(source, target, scale=None, progress=False):
    from . import figures
    study = artefacts.load(paths.results(source), "solvers_in_use")["data"]
    return figures.save(figures.solvers_in_use(study["portable"]), paths.figures(target) / "study_solvers")


def render_text(source, target, scale=None, progress=False):
    """REPORT.md and machine.md in ``target``/results from the artefacts in ``source``/results."""
    from . import report
    results = _load_all(paths.results(source))
    try:
        text = report.render(results, verdicts.portable(results), paths.figures(target), paths.results(target))
        machine_text = report.render_machine(results, verdicts.machine(results))
    except (KeyError, TypeError, IndexError, ValueError) as exc:
        raise ValueError(f"{paths.results(source)} does not hold the results of `python -m pchip reproduce` "
                         f"(missing or malformed: {exc}); rerun it") from None
    written = [paths.results(target) / "REPORT.md", paths.results(target) / "machine.md"]
    written[0].parent.mkdir(parents=True, exist_ok=True)
    with publish.all_or_nothing(written) as (report_tmp, machine_tmp):   # both or neither
        report_tmp.write_text(text, encoding="utf-8")
        machine_tmp.write_text(machine_text, encoding="utf-8")
    return written


_JSON = tuple(f"results/{name}.json" for name in artefacts.ARTEFACTS)

#: Every rendering step, with what it reads and writes.
STEPS = (
    Step("figures 1-6", (), tuple(f for k in range(1, 7) for f in _both(f"fig{k}")), _paper_figures),
    Step("camera figures", tuple(f"pchip/examples/{name}.json" for name in CAMERA_EXAMPLES),
         tuple(f for name in CAMERA_EXAMPLES for f in _both(f"camera_{name}")) + ("figures/camera_zoom.gif",),
         _camera_figures),
    Step("error-split figures", ("results/error_split.json", "results/error_split.npz"),
         _both("study_ulp_histogram") + _both("study_error_vs_conditioning"), _split_figures),
    Step("solvers figure", ("results/solvers_in_use.json",), _both("study_solvers"), _solvers_figure),
    Step("report", _JSON + ("results/exhaustive.json",), ("results/REPORT.md", "results/machine.md"), render_text),
)


def _load_all(results_dir):
    try:
        return artefacts.load_all(results_dir)
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{results_dir} holds malformed results ({exc}): rerun `python -m pchip reproduce`") from None


def _run_step(index, source, target, style=None):
    from .figures import extra_style
    with extra_style(style):               # in this process: a worker does not share the parent's state
        return [str(p) for p in STEPS[index].run(Path(source), Path(target), None, False)]


def run_steps(steps, source, target, parallel=True, style=None):
    """Run ``steps`` (of :data:`STEPS`), reading ``source`` and writing under ``target``; the paths written.
    ``style``: a Matplotlib style (name or .mplstyle path) drawn on top of the project's, passed to
    every step's process (None: the project style alone)."""
    indices = [STEPS.index(s) for s in steps]
    for folder in (paths.results(target), paths.figures(target)):
        folder.mkdir(parents=True, exist_ok=True)
    workers = min(len(indices), os.cpu_count() or 1)
    if not parallel or workers < 2:
        return [Path(p) for i in indices for p in _run_step(i, source, target, style)]
    # spawned, not forked: the parent may run JAX's threads, which a fork would copy mid-flight
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(_run_step, i, str(source), str(target), style) for i in indices]
        return [Path(p) for f in futures for p in f.result()]


def readme_text(results_dir, readme, required=False):
    """README.md's text with its generated block rendered from the full-scale results in
    ``results_dir``; None where there is no README (FileNotFoundError when ``required``)."""
    from . import report
    readme = Path(readme)
    if readme.is_dir():
        raise IsADirectoryError(f"{readme} is a directory, not a README")
    if not readme.exists():
        if required:
            raise FileNotFoundError(f"{readme} not found: the results block is rendered into an existing README")
        return None
    results = _load_all(results_dir)
    if results["scale"] != "full":
        raise ValueError(f"{results_dir} holds {results['scale']}-scale results: "
                         "README's block is rendered from a full run only")
    try:
        text = readme.read_text()
    except UnicodeDecodeError:
        raise ValueError(f"{readme} is not UTF-8 text") from None
    text = report.replace_block(text, "results", report.readme_summary(results, verdicts.portable(results)),
                                source=readme)
    return report.replace_block(text, durations.README_BLOCK, durations.readme_table(), source=readme)


def stage_readme(results_dir, readme, stage, out):
    """README.md with its block rendered, into ``stage`` (to be published with the rest) where it
    differs from OUT's: full scale only, nothing without a README."""
    if _load_all(results_dir)["scale"] != "full":
        return
    new = readme_text(results_dir, readme)
    if new is not None and not (paths.readme(out).is_file() and paths.readme(out).read_bytes() == new.encode()):
        write_text(paths.readme(stage), new)


def render_readme(out=None, required=False):
    """Rewrite the generated block of OUT/README.md from OUT/results (full scale only; without a
    README nothing, or FileNotFoundError when ``required``).  Returns the paths written."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    new = readme_text(paths.results(out), paths.readme(out), required=required)
    if new is None or paths.readme(out).read_bytes() == new.encode("utf-8"):
        return []
    return [write_text(paths.readme(out), new)]


def check_inputs(source):
    """Refuse, before anything is drawn, results that cannot be rendered: missing, mixed, malformed
    JSON (the text is rendered in memory), or an unreadable NPZ archive."""
    from . import report
    results = _load_all(paths.results(source))
    try:
        report.render(results, verdicts.portable(results), paths.figures(source), paths.results(source))
        report.render_machine(results, verdicts.machine(results))
    except (KeyError, TypeError, IndexError, ValueError) as exc:
        raise ValueError(f"{paths.results(source)} does not hold the results of `python -m pchip reproduce` "
                         f"(missing or malformed: {exc}); rerun it") from None
    artefacts.error_split.splits(paths.results(source))
    return results


def stage_in(out, prefix):
    """A new staging folder inside ``out`` (an error names ``out``, not the folder it could not make)."""
    try:
        return Path(tempfile.mkdtemp(prefix=prefix, dir=out))
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(out)) from None


def render(source=None, out=None, progress=False, style=None):
    """Every figure, REPORT.md, machine.md and README's block, from SOURCE/results (default the current
    directory) into OUT (default SOURCE), all or nothing; returns the paths written.  Nothing is
    recomputed, and results that cannot be rendered are refused before anything is drawn.
    ``style``: a Matplotlib style drawn on top of the project's (see
    :func:`pchip.study.figures.extra_style`); None, the default, draws the committed figures."""
    source = Path(paths.DEFAULT_OUT if source is None else source)
    out = source if out is None else Path(out)
    check_inputs(source)
    if style is not None:
        from .figures import check_style
        style = check_style(style)          # refused before anything is drawn
    out.mkdir(parents=True, exist_ok=True)
    stage = stage_in(out, ".render-")
    try:
        run_steps(STEPS, source, stage, style=style)
        stage_readme(paths.results(source), paths.readme(source), stage, out)
        return publish_tree(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
