"""Figures 1-6 of the paper, reconstructed from their captions.

The paper's figures are not in its text, only their captions and the
descriptions of Section I; the data below are our choice, made so that each
figure shows exactly what its caption claims (tests/test_figures.py asserts
each claim on the plotted data).  Every function returns ``(fig, data)``.

* Figs. 1-3: two breakpoint sets, each a planar path whose horizontal and
  vertical coordinates are interpolated separately over the key index u
  (the paper's "separate interpolation along the horizontal axis"), by the
  regular (left), harmonic (middle) and harmonic + monotonic (right) rules.
* Fig. 4: regular cubic Hermite (dotted) versus LPCHIP (solid) through six
  breakpoints of 3.146^x, x = 0..5, with the experienced zoom speed
  d log10(y)/dx beside it.
* Fig. 5: PCHIP (dotted) versus LPCHIP (solid) in a dynamic zoom whose
  exponent rate changes from key to key; the point (2, 10^2) labelled.
* Fig. 6: PCHIP versus LPCHIP for 10^(16x), x = 0..16; points (4, 10^64)
  and (16, 10^256) labelled.
"""
from __future__ import annotations

from contextlib import contextmanager
from importlib import resources
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import numpy as np  # noqa: E402

from ..spline import Spline  # noqa: E402
from .publish import replacing  # noqa: E402

__all__ = ["STYLE", "drawing_style", "extra_style", "check_style", "COLUMN", "DOUBLE", "PRINT_WIDTH", "COLOURS", "FIGURES", "BREAKPOINTS", "excursion", "path_figure",
           "fig4", "fig5", "fig6", "save", "write_all", "ulp_histogram", "error_vs_conditioning",
           "ULP_FLOOR", "METHOD_LABELS", "METHOD_STYLES"]

#: The figures' matplotlib style (package data).
STYLE = str(resources.files(__package__) / "pchip.mplstyle")

#: Styles applied on top of :data:`STYLE` (innermost :func:`extra_style` last); empty by default.
_EXTRA_STYLES: list = []


def drawing_style():
    """The styles every figure is drawn and saved in: :data:`STYLE`, then any given to
    :func:`extra_style` (a list for ``plt.style.context``)."""
    return [STYLE, *_EXTRA_STYLES]


def check_style(style):
    """``style`` if Matplotlib can use it, else ValueError: a style name (``ggplot``; those of
    scienceplots, ``ieee`` or ``nature``, where it is installed), a dotted ``package.style``
    name, or the path of a readable .mplstyle file whose every line Matplotlib understands."""
    import matplotlib.style as mstyle
    text = str(style)
    if text not in mstyle.available and "/" not in text and not text.endswith(".mplstyle"):
        try:
            import scienceplots  # noqa: F401   registers its styles (science, ieee, nature, ...)
        except ImportError:
            pass
    if text in mstyle.available:
        return text
    path = Path(text).expanduser()
    if path.is_file():
        try:
            lines = path.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"cannot read the style file {text}: {getattr(exc, 'strerror', None) or exc}") from None
        _check_style_lines(text, lines)
        return str(path)
    if "/" in text or text.endswith(".mplstyle"):
        reason = "it is a folder" if path.is_dir() else "no such file"
        raise ValueError(f"cannot read the style file {text}: {reason}")
    if "." in text:
        try:                                   # a style of an installed package, "package.style"
            with plt.style.context(text):
                pass
            return text
        except Exception:                      # noqa: BLE001  whatever the package raises: not a style
            pass
    examples = ", ".join(n for n in ("ggplot", "classic", "grayscale") if n in mstyle.available)
    raise ValueError(f"unknown style {text!r}: give a Matplotlib style name (e.g. {examples}; scienceplots' "
                     "ieee, nature and science once it is installed) or the path of a .mplstyle file")


def _check_style_lines(name, lines):
    """ValueError unless every setting of a .mplstyle file is a known rcParam with a valid value
    (Matplotlib itself only logs a bad line and goes on)."""
    checked = matplotlib.RcParams()
    for number, line in enumerate(lines, 1):
        quoted, kept = False, []
        for c in line:                      # a comment starts at a # outside quotes, as in matplotlibrc
            if c == '"':
                quoted = not quoted
            elif c == "#" and not quoted:
                break
            kept.append(c)
        setting = "".join(kept).strip()
        if not setting:
            continue
        key, colon, value = setting.partition(":")
        key, value = key.strip(), value.strip().strip('"')
        if not colon or key not in matplotlib.rcParams:
            raise ValueError(f"{name}, line {number}: {setting!r} is not a Matplotlib setting")
        try:
            checked[key] = value
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{name}, line {number}: bad value for {key}: {exc}") from None


@contextmanager
def extra_style(style):
    """Within this block every figure is drawn and saved with ``style`` (a style name or a
    .mplstyle path, see :func:`check_style`) on top of :data:`STYLE`; None: the project style only.
    A figure's print width stays its own: only the look changes."""
    if style is None:
        yield
        return
    _EXTRA_STYLES.append(check_style(style))
    try:
        yield
    finally:
        _EXTRA_STYLES.pop()


RULES = (("regular", "Regular"), ("harmonic", "Harmonic"), ("monotone", "Harmonic and monotonic"))
COLOURS = ("#1f5fa8", "#c0392b")

#: Print widths (inches): one journal column, and the full width of a two-column page.
COLUMN = 3.5
DOUBLE = 7.2

#: The print width of every figure (by the stem of its file in figures/); each is drawn at
#: exactly this width, every font at least 7 pt there (tests/test_figure_layout.py).
PRINT_WIDTH = {
    "fig1": DOUBLE, "fig2": DOUBLE, "fig3": DOUBLE,          # three panels side by side
    "fig4": DOUBLE, "fig5": DOUBLE, "fig6": DOUBLE,          # value and zoom speed side by side
    "study_ulp_histogram": DOUBLE,                           # two distributions side by side
    "study_error_vs_conditioning": DOUBLE,                   # four methods side by side
    "study_solvers": DOUBLE,                                 # long solver names and a wide log axis
}
SAMPLES_PER_SEGMENT = 200

#: Figs. 1-3: two breakpoint sets each, as (horizontal, vertical) keys.
BREAKPOINTS = {
    # Fig. 1: the regular rule overshoots between the 2nd and 3rd keys.
    1: (([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.2, 1.3, 1.45, 2.2]),
        ([0.0, 1.1, 2.0, 3.2, 4.0], [3.8, 2.3, 2.2, 2.1, 1.0])),
    # Fig. 2: neighbouring differences change sign; harmonic alone fails.
    2: (([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 0.2, 1.6, 1.4]),
        ([0.0, 1.0, 2.2, 3.0, 4.0], [-1.0, -0.2, -1.2, -0.4, -1.3])),
    # Fig. 3: increasing keys, 2nd slightly below 3rd; regular still overshoots.
    3: (([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.5, 1.6, 1.8, 3.0]),
        ([0.0, 1.0, 2.0, 3.0, 4.0], [-1.0, 0.5, 0.62, 0.8, 1.6])),
}

#: Where each of Figs. 1-3 has room for its legend (first panel).
LEGEND_LOC = {1: "lower right", 2: "upper left", 3: "upper left"}

#: Fig. 5: log10 of the breakpoints of the dynamic zoom (x = 0..5).
DYNAMIC_ZOOM_LOG10 = [0.0, 0.5, 2.0, 2.5, 5.0, 5.5]


def _dense(n_keys):
    return np.linspace(0.0, n_keys - 1.0, SAMPLES_PER_SEGMENT * (n_keys - 1) + 1)


def excursion(curve, keys, u):
    """Per segment, how far ``curve(u)`` leaves the range of its two keys (0 if never).

    ``u`` are the parameters (key k at u = k) where the curve was evaluated.
    """
    keys = np.asarray(keys, dtype=float)
    k = np.minimum(np.floor(u).astype(int), keys.size - 2)
    lo = np.minimum(keys[k], keys[k + 1])
    hi = np.maximum(keys[k], keys[k + 1])
    out = np.maximum(np.maximum(lo - curve, curve - hi), 0.0)
    return np.array([out[k == j].max() for j in range(keys.size - 1)])


def path_figure(number):
    """Figs. 1-3: both breakpoint sets under the three tangent rules.

    Drawn at 7.2 in (:data:`DOUBLE`, a two-column page's full width): three panels side by side."""
    sets = BREAKPOINTS[number]
    data = {"sets": []}
    with plt.style.context(drawing_style()):
        fig, axes = plt.subplots(1, 3, figsize=(DOUBLE, 2.3), sharex=True, sharey=True,
                                 layout="constrained")
        for i, (hx, vy) in enumerate(sets):
            u = _dense(len(hx))
            entry = {"horizontal": np.array(hx), "vertical": np.array(vy), "u": u}
            for ax, (rule, title) in zip(axes, RULES):
                px, py = Spline(hx, tangents=rule, paper_thresholds=True)(u), Spline(vy, tangents=rule, paper_thresholds=True)(u)
                entry[rule] = (px, py)
                ax.plot(px, py, color=COLOURS[i], label=f"set {i + 1}")
                ax.plot(hx, vy, "o", color=COLOURS[i], markerfacecolor="white",
                        markeredgewidth=1.0, zorder=3)
                ax.set_title(title)
            data["sets"].append(entry)
        for ax in axes:
            ax.set_xlabel("horizontal position")
        axes[0].set_ylabel("vertical position")
        axes[0].legend(loc=LEGEND_LOC[number])
    return fig, data


def _zoom_figure(x_keys, y_keys, dotted, dotted_label, points, title, figsize=(DOUBLE, 2.6),
                 yticks=None, speed_log=False):
    """Value (log axis) and experienced zoom speed of a dotted curve vs LPCHIP."""
    u = _dense(len(y_keys))
    lp = Spline(y_keys, log=True, paper_thresholds=True)
    curves = {"LPCHIP": lp(u), dotted_label: dotted(u)}
    x = np.interp(u, np.arange(len(x_keys)), x_keys)
    data = {"x": x, "x_keys": np.asarray(x_keys), "y_keys": np.asarray(y_keys), "curves": curves,
            "speed": {}}
    with plt.style.context(drawing_style()):
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=figsize, layout="constrained")
        for name, y, style in ((dotted_label, curves[dotted_label], ":"), ("LPCHIP", curves["LPCHIP"], "-")):
            colour = COLOURS[0] if name == "LPCHIP" else COLOURS[1]
            with np.errstate(all="ignore"):
                logy = np.where(y > 0, np.log10(np.where(y > 0, y, 1.0)), np.nan)
            speed = np.gradient(logy, x)
            data["speed"][name] = speed
            ax.plot(x, y, style, color=colour, label=name, linewidth=1.6 if style == ":" else 1.3)
            # a dotted line on near-vertical spikes reads as a picket fence: thin and solid here
            ax2.plot(x, speed, "-", color=colour, label=name, linewidth=0.7 if style == ":" else 1.3,
                     alpha=0.8 if style == ":" else 1.0)
        ax.plot(x_keys, y_keys, "o", color="black", markerfacecolor="white", markeredgewidth=0.9,
                zorder=3, label="breakpoints")
        ax.set_yscale("log")
        for px, py, text in points:
            ax.annotate(text, (px, py), xytext=(6, -10), textcoords="offset points", fontsize=7)
            ax.plot([px], [py], "o", color="black", markersize=3.5, zorder=4)
        ax.set_title(title)
        if yticks is not None:
            ax.set_yticks(yticks)
            ax.minorticks_off()
        if speed_log:
            ax2.set_yscale("log")
            ax2.set_ylim(0.5, 1e4)
        ax.set_xlabel("x")
        ax.set_ylabel("zoom (log scale)")
        ax.legend(loc="upper left")
        ax2.set_xlabel("x")
        ax2.set_ylabel(r"zoom speed $d\,\log_{10}(\mathrm{zoom})/dx$")
        ax2.set_title("experienced zoom speed")
        ax2.legend(loc="best")
    return fig, data


def fig4(base=3.146):
    """Regular cubic Hermite (dotted) vs LPCHIP (solid), six breakpoints base^x.

    Drawn at 7.2 in (:data:`DOUBLE`): the value and the experienced zoom speed side by side."""
    x_keys = np.arange(6.0)
    y_keys = base ** x_keys
    regular = Spline(y_keys, tangents="regular", paper_thresholds=True)
    return _zoom_figure(x_keys, y_keys, regular, "regular", [],
                        f"regular vs LPCHIP, six breakpoints {base}$^x$")


def fig5():
    """PCHIP (dotted) vs LPCHIP (solid) in a dynamic exponential zoom.

    Drawn at 7.2 in (:data:`DOUBLE`): the value and the experienced zoom speed side by side."""
    x_keys = np.arange(float(len(DYNAMIC_ZOOM_LOG10)))
    y_keys = 10.0 ** np.array(DYNAMIC_ZOOM_LOG10)
    return _zoom_figure(x_keys, y_keys, Spline(y_keys, paper_thresholds=True), "PCHIP", [(2.0, 1e2, r"(2, 10$^2$)")],
                        "PCHIP vs LPCHIP, dynamic exponential zoom")


def fig6():
    """PCHIP vs LPCHIP for 10^(16x), x = 0..16 (values up to 10^256).

    Drawn at 7.2 in (:data:`DOUBLE`): the value and the experienced zoom speed side by side."""
    x_keys = np.arange(17.0)
    y_keys = 10.0 ** (16.0 * x_keys)
    return _zoom_figure(x_keys, y_keys, Spline(y_keys, paper_thresholds=True), "PCHIP",
                        [(4.0, 1e64, r"(4, 10$^{64}$)"), (16.0, 1e256, r"(16, 10$^{256}$)")],
                        r"PCHIP vs LPCHIP, large-scale zoom 10$^{16x}$",
                        yticks=[1e0, 1e64, 1e128, 1e192, 1e256], speed_log=True)


FIGURES = {
    "fig1": lambda: path_figure(1),
    "fig2": lambda: path_figure(2),
    "fig3": lambda: path_figure(3),
    "fig4": fig4,
    "fig5": fig5,
    "fig6": fig6,
}


#: No dates, no versions: the same figure gives the same bytes.
_METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "ModDate": None, "Producer": None,
                                               "Creator": None}}


def draw_into(fig, path, ext, style=None):
    """Write ``fig`` deterministically into ``path`` (a temporary file of the caller) as ``ext``
    (``style``: one drawn on top of the project's, as in :func:`extra_style`)."""
    with extra_style(style), plt.style.context(drawing_style()):
        fig.savefig(path, format=ext, metadata=_METADATA[ext])


def save(fig, stem):
    """Write ``stem``.png and ``stem``.pdf deterministically (no dates), atomically."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    written = []
    try:
        for ext in ("png", "pdf"):
            with replacing(stem.with_suffix("." + ext), suffix="." + ext) as tmp:
                draw_into(fig, tmp, ext)
            written.append(stem.with_suffix("." + ext))
    finally:
        plt.close(fig)
    return written


def write_all(out_dir, progress=False):
    """Regenerate fig1..fig6 (.png and .pdf) in ``out_dir``; returns the paths."""
    out = []
    items = list(FIGURES.items())
    if progress:
        from tqdm.auto import tqdm
        items = tqdm(items, desc="figures", leave=False)
    for name, make in items:
        fig, _ = make()
        out += save(fig, Path(out_dir) / name)
    return out


# --- Figures of the accuracy study (results/REPORT.md) -------------------------

METHOD_LABELS = {"analytic": "paper: analytic (Poly3)", "newton": "paper: Newton",
                 "fast": "this project: fast", "accurate": "this project: accurate"}
METHOD_STYLES = {"analytic": ("#c0392b", "-"), "newton": ("#e67e22", "--"),
                 "fast": ("#1f5fa8", "-."), "accurate": ("#27ae60", ":")}


#: Errors below this (in ulps) are drawn at it on the log axis.
ULP_FLOOR = 1e-3


def ulp_histogram(splits):
    """Cumulative distribution of |t - t*| in ulps (exact), per method and distribution.

    The vertical line at 0.5 ulp separates the correctly rounded results.  Each method's
    largest error (per distribution) is in its legend label, below the panels: inside them
    any text would sit on the curves or the 0.5-ulp line.  Drawn at 7.2 in (:data:`DOUBLE`):
    one panel per distribution, side by side.
    """
    largest = {m: " / ".join(f"{np.max(split['arrays'][m]):.3g}" for split in splits.values())
               for m in METHOD_STYLES}
    with plt.style.context(drawing_style()):
        fig, axes = plt.subplots(1, len(splits), figsize=(DOUBLE, 3.1), sharey=True, layout="constrained")
        for k, (ax, (dist, split)) in enumerate(zip(np.atleast_1d(axes), splits.items())):
            # the 0.5-ulp line first and light, so that no curve hides behind it
            ax.axvline(0.5, color="0.55", linewidth=0.6, linestyle="--", zorder=0)
            for m, (colour, style) in METHOD_STYLES.items():
                ulps = np.sort(split["arrays"][m])
                frac = 1.0 - np.arange(ulps.size) / ulps.size
                ax.step(np.maximum(ulps, ULP_FLOOR), frac, style, color=colour, where="post",
                        label=f"{METHOD_LABELS[m]}: {largest[m]}" if k == 0 else None, linewidth=1.4)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlim(ULP_FLOOR, None)
            ax.set_title(f"{dist} inputs ({split['samples']} cases)")
            ax.set_xlabel(r"error $|t - t^*|$ in ulps of $t^*$")
        np.atleast_1d(axes)[0].set_ylabel("fraction of cases with error >= x")
        fig.legend(loc="outside lower center", ncol=2, columnspacing=3.0,
                   title=f"after each method: its largest error in ulps ({' / '.join(splits)} inputs)\n"
                         r"dashed: 0.5 ulp (correctly rounded at or left of it); errors below $10^{-3}$ "
                         r"drawn at $10^{-3}$", title_fontsize=7)
    return fig


def error_vs_conditioning(splits, distribution="unordered"):
    """Each method's error against the ulp condition number of the inverse.

    Drawn at 7.2 in (:data:`DOUBLE`): one panel per method, four side by side."""
    split = splits[distribution]
    cond = split["arrays"]["condition"]
    with plt.style.context(drawing_style()):
        fig, axes = plt.subplots(1, 4, figsize=(DOUBLE, 2.3), sharex=True, sharey=True, layout="constrained")
        for ax, (m, (colour, _)) in zip(axes, METHOD_STYLES.items()):
            err = np.maximum(split["arrays"][m], 0.1)
            ax.loglog(cond, err, ".", color=colour, markersize=1.5, alpha=0.5, rasterized=True)
            ax.axhline(1.0, color="black", linewidth=0.6)
            ax.set_title(METHOD_LABELS[m])
            ax.xaxis.set_major_locator(mticker.LogLocator(base=10.0, numticks=4))
            ax.xaxis.set_minor_locator(mticker.NullLocator())
            ax.yaxis.set_minor_locator(mticker.NullLocator())
        axes[0].set_ylabel("error in ulps (0 drawn at 0.1)")
        fig.supxlabel("condition number in ulps: how many ulps of t one ulp of y moves the exact root, "
                      "ulp(y) / (P'(t*) ulp(t*))", fontsize=7)
    return fig


SOLVER_SET_COLOURS = {"random": "#1f5fa8", "increasing": "#27ae60", "adversarial": "#c0392b"}
SOLVER_ERROR_RANGE = (1e-2, 1e18)


def solvers_in_use(rows):
    """The solvers-in-use study (:mod:`pchip.study.solvers`): per solver, the median,
    99th percentile and maximum error in ulps of t*, one colour per input set,
    with each set's failure share.  ``rows``: {set: {solver: row}}.

    Drawn at 7.2 in (:data:`DOUBLE`): the solvers' names and a 20-decade log axis need the
    full width of the page."""
    sets = list(rows)
    names = list(rows[sets[0]])
    lo, hi = SOLVER_ERROR_RANGE
    with plt.style.context(drawing_style()):
        fig, ax = plt.subplots(figsize=(DOUBLE, 0.34 * len(names) + 1.4), layout="constrained")
        for k, name in enumerate(names):
            for j, s in enumerate(sets):
                r = rows[s][name]
                y = k + (j - 1) * 0.25
                colour = SOLVER_SET_COLOURS.get(s, "black")
                values = [r["median_ulps"], r["q99_ulps"], r["max_ulps"]]
                if values[0] is None:
                    continue
                v = np.clip(np.array(values, dtype=float), lo, hi)
                ax.plot([v[0], v[2]], [y, y], "-", color=colour, linewidth=0.8)
                ax.plot(v[0], y, "o", color=colour, markersize=3.5, label=f"{s}: median" if k == 0 else None)
                ax.plot(v[1], y, "|", color=colour, markersize=7, label=f"{s}: 99th pct" if k == 0 else None)
                ax.plot(v[2], y, ">" if values[2] > hi else "x", color=colour, markersize=4,
                        label=f"{s}: max" if k == 0 else None)
                if r["failures_pct"] > 0:
                    ax.annotate(f"{r['failures_pct']:.1f} % fail", (hi, y), xytext=(6, 0),
                                textcoords="offset points", va="center", color=colour)
        ax.axvline(0.5, color="black", linewidth=0.6)
        ax.axvline(1.0, color="black", linewidth=0.6, linestyle=":")
        ax.set_xscale("log")
        # room right of 1e18 for the off-scale markers and the failure shares, inside the axes
        ax.set_xlim(lo, hi * 1e4)
        ax.set_xticks([10.0 ** k for k in range(-2, 19, 4)])
        ax.xaxis.set_minor_locator(mticker.NullLocator())
        ax.axvspan(hi, hi * 1e4, color="0.95", zorder=0)
        ax.set_yticks(range(len(names)), names)
        ax.set_ylim(len(names) - 0.5, -0.5)
        ax.set_xlabel(r"error $|t - t^*|$ in ulps of $t^*$ (lines: 0.5 and 1 ulp; clipped to the axis, "
                      r"$\triangleright$ beyond it)")
        fig.legend(loc="outside lower center", ncol=3)
    return fig
