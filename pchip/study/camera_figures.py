"""Figures of the camera application: the path, its time warp and zoom speed, and a GIF of a zoom.

Drawn by ``python -m pchip camera --plot/--animate`` and by ``reproduce``
(``figures/camera_*``), in the study's style.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from ..camera import zoom_speeds
from .figures import COLOURS, DOUBLE, drawing_style
from .publish import replacing

__all__ = ["plot", "animate", "LANDMARKS", "PRINT_WIDTH"]

#: The print width (inches) of :func:`plot`'s figure: the full width of a two-column page.
PRINT_WIDTH = DOUBLE


def plot(path, fps):
    """Path in 3D with the keys, the time warp u(T), and the zoom speeds (a figure).

    Drawn at 7.2 in (:data:`PRINT_WIDTH`, a two-column page's full width): three panels side
    by side.  For a path whose scale never changes (a flythrough) the third panel shows the
    camera's speed |d position / dT| instead: there is no zoom to show, and the speed is what
    the viewer experiences of the time warp (where the camera rushes between two keys close
    in time, where it slows down), which the u(T) panel beside it does not show."""
    k, T, ch = path.frames(fps)
    keys = path.keys
    speeds = zoom_speeds(keys, T, ch["u"])
    with plt.style.context(drawing_style()):
        fig = plt.figure(figsize=(PRINT_WIDTH, 2.7), layout="constrained")
        fig.get_layout_engine().set(wspace=0.08)    # a gap for the 3-D panel's z label
        ax = fig.add_subplot(1, 3, 1, projection="3d")
        p = ch["position"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=COLOURS[0], label="camera")
        ax.plot(*ch["target"].T, color=COLOURS[1], linestyle="--", marker="x", markevery=[0, -1],
                label="target")
        ax.scatter(*keys.positions.T, color="black", s=10, label="keys")
        ax.set_title("path and keys")
        for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y"), (ax.zaxis, "z")):
            axis.set_major_locator(mticker.MaxNLocator(3))     # few ticks: a small panel seen at a slant
            axis.set_label_text(name)
            axis.labelpad = -6 if name == "z" else -4    # z's label sits right of the panel, by the next one
        ax.tick_params(pad=-2)
        ax.set_box_aspect(None, zoom=0.85)   # room inside the panel for the axis labels
        ax.legend(loc="upper left", bbox_to_anchor=(-0.08, 1.02), handlelength=1.6)
        ax2 = fig.add_subplot(1, 3, 2)
        ax2.plot(T, ch["u"], color=COLOURS[0])
        ax2.plot(keys.times, np.arange(keys.times.size), "o", color="black", markerfacecolor="white")
        ax2.set_xlabel("time T (s)")
        ax2.set_ylabel("key parameter u")
        ax2.set_title("time warp u(T)")
        ax3 = fig.add_subplot(1, 3, 3)
        ax3.set_xlabel("time T (s)")
        if np.ptp(keys.scales) == 0:
            speed = np.linalg.norm(path.velocity(ch["u"]), axis=1)
            at_keys = np.linalg.norm(path.velocity(np.arange(float(keys.times.size))), axis=1)
            ax3.plot(T, speed, color=COLOURS[0])
            ax3.plot(keys.times, at_keys, "o", color="black", markerfacecolor="white")
            ax3.set_ylim(0.0, None)
            ax3.set_ylabel("camera speed (units/s)")
            ax3.set_title("camera speed (constant scale)")
        else:
            for name, style in (("regular", ":"), ("PCHIP", "--"), ("LPCHIP", "-")):
                label = name + (" (gaps: scale <= 0)" if np.isnan(speeds[name]).any() else "")
                ax3.plot(T, speeds[name], style, label=label, linewidth=1.5)
            ax3.legend()
            ax3.set_ylabel(r"$d\,\log_{10}(\mathrm{scale})/dT$")
            ax3.set_title("experienced zoom speed")
    return fig


#: Landmark sizes (metres) drawn as labelled rings in the zoom animation.
LANDMARKS = {1e-15: "proton", 1e-10: "atom", 1e-5: "cell", 1.0: "person", 1.3e7: "Earth",
             3e11: "Earth orbit", 9.5e15: "light year", 1e21: "Milky Way", 8.8e26: "universe"}


def animate(path, fps, out_file, width_px=320, height_px=240, atomic=True):
    """Write a GIF of the zoom to ``out_file``: rings a decade apart at the
    current scale, and a log10 ruler of landmark sizes with the current view
    marked on it."""
    k, T, ch = path.frames(fps)
    scales = ch["scale"]
    lo, hi = np.floor(np.log10(scales.min())) - 1, np.ceil(np.log10(scales.max())) + 1
    decades = 10.0 ** np.arange(lo, hi + 1)
    dpi = 80
    fig = plt.figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi, facecolor="black")
    ax = fig.add_axes([0.2, 0.25, 0.6, 0.75])
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_aspect("equal")
    ax.axis("off")
    theta = np.linspace(0, 2 * np.pi, 97)
    rings = [ax.plot([], [], color="#aaaaaa", linewidth=0.7)[0] for _ in decades]
    ruler = fig.add_axes([0.05, 0.12, 0.9, 0.06], facecolor="black")
    ruler.set_xlim(lo, hi)
    ruler.set_ylim(0, 1)
    ruler.set_yticks([])
    for side in ("top", "right", "left"):
        ruler.spines[side].set_visible(False)
    ruler.spines["bottom"].set_color("white")
    ruler.tick_params(colors="white", labelsize=6)
    ruler.set_xticks(np.arange(lo + 1, hi, 5))
    ruler.set_xticklabels([f"1e{int(v)}" for v in np.arange(lo + 1, hi, 5)])
    for size, name in LANDMARKS.items():
        ruler.plot([np.log10(size)] * 2, [0, 0.6], color="#888888", linewidth=0.8)
        ruler.text(np.log10(size), 0.9, name, color="#cccccc", fontsize=5, rotation=30, ha="left",
                   family="DejaVu Sans")
    (marker,) = ruler.plot([], [], "v", color="#e74c3c", markersize=6)
    label = fig.text(0.5, 0.015, "", color="white", ha="center", fontsize=7, family="DejaVu Sans")

    def draw(i):
        s = scales[i]
        for line, size in zip(rings, decades):
            r = size / s * 0.5          # the view spans 2 * scale across
            visible = 0.02 < r < 1.4
            line.set_data(r * np.cos(theta) if visible else [], r * np.sin(theta) if visible else [])
        marker.set_data([np.log10(s)], [0.3])
        label.set_text(f"t = {T[i]:5.2f} s   view = 10^{np.log10(s):+.1f} m   (rings a decade apart)")
        return rings + [marker, label]

    anim = FuncAnimation(fig, draw, frames=k.size, blit=False)
    try:
        if atomic:
            with replacing(out_file, suffix=".gif") as tmp:
                anim.save(tmp, writer=PillowWriter(fps=fps))
        else:                                  # out_file is the caller's temporary file
            anim.save(out_file, writer=PillowWriter(fps=fps))
    finally:
        plt.close(fig)
    return Path(out_file)
