"""Comparing a fresh run with the committed one: numbers exactly, images within a tolerance.

The portable numbers (the portable artefacts' JSON and NPZ files, ``REPORT.md``) are the same bits on
every machine and are compared exactly.  A few figures plot data computed
with NumPy's exp and log (LPCHIP, Figs. 4-6 and the camera's zoom), whose
last bits depend on the CPU, so their pixels may move slightly from machine
to machine: images are compared by the RMS of their pixel differences
(``matplotlib.testing.compare``'s measure, 0-255 per channel), within
:data:`IMAGE_TOLERANCE`; Figs. 1-3, drawn from arithmetic alone, must be
byte-identical (:data:`EXACT_FIGURES`).  A PDF is judged with its PNG: where
the PNG moved within the tolerance, the PDF must still be a PDF with the same
number of pages.  The machine files (``machine.json``, ``machine.md``,
``timing.json``, ``solvers_in_use_machine.json``) describe the machine that
ran: they must exist (and the JSON ones parse), their contents are only reported.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

__all__ = ["IMAGE_TOLERANCE", "EXACT_FIGURES", "MACHINE_FILES", "image_rms", "images_match", "compare_trees"]

#: The largest RMS pixel difference (0-255) at which two drawings count as the same figure.
IMAGE_TOLERANCE = 1.0

#: Figures whose data are IEEE arithmetic only: the same bytes on every machine.
EXACT_FIGURES = ("fig1", "fig2", "fig3")

#: Files that describe the machine of the run (reported, never compared).
MACHINE_FILES = ("results/machine.json", "results/machine.md", "results/timing.json",
                 "results/solvers_in_use_machine.json")


def _frames(path):
    from PIL import Image, ImageSequence
    with Image.open(path) as image:
        return [np.asarray(frame.convert("RGB"), dtype=np.int16) for frame in ImageSequence.Iterator(image)]


def image_rms(a, b):
    """The RMS pixel difference of two images (PNG, or GIF frame by frame, the worst frame);
    infinite when their sizes or frame counts differ."""
    from matplotlib.testing.compare import calculate_rms
    fa, fb = _frames(a), _frames(b)
    if len(fa) != len(fb) or any(x.shape != y.shape for x, y in zip(fa, fb)):
        return float("inf")
    return max(float(calculate_rms(x, y)) for x, y in zip(fa, fb))


def _tolerance(name):
    return 0.0 if Path(name).stem in EXACT_FIGURES else IMAGE_TOLERANCE


def images_match(a, b, name=None):
    """True when the images at ``a`` and ``b`` are byte-identical, or within the
    tolerance of the figure ``name`` (default: ``a``'s file name)."""
    a, b = Path(a), Path(b)
    if a.read_bytes() == b.read_bytes():
        return True
    tolerance = _tolerance(name or a.name)
    try:
        return tolerance > 0 and image_rms(a, b) <= tolerance
    except OSError:                       # not an image (or not a readable one): no match
        return False


def _pdf_pages(path):
    data = Path(path).read_bytes()
    return data.count(b"/Type /Page\n") + data.count(b"/Type /Page ") + data.count(b"/Type /Page>") \
        if data.startswith(b"%PDF") else -1


def _json_differences(a, b, where=""):
    if type(a) is not type(b):
        return [f"{where or '/'}: {a!r} != {b!r}"]
    if isinstance(a, dict):
        out = []
        for key in sorted(set(a) | set(b), key=str):
            if key not in a or key not in b:
                out.append(f"{where}/{key}: only in {'fresh' if key not in a else 'committed'}")
            else:
                out += _json_differences(a[key], b[key], f"{where}/{key}")
        return out
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} entries != {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in _json_differences(x, y, f"{where}/{i}")]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def compare_trees(committed, fresh, names):
    """Rows (file, kind, status, detail) comparing ``committed``/name with ``fresh``/name.

    status is "same", "within tolerance", "DIFFERS", "MISSING" or "machine"
    (machine files, reported only).
    """
    rows = []
    for name in names:
        a, b = Path(committed) / name, Path(fresh) / name
        if not a.exists() or not b.exists():
            rows.append((name, "file", "MISSING", "committed" if not a.exists() else "fresh"))
            continue
        suffix = a.suffix.lower()
        parsed = {}
        if suffix == ".json":
            for side, path in (("committed", a), ("fresh", b)):
                try:
                    parsed[side] = json.loads(path.read_text())
                except (ValueError, UnicodeDecodeError) as exc:
                    parsed[side] = exc
            bad = [side for side, v in parsed.items() if isinstance(v, Exception)]
            if bad:
                rows.append((name, "numbers", "DIFFERS", f"not valid JSON ({', '.join(bad)})"))
                continue
        if name in MACHINE_FILES:
            rows.append((name, "machine", "machine", "reported only"))
            continue
        if suffix == ".json":
            diff = _json_differences(parsed["committed"], parsed["fresh"])
            rows.append((name, "numbers", "same" if not diff else "DIFFERS",
                         "" if not diff else f"{len(diff)} values, first {diff[0]}"))
        elif suffix in (".png", ".gif"):
            if a.read_bytes() == b.read_bytes():
                rows.append((name, "image", "same", ""))
            else:
                try:
                    rms = image_rms(a, b)
                except OSError:                                  # not an image at all
                    rms = float("inf")
                tol = _tolerance(name)
                rows.append((name, "image", "within tolerance" if 0 < tol and rms <= tol else "DIFFERS",
                             f"RMS {rms:.3g} (tolerance {tol:g})"))
        elif suffix == ".pdf":
            # A PDF is judged with its PNG: the same drawing, where the PNG's
            # data moved within the tolerance its vectors moved too.
            same = a.read_bytes() == b.read_bytes()
            pa, pb = a.with_suffix(".png"), b.with_suffix(".png")
            png_moved = pa.exists() and pb.exists() and pa.read_bytes() != pb.read_bytes() \
                and images_match(pa, pb, pa.name)
            pages_ok = _pdf_pages(a) > 0 and _pdf_pages(a) == _pdf_pages(b)
            status = "same" if same else ("within tolerance" if png_moved and pages_ok else "DIFFERS")
            rows.append((name, "vector", status, "" if same else f"judged with {pa.name}"))
        else:
            same = a.read_bytes() == b.read_bytes()
            rows.append((name, "text", "same" if same else "DIFFERS", ""))
    return rows
