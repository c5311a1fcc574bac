"""One command for every figure and number of the paper: ``python -m pchip reproduce``.

Writes into ``OUT/results/`` and ``OUT/figures/`` (see :mod:`pchip.study.paths`):

* ``section3.json`` -- the portable numbers: root selection, robustness
  (Eq. 26), the float64 hypotheses for the discrepancies, the error split,
  every analytic count with a correctly rounded libm;
* ``machine.json`` -- the rows that measure this machine (its own libm and
  SIMD, x87 long double, float32) and the platform record;
* ``timing.json`` -- the timings, the platform record, and the solvers-in-use
  rows that call LAPACK (``numpy.roots``, SciPy);
* ``REPORT.md`` (portable) and ``machine.md`` (this machine's rows, and how
  they differ from the portable ones);
* ``fig1..fig6.png/.pdf``, the study's and the camera's figures.

Seeds are fixed and the portable numbers are the same on every machine.
Everything is written into a staging folder inside OUT first and published
at the end, so an interrupted or failed run leaves every existing output as
it was.  A figure whose fresh drawing differs from the existing file by no
more than :data:`pchip.study.compare.IMAGE_TOLERANCE` (the LPCHIP figures
plot NumPy's exp and log, whose last bits depend on the CPU) is left as it
was, with its PDF.  A full run then rewrites the generated block of
OUT/README.md, where that file exists.
"""
from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

from .. import camera
from . import camera_figures, compare, experiments, figures, paths, platform_record, report, solvers, timing
from . import publish
from .publish import write_json, write_text

__all__ = ["SCALES", "SEED", "CAMERA_EXAMPLES", "section3", "machine_rows", "camera_figures_to", "figures_only", "run",
           "render_report", "render_readme"]

#: Sample sizes: the paper's scale, and a quick run (< 90 s on 2 cores).
SCALES = {
    "full": dict(roots=10_000_000, robustness=1_000_000, hypotheses=1_000_000, split=10_000,
                 calls=1_000_000_000, jax_calls=2_000_000, batch=2_000_000,
                 solvers=8_000, solver_timing=2_000, configuration_calls=100_000_000),
    "quick": dict(roots=1_000_000, robustness=200_000, hypotheses=100_000, split=1_000,
                  calls=10_000_000, jax_calls=20_000, batch=200_000,
                  solvers=500, solver_timing=200, configuration_calls=2_000_000),
}
SEED = 20140513


def section3(scale, progress=True):
    """Run the portable Section III experiments at ``scale`` ("full" or "quick")."""
    n = SCALES[scale]
    roots = {d: experiments.root_selection(d, n["roots"], seed=SEED, progress=progress)
             for d in ("unordered", "increasing", "sorted")}
    roots["paper"] = experiments.PAPER_ROOT_SELECTION
    rob = {d: experiments.robustness(d, n["robustness"], seed=SEED, progress=progress)
           for d in ("unordered", "increasing")}
    robustness = {**rob["unordered"], "paper": experiments.PAPER_ROBUSTNESS,
                  "by_distribution": rob}
    hyps = experiments.hypotheses(n["hypotheses"], seed=SEED, which="portable", progress=progress)
    splits = {d: experiments.error_split(d, n["split"], seed=SEED, progress=progress)
              for d in ("unordered", "increasing")}
    return {"scale": scale, "seed": SEED, "libm": "correctly-rounded", "root_selection": roots,
            "robustness": robustness, "hypotheses": hyps,
            "fig4_base": [list(row) for row in figures.zoom_thresholds()],
            "error_split": {d: {k: v for k, v in s.items() if k != "arrays"} for d, s in splits.items()},
            }, splits


def machine_rows(scale, progress=True):
    """The rows that measure this machine: the analytic method with NumPy's own
    libm and SIMD, and the float32 and long double hypotheses."""
    n = SCALES[scale]
    roots = {d: experiments.root_selection(d, n["roots"], seed=SEED, libm="platform", progress=progress)
             for d in ("unordered", "increasing")}
    rob = {d: experiments.robustness(d, n["robustness"], seed=SEED, libm="platform", methods=("analytic",),
                                     progress=progress)
           for d in ("unordered", "increasing")}
    hyps = experiments.hypotheses(n["hypotheses"], seed=SEED, which="machine", progress=progress)
    return {"scale": scale, "seed": SEED, "platform": platform_record.describe(),
            "platform_libm": {"root_selection": roots, "robustness": rob}, "hypotheses": hyps}


#: The camera examples drawn by ``reproduce`` (pchip/examples/*.json -> figures/camera_*).
CAMERA_EXAMPLES = {"flythrough": 24, "zoom_1e-16_to_1e26": 12}


def camera_figures_to(figures_dir):
    """Plots of the example camera paths and the GIF of the zoom."""
    written = []
    for name, fps in CAMERA_EXAMPLES.items():
        path = camera.CameraPath(camera.example_keyframes(name))
        stem = Path(figures_dir) / f"camera_{name}"
        written += figures.save(camera_figures.plot(path, fps), stem)
    zoom = camera.CameraPath(camera.example_keyframes("zoom_1e-16_to_1e26"))
    written.append(camera_figures.animate(zoom, 12, Path(figures_dir) / "camera_zoom.gif"))
    return written


def _publish(stage, out):
    """Move every file of ``stage`` to the same place under ``out``, all or
    nothing: each replaced file is kept (a hard link, else a copy) until the
    last one is in place, and put back if any move fails or is interrupted.
    A figure within the tolerance of the existing one keeps the existing one
    (PNG, its PDF, or a GIF).  Returns the paths written."""
    files = sorted(p.relative_to(stage) for p in stage.rglob("*") if p.is_file())
    keep = set()
    for rel in files:
        old, new = out / rel, stage / rel
        if rel.suffix in (".png", ".gif") and old.exists() and old.read_bytes() != new.read_bytes() \
                and compare.images_match(old, new, rel.name):
            keep |= {rel, rel.with_suffix(".pdf")}
    files = [rel for rel in files if rel not in keep]
    backups = stage / ".replaced"
    done = []                                          # (target, backup or None)
    publish.raise_if_interrupted()
    try:
        for i, rel in enumerate(files):
            target = out / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            backup = None
            if target.exists():
                backup = backups / str(i)
                backup.parent.mkdir(exist_ok=True)
                try:
                    os.link(target, backup)
                except OSError:
                    shutil.copy2(target, backup)
            os.replace(stage / rel, target)
            done.append((target, backup))
            publish.raise_if_interrupted()
    except BaseException:
        for target, backup in reversed(done):
            if backup is not None:
                os.replace(backup, target)
            else:
                target.unlink(missing_ok=True)
        raise
    return [target for target, _ in done]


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
        return _publish(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def run(scale="full", out=None, progress=True):
    """Every experiment and figure under ``out`` (:mod:`pchip.study.paths`); returns the paths written."""
    if scale not in SCALES:
        raise ValueError(f"scale must be one of {sorted(SCALES)}, got {scale!r}")
    out = Path(paths.default_out(scale) if out is None else out)
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".reproduce-", dir=out))
    try:
        results_dir, figures_dir = paths.results(stage), paths.figures(stage)
        for folder in (results_dir, figures_dir):
            folder.mkdir()
        figures.write_all(figures_dir, progress=progress)
        camera_figures_to(figures_dir)
        data, splits = section3(scale, progress=progress)
        figures.save(figures.ulp_histogram(splits), figures_dir / "study_ulp_histogram")
        figures.save(figures.error_vs_conditioning(splits), figures_dir / "study_error_vs_conditioning")
        machine = machine_rows(scale, progress=progress)
        n = SCALES[scale]
        in_use = solvers.study(n["solvers"], SEED, progress=progress)
        data["solvers_in_use"] = {k: v for k, v in in_use.items() if k != "platform"}
        figures.save(figures.solvers_in_use(in_use["portable"]), figures_dir / "study_solvers")
        times = timing.timing(n["calls"], n["jax_calls"], batch=n["batch"], seed=SEED, progress=progress,
                              configuration_calls=n["configuration_calls"])
        times = {"scale": scale, "platform": machine["platform"], **times,
                 "solvers_in_use": {"cases_per_set": in_use["cases_per_set"], "rows": in_use["platform"],
                                    "timing": solvers.timings(n["solver_timing"], SEED)}}
        write_json(results_dir / "section3.json", data)
        write_json(results_dir / "machine.json", machine)
        write_json(results_dir / "timing.json", times)
        _render(stage, stage)
        written = _publish(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    if scale == "full":
        written += render_readme(out)
    return written


def _load(path):
    if not path.exists():
        raise FileNotFoundError(f"{path} not found: run `python -m pchip reproduce` first")
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ValueError(f"{path} is not valid JSON: rerun `python -m pchip reproduce`") from None


def _render(source, target):
    """REPORT.md and machine.md in ``target``/results from the JSON files in ``source``/results."""
    results = paths.results(source)
    data = _load(results / "section3.json")
    machine, times = _load(results / "machine.json"), _load(results / "timing.json")
    try:
        text = report.render(data, data["fig4_base"], paths.figures(target), paths.results(target))
        machine_text = report.render_machine(machine, times, data)
    except (KeyError, TypeError, IndexError, ValueError) as exc:
        raise ValueError(f"{results} does not hold the results of `python -m pchip reproduce` "
                         f"(missing or malformed: {exc}); rerun it") from None
    written = [paths.results(target) / "REPORT.md", paths.results(target) / "machine.md"]
    with publish.all_or_nothing(written) as (report_tmp, machine_tmp):   # both or neither
        report_tmp.write_text(text, encoding="utf-8")
        machine_tmp.write_text(machine_text, encoding="utf-8")
    return written


def render_report(out=None):
    """(Re)write OUT/results/REPORT.md and machine.md from the JSON results there; returns the paths."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    return _render(out, out)


def render_readme(out=None, required=False):
    """Rewrite the generated block of OUT/README.md from OUT/results (full scale only;
    without a README nothing, or FileNotFoundError when ``required``).  Returns the paths written."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    readme = paths.readme(out)
    if readme.is_dir():
        raise IsADirectoryError(f"{readme} is a directory, not a README")
    if not readme.exists():
        if required:
            raise FileNotFoundError(f"{readme} not found: the results block is rendered into an existing README")
        return []
    data = _load(paths.results(out) / "section3.json")
    if not isinstance(data, dict) or data.get("scale") != "full":
        scale = data.get("scale") if isinstance(data, dict) else None
        raise ValueError(f"{paths.results(out)} holds {scale}-scale results: "
                         "README's block is rendered from a full run only")
    try:
        text = readme.read_text()
    except UnicodeDecodeError:
        raise ValueError(f"{readme} is not UTF-8 text") from None
    new = report.replace_block(text, "results", report.readme_summary(data), source=readme)
    return [write_text(readme, new)] if new != text else []
