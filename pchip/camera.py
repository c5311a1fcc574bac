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
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .spline import Spline

__all__ = ["MAX_FRAMES", "HEADER", "EXAMPLES", "Keyframes", "parse_keyframes", "load_keyframes", "example_keyframes",
           "CameraPath", "FrameTimeWarning", "VELOCITY_HEADER", "frames_csv", "zoom_speeds", "keyframes_from"]

#: The most frames one call samples (a CSV of 10^7 rows is about 2 GB).
MAX_FRAMES = 10_000_000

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


class FrameTimeWarning(UserWarning):
    """Frame times that double precision cannot tell apart (key times far from 0 for the frame rate)."""


def _number(value, what):
    if isinstance(value, bool):
        raise ValueError(f"{what} must be a number, got the boolean {json.dumps(value)}")
    if not isinstance(value, (int, float)):
        raise ValueError(f"{what} must be a number, got {json.dumps(value, default=str)[:40]}")
    try:
        value = float(value)
    except OverflowError:
        raise ValueError(f"{what} must be finite, got an integer of {len(str(value))} digits") from None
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
        raise ValueError(f"key times must strictly increase: keyframe {i + 1} ({float(times[i + 1])!r}) "
                         f"is not after keyframe {i} ({float(times[i])!r})")
    return Keyframes(times, np.array(positions), np.array(targets), np.array(rolls), np.array(scales))


def _decode(text, name):
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{name} is not valid JSON: {exc.msg} (line {exc.lineno})") from None
    except (RecursionError, ValueError) as exc:      # nesting too deep, an integer too long
        raise ValueError(f"{name} cannot be read: {str(exc).split(';')[0]}") from None
    try:
        return parse_keyframes(data)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def load_keyframes(path):
    """Read and validate KEYS.json; raises ValueError with a one-line reason."""
    try:
        text = Path(path).read_text()
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise ValueError(f"cannot read {path}: {reason[:1].lower() + reason[1:]}") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path} is not a text file") from None
    return _decode(text, path)


def keyframes_from(name_or_path):
    """The keyframes of a key file, or of a shipped example named without a path
    (``"flythrough"``), so the examples work from any directory."""
    if str(name_or_path) in EXAMPLES and not Path(name_or_path).exists():
        return example_keyframes(str(name_or_path))
    if not Path(name_or_path).exists():
        raise ValueError(f"cannot read {name_or_path}: no such file, nor a shipped example "
                         f"({', '.join(EXAMPLES)})")
    return load_keyframes(name_or_path)


#: The example key files shipped with the package (``pchip/examples/NAME.json``).
EXAMPLES = ("flythrough", "zoom_1e-16_to_1e26")


def example_keyframes(name):
    """The keyframes of a shipped example (one of :data:`EXAMPLES`), read as package data."""
    if name not in EXAMPLES:
        raise ValueError(f"no example {name!r}; the examples are {', '.join(EXAMPLES)}")
    text = (resources.files(__package__) / "examples" / f"{name}.json").read_text()
    return _decode(text, f"{name}.json")


class CameraPath:
    """The interpolated camera: channels as :class:`pchip.Spline` over u."""

    def __init__(self, keys: Keyframes):
        self.keys = keys
        channels = {"time": keys.times, "position": keys.positions, "target": keys.targets,
                    "roll": keys.rolls, "scale": keys.scales}   # position, target: three curves at once, (n, 3)
        for name, values in channels.items():
            try:
                setattr(self, name, Spline(values, log=name == "scale"))
            except ValueError as exc:
                raise ValueError(f"the {name} keys: {exc}") from None

    def frame_times(self, fps, max_frames=MAX_FRAMES):
        """T_k = t_first + k / fps for every k with T_k <= t_last (ValueError
        beyond ``max_frames`` frames, before anything is allocated).  A T_k
        that rounding puts at most 4 ulps beyond t_last is the last frame, at t_last."""
        fps = float(fps)
        if not (math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a positive number, got {fps!r}")
        t0, t1 = float(self.keys.times[0]), float(self.keys.times[-1])
        with np.errstate(over="ignore"):
            span = (t1 - t0) * fps * (1 + 1e-12)
        if not span < max_frames:       # also an infinite span
            raise ValueError(f"{fps:g} fps over {t1 - t0:g} s is more than {max_frames} frames "
                             "(the limit is --max-frames)")
        count = int(math.floor(span)) + 1
        slack = 4 * np.spacing(max(abs(t0), abs(t1)))
        while count > 1 and t0 + (count - 1) / fps > t1 + slack:
            count -= 1
        k = np.arange(count)
        T = np.minimum(t0 + k / fps, t1)
        repeated = np.flatnonzero(np.diff(T) <= 0)
        if repeated.size:
            i = int(repeated[0])
            warnings.warn(FrameTimeWarning(
                f"{repeated.size} of {count} frame times repeat the one before (first: frames {i} and {i + 1}, "
                f"both at {float(T[i])!r} s): at times near {max(abs(t0), abs(t1)):.3g} s a double's step is "
                f"{np.spacing(max(abs(t0), abs(t1))):.3g} s, too coarse for 1/{fps:g} s; "
                f"shift the key times to start near 0"), stacklevel=2)
        return k, T

    def sample(self, T):
        """Channels at frame times T: dict of arrays (u, position (n, 3), ...)."""
        u = self.time.inverse(np.asarray(T, dtype=float))
        return {
            "u": u,
            "position": self.position(u),
            "target": self.target(u),
            "roll": self.roll(u),
            "scale": self.scale(u),
        }

    def velocity(self, u):
        """The camera's velocity dposition/dT at u, (n, 3): position'(u) / time'(u).  Where the
        time channel is flat (its end tangents are 0 in the paper's rule) the limit
        position''(u) / time''(u) (both first derivatives vanish there), or 0."""
        dp, dt = self.position(u, 1), self.time(u, 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = dp / dt[..., None]
            limit = self.position(u, 2) / self.time(u, 2)[..., None]
        limit = np.where(np.isfinite(limit), limit, 0.0)
        # time'(u) at a flat end comes back as rounding noise of its terms, not 0: read it as 0
        steps = np.diff(self.keys.times)
        flat = np.abs(dt) <= 64 * np.finfo(float).eps * float(np.max(np.abs(steps)))
        return np.where(flat[..., None], limit, ratio)

    def frames(self, fps, max_frames=MAX_FRAMES):
        """(frame numbers, times, channels) for every frame at ``fps``."""
        k, T = self.frame_times(fps, max_frames)
        return k, T, self.sample(T)


#: The extra columns of ``frames_csv(..., velocity=True)``.
VELOCITY_HEADER = ("velocity_x", "velocity_y", "velocity_z")


def frames_csv(path: CameraPath, fps, max_frames=MAX_FRAMES, velocity=False):
    """The CSV text of every frame (header of :data:`HEADER`, then :data:`VELOCITY_HEADER` with
    ``velocity``: the position's derivative in time, from the curves' derivatives, in units per second)."""
    k, T, ch = path.frames(fps, max_frames)
    v = path.velocity(ch["u"]) if velocity else None
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(HEADER + (VELOCITY_HEADER if velocity else ()))
    for i in range(k.size):
        w.writerow([int(k[i]), repr(float(T[i])), repr(float(ch["u"][i])),
                    *(repr(float(x)) for x in ch["position"][i]),
                    *(repr(float(x)) for x in ch["target"][i]),
                    repr(float(ch["roll"][i])), repr(float(ch["scale"][i])),
                    *((repr(float(x)) for x in v[i]) if velocity else ())])
    return buf.getvalue()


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
