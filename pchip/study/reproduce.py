"""One command for every figure and number of the paper: ``python -m pchip reproduce``.

Writes into ``OUT/results/`` and ``OUT/figures/`` (see :mod:`pchip.study.paths`):

* ``section3.json`` -- root selection, robustness (Eq. 26), the hypotheses
  for the discrepancies, the error split, and the timing block;
* ``timing.json`` -- the timings alone (machine-dependent);
* ``REPORT.md`` -- the paper's numbers and ours side by side;
* ``fig1..fig6.png/.pdf`` and the study's figures.

Everything except the timings is deterministic: seeds are fixed, and two runs
give byte-identical files apart from ``timing.json`` and the ``timing`` block
of ``section3.json``.
"""
from __future__ import annotations

import json
from pathlib import Path

from .. import camera
from . import camera_figures, experiments, figures, paths, report, timing
from .publish import write_json, write_text

__all__ = ["SCALES", "SEED", "CAMERA_EXAMPLES", "section3", "camera_figures_to", "run", "render_report"]

#: Sample sizes: the paper's scale, and a quick run (< 90 s on 2 cores).
SCALES = {
    "full": dict(roots=10_000_000, robustness=1_000_000, hypotheses=1_000_000, split=10_000,
                 calls=1_000_000_000, jax_calls=2_000_000, batch=2_000_000),
    "quick": dict(roots=1_000_000, robustness=200_000, hypotheses=100_000, split=1_000,
                  calls=10_000_000, jax_calls=20_000, batch=200_000),
}
SEED = 20140513


def section3(scale, progress=True):
    """Run the Section III experiments at ``scale`` ("full" or "quick")."""
    n = SCALES[scale]
    roots = {d: experiments.root_selection(d, n["roots"], seed=SEED, progress=progress)
             for d in ("unordered", "increasing", "sorted")}
    roots["paper"] = experiments.PAPER_ROOT_SELECTION
    rob = {d: experiments.robustness(d, n["robustness"], seed=SEED, progress=progress)
           for d in ("unordered", "increasing")}
    robustness = {**rob["unordered"], "paper": experiments.PAPER_ROBUSTNESS,
                  "by_distribution": rob}
    hyps = experiments.hypotheses(n["hypotheses"], seed=SEED, progress=progress)
    splits = {d: experiments.error_split(d, n["split"], seed=SEED, progress=progress)
              for d in ("unordered", "increasing")}
    return {"scale": scale, "seed": SEED, "root_selection": roots, "robustness": robustness,
            "hypotheses": hyps,
            "error_split": {d: {k: v for k, v in s.items() if k != "arrays"} for d, s in splits.items()},
            }, splits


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


def run(scale="full", out=None, progress=True):
    """Every experiment and figure under ``out`` (:mod:`pchip.study.paths`); returns the paths written."""
    if scale not in SCALES:
        raise ValueError(f"scale must be one of {sorted(SCALES)}, got {scale!r}")
    out = Path(paths.default_out(scale) if out is None else out)
    results_dir, figures_dir = paths.results(out), paths.figures(out)
    for folder in (results_dir, figures_dir):
        folder.mkdir(parents=True, exist_ok=True)
    written = figures.write_all(figures_dir, progress=progress)
    written += camera_figures_to(figures_dir)
    data, splits = section3(scale, progress=progress)
    written += figures.save(figures.ulp_histogram(splits), figures_dir / "study_ulp_histogram")
    written += figures.save(figures.error_vs_conditioning(splits), figures_dir / "study_error_vs_conditioning")
    n = SCALES[scale]
    times = timing.timing(n["calls"], n["jax_calls"], batch=n["batch"], seed=SEED, progress=progress)
    data["timing"] = times
    write_json(results_dir / "timing.json", times)
    write_json(results_dir / "section3.json", data)
    written += [results_dir / "timing.json", results_dir / "section3.json"]
    return written + render_report(out)


def render_report(out=None):
    """(Re)write OUT/results/REPORT.md from the section3.json already there, and
    after a full-scale run the generated block of OUT/README.md where it exists;
    returns the paths written."""
    out = Path(paths.DEFAULT_OUT if out is None else out)
    results_dir, figures_dir = paths.results(out), paths.figures(out)
    source = results_dir / "section3.json"
    if not source.exists():
        raise FileNotFoundError(f"{source} not found: run `python -m pchip reproduce` first")
    try:
        data = json.loads(source.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ValueError(f"{source} is not valid JSON: rerun `python -m pchip reproduce`") from None
    path = results_dir / "REPORT.md"
    write_text(path, report.render(data, figures.zoom_thresholds(), figures_dir, results_dir))
    written = [path]
    readme = paths.readme(out)
    if data.get("scale") == "full" and readme.exists():
        write_text(readme, report.replace_block(readme.read_text(), "results", report.readme_summary(data)))
        written.append(readme)
    return written
