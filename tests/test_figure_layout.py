"""Every print figure is laid out for print: no text on another text or on a drawn line, every
font at least 7 pt at the figure's stated print width, fonts embedded in the committed PDFs.

The overlap check draws a figure with matplotlib's own renderer and records, while it draws,
every visible non-empty text (tick labels, axis labels, titles, annotations, texts, legend
texts and titles, suptitle/supxlabel) with its window extent, and every line of an axes
(``ax.lines``: curves, steps, axvline/axhline, markers) as its path in display coordinates.
Recording during the draw sees exactly what is drawn (only the ticks inside the view, the 3-D
axes' projected lines and tick labels) without re-implementing matplotlib's rules.
"""
from __future__ import annotations

import re
import zlib
from pathlib import Path
from unittest import mock

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

from pchip import camera  # noqa: E402
from pchip.study import artefacts, camera_figures, figures, paths, render  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIGURES_DIR = ROOT / "figures"

# the figures are drawn once per module (a module fixture): one worker runs this file
pytestmark = pytest.mark.xdist_group("test_figure_layout")

#: The smallest font of a print figure, in points at its print width.
MIN_FONT_PT = 7.0

_NO_MARKER = (None, "None", "none", "", " ")

#: The resolution the checks draw at: the one the figures are saved at (tick locators of 3-D
#: axes depend on it).
DPI = matplotlib.rc_params_from_file(figures.STYLE, use_default_template=False)["savefig.dpi"]


# --- the checker ------------------------------------------------------------------

def drawn_artists(fig, dpi=DPI):
    """Draw ``fig`` at ``dpi`` (by default the one it is saved at) and return ``(texts, lines, renderer)``: ``texts`` a list of
    ``(Text, Bbox)`` (visible, non-empty, as drawn), ``lines`` a list of ``(Line2D, vertices,
    markers, marker_half_px, clip)`` in display coordinates (``vertices`` the drawn path, None
    where the line style is none; ``markers`` the marker centres or None; ``clip`` a Bbox or None)."""
    texts, lines, seen = [], [], set()
    data_lines = {id(line) for ax in fig.axes for line in ax.lines}
    text_draw, line_draw = Text.draw, Line2D.draw

    def record_text(self, renderer):
        text_draw(self, renderer)
        if id(self) not in seen and self.get_visible() and self.get_text().strip():
            seen.add(id(self))
            texts.append((self, self.get_window_extent(renderer)))

    def record_line(self, renderer):
        line_draw(self, renderer)
        if id(self) in data_lines and self.get_visible():
            lines.append(_line_geometry(self, fig.dpi))

    fig.set_dpi(dpi)
    # drawn as it is saved: in the figures' style (the 3-D axes' tick locators read its font size)
    with (plt.style.context(figures.drawing_style()), mock.patch.object(Text, "draw", record_text),
          mock.patch.object(Line2D, "draw", record_line)):
        fig.canvas.draw()
    return texts, lines, fig.canvas.get_renderer()


def _line_geometry(line, dpi):
    transform = line.get_transform()
    vertices = None
    if line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() > 0:
        vertices = transform.transform(np.asarray(line.get_path().vertices, dtype=float))
    markers, half = None, 0.0
    if line.get_marker() not in _NO_MARKER:
        centres = transform.transform(np.asarray(line.get_xydata(), dtype=float))
        every = line.get_markevery()
        if isinstance(every, (int, np.integer)) and not isinstance(every, bool):
            centres = centres[::every]
        elif isinstance(every, slice):
            centres = centres[every]
        elif isinstance(every, (list, tuple, np.ndarray)) and len(every) and not isinstance(every[0], float):
            centres = centres[np.asarray(every)]
        markers = centres
        half = (line.get_markersize() + line.get_markeredgewidth()) / 2 * dpi / 72
    clip = line.get_clip_box() if line.get_clip_on() else None
    return line, vertices, markers, half, (Bbox(clip.get_points()) if clip is not None else None)


def _intersection(a, b):
    """The intersection of two Bboxes, or None where it has no area."""
    x0, y0 = max(a.x0, b.x0), max(a.y0, b.y0)
    x1, y1 = min(a.x1, b.x1), min(a.y1, b.y1)
    return Bbox([[x0, y0], [x1, y1]]) if x1 > x0 and y1 > y0 else None


def segments_cross_box(vertices, box):
    """Whether the polyline ``vertices`` (n x 2, non-finite points break it) meets ``box``."""
    p, q = vertices[:-1], vertices[1:]
    ok = np.isfinite(p).all(axis=1) & np.isfinite(q).all(axis=1)
    p, q = p[ok], q[ok]
    if not len(p):
        return False
    # the segment's bounding box must overlap the box ...
    near = ((np.minimum(p[:, 0], q[:, 0]) <= box.x1) & (np.maximum(p[:, 0], q[:, 0]) >= box.x0)
            & (np.minimum(p[:, 1], q[:, 1]) <= box.y1) & (np.maximum(p[:, 1], q[:, 1]) >= box.y0))
    p, q = p[near], q[near]
    if not len(p):
        return False
    # ... and the box's corners must not all lie strictly on one side of the segment's line
    d = q - p
    corners = np.array([[box.x0, box.y0], [box.x0, box.y1], [box.x1, box.y0], [box.x1, box.y1]])
    side = d[:, None, 0] * (corners[None, :, 1] - p[:, None, 1]) - d[:, None, 1] * (corners[None, :, 0] - p[:, None, 0])
    return bool(np.any(~(np.all(side > 0, axis=1) | np.all(side < 0, axis=1))))


def _describe(text):
    return repr(text.get_text()[:40])


def overlaps(fig):
    """Every overlap in ``fig``: a list of strings, one per pair of overlapping texts and per
    text that a line's path or markers cross.  Empty: the figure is clean."""
    texts, lines, _ = drawn_artists(fig)
    found = []
    for i, (a, box_a) in enumerate(texts):
        for b, box_b in texts[i + 1:]:
            if _intersection(box_a, box_b) is not None:
                found.append(f"text {_describe(a)} overlaps text {_describe(b)}")
    for text, box in texts:
        for line, vertices, markers, half, clip in lines:
            region = box if clip is None else _intersection(box, clip)
            if region is None:
                continue
            hit = vertices is not None and segments_cross_box(vertices, region)
            if not hit and markers is not None:
                m = markers[np.isfinite(markers).all(axis=1)]
                hit = bool(np.any((m[:, 0] + half > region.x0) & (m[:, 0] - half < region.x1)
                                  & (m[:, 1] + half > region.y0) & (m[:, 1] - half < region.y1)))
            if hit:
                found.append(f"line {line.get_label()!r} crosses text {_describe(text)}")
    return found


def small_fonts(fig):
    """The drawn texts smaller than :data:`MIN_FONT_PT`, as strings."""
    texts, _, _ = drawn_artists(fig)
    return [f"{_describe(t)} at {t.get_fontsize():g} pt" for t, _ in texts if t.get_fontsize() < MIN_FONT_PT]


# --- the figures ----------------------------------------------------------------

def _camera(name, fps):
    return lambda: camera_figures.plot(camera.CameraPath(camera.example_keyframes(name)), fps)


def _study(name):
    def make():
        results = paths.results(ROOT)
        if name == "study_solvers":
            return figures.solvers_in_use(artefacts.load(results, "solvers_in_use")["data"]["portable"])
        splits = artefacts.error_split.splits(results)
        return figures.ulp_histogram(splits) if name == "study_ulp_histogram" else figures.error_vs_conditioning(splits)
    return make


#: Every print figure: its committed stem, how to draw it, and its stated print width (inches).
PRINT_FIGURES = {
    **{name: ((lambda make=make: make()[0]), figures.PRINT_WIDTH[name]) for name, make in figures.FIGURES.items()},
    **{name: (_study(name), figures.PRINT_WIDTH[name])
       for name in ("study_ulp_histogram", "study_error_vs_conditioning", "study_solvers")},
    **{f"camera_{name}": (_camera(name, fps), camera_figures.PRINT_WIDTH) for name, fps in render.CAMERA_EXAMPLES.items()},
}


@pytest.fixture(scope="module", params=sorted(PRINT_FIGURES))
def drawn(request):
    make, width = PRINT_FIGURES[request.param]
    fig = make()
    yield request.param, fig, width
    plt.close(fig)


def test_no_text_overlaps_a_text_or_a_line(drawn):
    name, fig, _ = drawn
    assert overlaps(fig) == [], name


def test_every_font_is_at_least_7_pt(drawn):
    name, fig, _ = drawn
    assert small_fonts(fig) == [], name


def test_each_figure_is_drawn_at_its_stated_print_width(drawn):
    name, fig, width = drawn
    assert width in (figures.COLUMN, figures.DOUBLE), name
    assert fig.get_figwidth() == pytest.approx(width), name


@pytest.mark.parametrize("name", sorted(PRINT_FIGURES))
def test_committed_png_and_pdf_have_the_print_width(name):
    from PIL import Image
    png, pdf = FIGURES_DIR / f"{name}.png", FIGURES_DIR / f"{name}.pdf"
    if not png.exists():
        pytest.skip("figures/ not generated yet")
    width = PRINT_FIGURES[name][1]
    assert Image.open(png).size[0] == round(width * DPI), name
    box = re.search(rb"/MediaBox\s*\[\s*([-\d.]+)\s+[-\d.]+\s+([-\d.]+)", pdf.read_bytes())
    assert float(box.group(2)) - float(box.group(1)) == pytest.approx(width * 72), name


def test_every_print_figure_states_its_width_in_its_docstring():
    for function in (figures.path_figure, figures.fig4, figures.fig5, figures.fig6, figures.ulp_histogram,
                     figures.error_vs_conditioning, figures.solvers_in_use, camera_figures.plot):
        assert re.search(r"\b(3\.5|7\.2) in\b", function.__doc__), function.__name__


# --- the checker can fail -----------------------------------------------------------

def _plain_figure():
    fig, ax = plt.subplots(figsize=(3.5, 2.5))
    return fig, ax


def test_checker_reports_a_text_on_a_line():
    fig, ax = _plain_figure()
    ax.plot([0, 1], [0, 1], label="diagonal")
    ax.text(0.5, 0.5, "on the line", ha="center", va="center")
    found = overlaps(fig)
    plt.close(fig)
    assert any("'diagonal' crosses text 'on the line'" in f for f in found), found


def test_checker_reports_two_texts_on_top_of_each_other():
    fig, ax = _plain_figure()
    ax.set_xlim(0, 10)
    ax.text(5, 0.9, "first text")
    ax.text(5.2, 0.9, "second text")
    found = overlaps(fig)
    plt.close(fig)
    assert found == ["text 'first text' overlaps text 'second text'"], found


def test_checker_reports_a_step_curve_on_log_axes_and_an_axvline():
    fig, ax = _plain_figure()
    x = np.logspace(-3, 3, 50)
    ax.step(x, 1.0 / (1.0 + x), where="post", label="steps")
    ax.axvline(1e-2, label="vertical")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # a text where the curve is horizontal between two steps (no vertex inside the text)
    ax.text(1e-1, 0.9, "on the steps", va="center", ha="center")
    ax.text(1e-2, 1e-3, "on the vline", va="center", ha="center")
    found = overlaps(fig)
    plt.close(fig)
    assert any("'steps' crosses text 'on the steps'" in f for f in found), found
    assert any("'vertical' crosses text 'on the vline'" in f for f in found), found


def test_checker_reports_a_legend_on_a_curve_and_markers():
    fig, ax = _plain_figure()
    ax.plot([0, 1], [1, 1], "o", label="dots")
    ax.text(0.0, 1.0, "on a marker", ha="left", va="bottom")
    ax.set_ylim(0, 2)
    found = overlaps(fig)
    plt.close(fig)
    assert any("'dots' crosses text 'on a marker'" in f for f in found), found


def test_checker_passes_a_clean_figure_and_ignores_hidden_and_empty_texts():
    fig, ax = _plain_figure()
    ax.plot([0, 1], [0, 1], label="diagonal")
    ax.text(0.1, 0.8, "clear of it")
    ax.text(0.5, 0.5, "hidden", visible=False)
    ax.text(0.5, 0.5, "")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title("clean")
    fig.tight_layout()
    found = overlaps(fig)
    plt.close(fig)
    assert found == [], found


def test_checker_reports_tick_labels_that_run_together_and_small_fonts():
    fig, ax = _plain_figure()
    ax.set_xlim(0, 1e6)
    ax.set_xticks(np.linspace(0, 1e6, 30))
    ax.ticklabel_format(style="plain")
    ax.text(0.5, 0.5, "tiny", fontsize=5)
    found = overlaps(fig)
    small = small_fonts(fig)
    plt.close(fig)
    assert any(f.startswith("text '") and "overlaps text" in f for f in found), found
    assert "'tiny' at 5 pt" in small


# --- fonts embedded in the committed PDFs ---------------------------------------------

_OBJECT = re.compile(rb"(\d+)\s+(\d+)\s+obj\b(.*?)\bendobj", re.S)


def _stream(body):
    """The decoded stream of an object body (Flate or none), or None."""
    m = re.search(rb"stream\r?\n", body)
    if m is None:
        return None
    raw = body[m.end():body.rfind(b"endstream")]
    return zlib.decompress(raw) if b"/FlateDecode" in body[:m.start()] else raw


def pdf_objects(data):
    """{object number: dictionary text} of a PDF, the objects of object streams included."""
    objects = {}
    for m in _OBJECT.finditer(data):
        number, body = int(m.group(1)), m.group(3)
        objects[number] = body.split(b"stream", 1)[0] if b"stream" in body else body
        if re.search(rb"/Type\s*/ObjStm\b", objects[number]):
            content = _stream(body)
            first = int(re.search(rb"/First\s+(\d+)", objects[number]).group(1))
            header = [int(v) for v in content[:first].split()]
            pairs = list(zip(header[::2], header[1::2]))
            for k, (inner, offset) in enumerate(pairs):
                end = pairs[k + 1][1] if k + 1 < len(pairs) else len(content) - first
                objects[inner] = content[first + offset:first + end]
    return objects


def unembedded_fonts(data):
    """The fonts of a PDF that do not embed a TrueType program: a list of strings."""
    objects = pdf_objects(data)
    problems, fonts = [], 0
    for number, body in objects.items():
        if not re.search(rb"/Type\s*/Font\b", body):
            continue
        fonts += 1
        subtype = re.search(rb"/Subtype\s*/(\w+)", body).group(1).decode()
        name = re.search(rb"/BaseFont\s*/([^\s/<>\[\]]+)", body)
        label = f"font {number} ({subtype}, {name.group(1).decode() if name else '?'})"
        if subtype == "Type3":
            problems.append(f"{label}: a Type 3 font")
        elif subtype == "Type0":
            continue                                   # its descendant font carries the descriptor
        else:
            ref = re.search(rb"/FontDescriptor\s+(\d+)\s+\d+\s+R", body)
            if ref is None:
                problems.append(f"{label}: no FontDescriptor (not embedded)")
            elif not re.search(rb"/FontFile2\s+\d+\s+\d+\s+R", objects.get(int(ref.group(1)), b"")):
                problems.append(f"{label}: its FontDescriptor has no FontFile2")
    if fonts == 0:
        problems.append("no font at all")
    return problems


@pytest.mark.parametrize("pdf", sorted(FIGURES_DIR.glob("*.pdf")), ids=lambda p: p.name)
def test_committed_pdfs_embed_their_fonts_as_truetype(pdf):
    assert unembedded_fonts(pdf.read_bytes()) == [], pdf.name


def test_the_font_check_fails_on_type3_fonts(tmp_path):
    fig, ax = _plain_figure()
    ax.set_title(r"type 3 $\alpha$")
    with plt.style.context(figures.STYLE), matplotlib.rc_context({"pdf.fonttype": 3}):
        fig.savefig(tmp_path / "t3.pdf")
    plt.close(fig)
    problems = unembedded_fonts((tmp_path / "t3.pdf").read_bytes())
    assert problems and all("Type 3" in p for p in problems), problems


# --- --style: another look for every figure, the default untouched ------------------------

def _pngs(folder):
    return sorted(Path(folder).glob("*.png"))


def test_figures_with_a_style_redraw_figures_that_differ_from_the_default(tmp_path, capsys):
    from pchip import cli
    from pchip.study import compare
    assert cli.main(["figures", "--style", "ggplot", "--out", str(tmp_path)]) == 0
    drawn = _pngs(tmp_path / "figures")
    assert [p.name for p in drawn] == sorted(f"{name}.png" for name in figures.FIGURES)
    for png in drawn:
        assert not compare.images_match(FIGURES_DIR / png.name, png), png.name
    assert figures.drawing_style() == [figures.STYLE]            # nothing left behind


def test_camera_plot_takes_a_style_file(tmp_path):
    from pchip import cli
    from pchip.study import compare
    style = tmp_path / "dark.mplstyle"
    style.write_text('axes.facecolor: "#dddddd"   # a comment\nlines.linewidth: 3\n')
    png = tmp_path / "fly.png"
    assert cli.main(["camera", "flythrough", "--fps", "24", "-o", str(tmp_path / "f.csv"),
                     "--plot", str(png), "--style", str(style)]) == 0
    assert png.exists() and png.with_suffix(".pdf").exists()
    assert not compare.images_match(FIGURES_DIR / "camera_flythrough.png", png)


def test_render_passes_the_style_to_its_worker_processes(tmp_path):
    from pchip.study import compare
    style = tmp_path / "big.mplstyle"
    style.write_text("axes.facecolor: yellow\n")
    steps = [s for s in render.STEPS if s.name in ("error-split figures", "solvers figure")]
    written = render.run_steps(steps, ROOT, tmp_path, parallel=True, style=str(style))
    pngs = [p for p in written if p.suffix == ".png"]
    assert len(pngs) == 3
    for png in pngs:
        assert not compare.images_match(FIGURES_DIR / png.name, png), png.name


@pytest.mark.parametrize("style, says", [
    ("nosuchstyle", "unknown style 'nosuchstyle'"),
    ("missing.mplstyle", "cannot read the style file missing.mplstyle: no such file"),
    ("BAD", "is not a Matplotlib setting"),
])
@pytest.mark.parametrize("command", ["figures", "render", "camera"])
def test_a_bad_style_is_refused_in_one_line_and_nothing_is_written(tmp_path, capsys, command, style, says):
    from pchip import cli
    if style == "BAD":
        style = str(tmp_path / "bad.mplstyle")
        Path(style).write_text("axes.facecolr: red\n")
    out = tmp_path / "out"
    args = {"figures": ["figures", "--out", str(out)], "render": ["render", "--from", str(ROOT), "--out", str(out)],
            "camera": ["camera", "flythrough", "-o", str(out / "f.csv"), "--plot", str(out / "p.png")]}[command]
    with pytest.raises(SystemExit) as refused:
        cli.main(args + ["--style", style])
    assert refused.value.code == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert lines[0].startswith("usage: ") and ": error: argument --style: " in lines[-1], lines
    assert sum(": error: " in line for line in lines) == 1 and says in lines[-1], lines
    assert not out.exists()
