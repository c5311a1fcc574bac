"""One command for every figure and number of the paper: ``python -m pchip reproduce``.

Writes into ``results/`` and ``figures/`` (or the directories given):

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
import os
import tempfile
from pathlib import Path

from . import camera, experiments, figures, report, timing

ROOT = Path(__file__).resolve().parents[1]

#: Sample sizes: the paper's scale, and a quick run (< 90 s on 2 cores).
SCALES = {
    "full": dict(roots=10_000_000, robustness=1_000_000, hypotheses=1_000_000, split=10_000,
                 calls=1_000_000_000, jax_calls=2_000_000, batch=2_000_000),
    "quick": dict(roots=1_000_000, robustness=200_000, hypotheses=100_000, split=1_000,
                  calls=10_000_000, jax_calls=20_000, batch=200_000),
}
SEED = 20140513


def write_text(path, text):
    """Write atomically (a temporary file renamed), so nothing is half-written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=1) + "\n")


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


#: The camera examples drawn by ``reproduce`` (examples/*.json -> figures/camera_*).
CAMERA_EXAMPLES = {"flythrough": 24, "zoom_1e-16_to_1e26": 12}


def camera_figures(figures_dir):
    """Plots of the example camera paths and the GIF of the zoom."""
    written = []
    for name, fps in CAMERA_EXAMPLES.items():
        path = camera.CameraPath(camera.load_keyframes(ROOT / "examples" / f"{name}.json"))
        stem = Path(figures_dir) / f"camera_{name}"
        written += figures.save(camera.plot(path, fps), stem)
    zoom = camera.CameraPath(camera.load_keyframes(ROOT / "examples" / "zoom_1e-16_to_1e26.json"))
    written.append(camera.animate(zoom, 12, Path(figures_dir) / "camera_zoom.gif"))
    return written


def run(scale="full", results_dir=None, figures_dir=None, progress=True):
    """Every experiment and figure; returns the paths written."""
    results_dir = Path(results_dir or ROOT / "results")
    figures_dir = Path(figures_dir or ROOT / "figures")
    written = figures.write_all(figures_dir, progress=progress)
    written += camera_figures(figures_dir)
    data, splits = section3(scale, progress=progress)
    written += figures.save(figures.ulp_histogram(splits), figures_dir / "study_ulp_histogram")
    written += figures.save(figures.error_vs_conditioning(splits), figures_dir / "study_error_vs_conditioning")
    n = SCALES[scale]
    times = timing.timing(n["calls"], n["jax_calls"], batch=n["batch"], seed=SEED, progress=progress)
    data["timing"] = times
    write_json(results_dir / "timing.json", times)
    write_json(results_dir / "section3.json", data)
    written += [results_dir / "timing.json", results_dir / "section3.json", render_report(results_dir, figures_dir)]
    return written


def render_report(results_dir=None, figures_dir=None):
    """(Re)write REPORT.md from the section3.json already in ``results_dir``."""
    results_dir = Path(results_dir or ROOT / "results")
    figures_dir = Path(figures_dir or ROOT / "figures")
    source = results_dir / "section3.json"
    if not source.exists():
        raise FileNotFoundError(f"{source} not found: run `python -m pchip reproduce` first")
    data = json.loads(source.read_text())
    path = results_dir / "REPORT.md"
    write_text(path, report.render(data, figures.zoom_thresholds(), figures_dir, results_dir))
    readme = ROOT / "README.md"
    if data.get("scale") == "full" and results_dir == ROOT / "results" and readme.exists():
        write_text(readme, report.replace_block(readme.read_text(), "results", report.readme_summary(data)))
    return path
