"""The paper's application: a keyframed target camera sampled at any frame rate.

A target camera (Section I) is a position, a look-at target and a roll about
the viewing axis, here with an optional positive ``scale`` (zoom) channel.
Keys stand at u = 0, 1, ..., n-1 as in the paper.  For a frame at time T:

1. the time channel, a monotone PCHIP of the key times, is inverted:
   u = time.inverse(T) (inverse PCHIP, the paper's problem, solved by the
   certified solver, so time(u) = T to within an ulp of u);
2. position, target and roll are the PCHIPs of their keys at u;
3. scale is the LPCHIP (exp of the PCHIP of log scale) at u, so that an
   exponential zoom has an even experienced speed (Figs. 4-6).

Key file (JSON)::

    {"keyframes": [{"time": 0.0, "position": [x, y, z], "target": [x, y, z],
                    "roll": 0.0, "scale": 1.0}, ...]}

``roll`` (degrees) defaults to 0 and ``scale`` to 1; either may be left out
of every key, but not of some keys only.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .spline import Spline

HEADER = ("frame", "time", "u", "position_x", "position_y", "position_z",
          "target_x", "target_y", "target_z", "roll", "scale")


@dataclass(frozen=True)
class Keyframes:
    """Validated key data: times (n,), positions (n, 3), targets (n, 3), rolls (n,), scales (n,)."""
    times: np.ndarray
    positions: np.ndarray
    targets: np.ndarray
    rolls: np.ndarray
    scales: np.ndarray


def _number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{what} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return value


def _vector(value, what):
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ValueError(f"{what} must be a list of 3 numbers, got {value!r}")
    return [_number(v, f"{what}[{i}]") for i, v in enumerate(value)]


def parse_keyframes(data):
    """Validate a decoded key file; raises ValueError naming the first problem."""
    if not isinstance(data, dict) or "keyframes" not in data:
        raise ValueError('the key file must be an object with a "keyframes" list')
    keys = data["keyframes"]
    if not isinstance(keys, list) or len(keys) < 2:
        raise ValueError('"keyframes" must be a list of at least 2 keys')
    times, positions, targets, rolls, scales = [], [], [], [], []
    has_roll = has_scale = None
    for i, key in enumerate(keys):
        where = f"keyframe {i}"
        if not isinstance(key, dict):
            raise ValueError(f"{where} must be an object")
        for field in ("time", "position", "target"):
            if field not in key:
                raise ValueError(f'{where} is missing "{field}"')
        unknown = set(key) - {"time", "position", "target", "roll", "scale"}
        if unknown:
            raise ValueError(f"{where} has unknown field(s): {', '.join(sorted(unknown))}")
        times.append(_number(key["time"], f"{where} time"))
        positions.append(_vector(key["position"], f"{where} position"))
        targets.append(_vector(key["target"], f"{where} target"))
        for field, flag in (("roll", has_roll), ("scale", has_scale)):
            present = field in key
            if flag is not None and flag != present:
                raise ValueError(f'"{field}" must be given in every keyframe or in none ({where})')
        has_roll, has_scale = "roll" in key, "scale" in key
        rolls.append(_number(key["roll"], f"{where} roll") if has_roll else 0.0)
        scale = _number(key["scale"], f"{where} scale") if has_scale else 1.0
        if scale <= 0:
            raise ValueError(f"{where} scale must be positive, got {scale!r}")
        scales.append(scale)
    times = np.array(times)
    bad = np.nonzero(np.diff(times) <= 0)[0]
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"key times must strictly increase: keyframe {i + 1} ({times[i + 1]!r}) "
                         f"is not after keyframe {i} ({times[i]!r})")
    return Keyframes(times, np.array(positions), np.array(targets), np.array(rolls), np.array(scales))


def load_keyframes(path):
    """Read and validate KEYS.json; raises ValueError with a one-line reason."""
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not valid JSON: {exc.msg} (line {exc.lineno})") from None
    return parse_keyframes(data)


class CameraPath:
    """The interpolated camera: channels as :class:`pchip.Spline` over u."""

    def __init__(self, keys: Keyframes):
        self.keys = keys
        self.time = Spline(keys.times)
        self.position = [Spline(keys.positions[:, j]) for j in range(3)]
        self.target = [Spline(keys.targets[:, j]) for j in range(3)]
        self.roll = Spline(keys.rolls)
        self.scale = Spline(keys.scales, log=True)

    def frame_times(self, fps):
        """T_k = t_first + k / fps for every k with T_k <= t_last."""
        fps = float(fps)
        if not (math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a positive number, got {fps!r}")
        t0, t1 = self.keys.times[0], self.keys.times[-1]
        count = int(math.floor((t1 - t0) * fps * (1 + 1e-12))) + 1
        k = np.arange(count)
        return k, np.minimum(t0 + k / fps, t1)

    def sample(self, T):
        """Channels at frame times T: dict of arrays (u, position (n, 3), ...)."""
        u = self.time.inverse(np.asarray(T, dtype=float))
        return {
            "u": u,
            "position": np.stack([s(u) for s in self.position], axis=-1),
            "target": np.stack([s(u) for s in self.target], axis=-1),
            "roll": self.roll(u),
            "scale": self.scale(u),
        }

    def frames(self, fps):
        """(frame numbers, times, channels) for every frame at ``fps``."""
        k, T = self.frame_times(fps)
        return k, T, self.sample(T)


def frames_csv(path: CameraPath, fps):
    """The CSV text of every frame (header of :data:`HEADER`)."""
    k, T, ch = path.frames(fps)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(HEADER)
    for i in range(k.size):
        w.writerow([int(k[i]), repr(float(T[i])), repr(float(ch["u"][i])),
                    *(repr(float(v)) for v in ch["position"][i]),
                    *(repr(float(v)) for v in ch["target"][i]),
                    repr(float(ch["roll"][i])), repr(float(ch["scale"][i]))])
    return buf.getvalue()


def _write_atomic(path, text):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def zoom_speeds(keys: Keyframes, T, u):
    """Experienced zoom speed d log10(scale) / dT for regular, PCHIP and LPCHIP zooms."""
    out = {}
    for name, spline in (("regular", Spline(keys.scales, tangents="regular")),
                         ("PCHIP", Spline(keys.scales)), ("LPCHIP", Spline(keys.scales, log=True))):
        s = spline(u)
        with np.errstate(all="ignore"):
            logs = np.where(s > 0, np.log10(np.where(s > 0, s, 1.0)), np.nan)
        out[name] = np.gradient(logs, T)
    return out


def plot(path: CameraPath, fps, out_file=None):
    """Path in 3D with the keys, the time warp u(T), and the zoom speeds."""
    import matplotlib.pyplot as plt
    from .figures import COLOURS, STYLE, save

    k, T, ch = path.frames(fps)
    keys = path.keys
    speeds = zoom_speeds(keys, T, ch["u"])
    with plt.style.context(STYLE):
        fig = plt.figure(figsize=(7.0, 2.6), layout="constrained")
        ax = fig.add_subplot(1, 3, 1, projection="3d")
        p = ch["position"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=COLOURS[0], label="camera")
        ax.plot(*ch["target"].T, color=COLOURS[1], linestyle="--", marker="x", markevery=[0, -1],
                label="target")
        ax.scatter(*keys.positions.T, color="black", s=10, label="keys")
        ax.set_title("path and keys")
        ax.legend(loc="upper left", fontsize=6)
        ax2 = fig.add_subplot(1, 3, 2)
        ax2.plot(T, ch["u"], color=COLOURS[0])
        ax2.plot(keys.times, np.arange(keys.times.size), "o", color="black", markerfacecolor="white")
        ax2.set_xlabel("time T (s)")
        ax2.set_ylabel("key parameter u")
        ax2.set_title("time warp u(T)")
        ax3 = fig.add_subplot(1, 3, 3)
        if np.ptp(keys.scales) == 0:
            ax3.text(0.5, 0.5, "constant scale:\nno zoom channel", ha="center", va="center",
                     transform=ax3.transAxes)
            ax3.set_xticks([])
            ax3.set_yticks([])
        else:
            for name, style in (("regular", ":"), ("PCHIP", "--"), ("LPCHIP", "-")):
                label = name + (" (gaps: scale <= 0)" if np.isnan(speeds[name]).any() else "")
                ax3.plot(T, speeds[name], style, label=label, linewidth=1.5)
            ax3.legend(fontsize=6)
            ax3.set_xlabel("time T (s)")
            ax3.set_ylabel(r"$d\,\log_{10}(\mathrm{scale})/dT$")
        ax3.set_title("experienced zoom speed")
    if out_file is not None:
        out_file = Path(out_file)
        save(fig, out_file.with_suffix(""))
    return fig


#: Landmark sizes (metres) drawn as labelled rings in the zoom animation.
LANDMARKS = {1e-15: "proton", 1e-10: "atom", 1e-5: "cell", 1.0: "person", 1.3e7: "Earth",
             3e11: "Earth orbit", 9.5e15: "light year", 1e21: "Milky Way", 8.8e26: "universe"}


def animate(path: CameraPath, fps, out_file, width_px=320, height_px=240):
    """A GIF of the zoom: rings a decade apart at the current scale, and a
    log10 ruler of landmark sizes with the current view marked on it."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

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
    out_file = Path(out_file)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=out_file.parent, suffix=".gif")
    os.close(fd)
    anim.save(tmp, writer=PillowWriter(fps=fps))
    os.replace(tmp, out_file)
    plt.close(fig)
    return out_file


def command(args):
    """``python -m pchip camera``: validate everything, then write."""
    from .cli import CommandError
    try:
        keys = load_keyframes(args.keys)
        path = CameraPath(keys)
        text = frames_csv(path, args.fps)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    for target in (args.output, args.plot):
        if target is not None and not Path(target).resolve().parent.is_dir():
            raise CommandError(f"cannot write {target}: no such directory")
    if args.output:
        _write_atomic(args.output, text)
    else:
        print(text, end="")
    if args.plot:
        plot(path, args.fps, args.plot)
    if getattr(args, "animate", None):
        animate(path, args.fps, args.animate)
