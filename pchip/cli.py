"""The command line: ``python -m pchip {reproduce,report,figures,shard,camera} ...``.

This is the only module that talks to the user.  The modules below it raise
``ValueError`` or ``OSError`` with a clear message; here they become one line
on stderr and a non-zero exit status, never a traceback.  Arguments are
checked by argparse ``type=`` callables, every file is written through
:mod:`pchip.study.publish` (atomically), and every default location comes
from :mod:`pchip.study.paths`.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from . import __version__

__all__ = ["build_parser", "main"]

DESCRIPTION = """\
Reproduce Fridenfalk (2014), "A Solution to Inverse Interpolation in Computer
Graphics", and use its inverse PCHIP.

commands:
  reproduce   run every experiment of Section III and draw Figures 1-6
              (OUT/results and OUT/figures; --quick for a run of about a minute,
              written to build/quick unless --out is given)
  report      rewrite OUT/results/REPORT.md from the section3.json there
  figures     draw Figures 1-6 only (OUT/figures/fig1.png ... fig6.pdf)
  camera      sample a keyframed target camera at a frame rate (CSV, plots)
  shard       root selection and robustness counts on every local JAX device
              (the billion-sample scale-out; GPUs or many CPU devices)

OUT is the current directory unless --out DIR is given.
Run "python -m pchip COMMAND --help" for the options of a command.
"""


# --- argument types (argparse reports their ValueError as a usage error) ------

def positive_int(text):
    """An integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


def positive_float(text):
    """A finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive finite number, got {text!r}")
    return value


# --- commands ------------------------------------------------------------------

def _reproduce(args):
    from .study import reproduce
    scale = "quick" if args.quick else "full"
    for path in reproduce.run(scale, args.out, progress=not args.no_progress):
        print(path)


def _report(args):
    from .study import reproduce
    for path in reproduce.render_report(args.out):
        print(path)


def _figures(args):
    from .study import figures, paths
    out = paths.figures(paths.DEFAULT_OUT if args.out is None else args.out)
    out.mkdir(parents=True, exist_ok=True)
    for path in figures.write_all(out):
        print(path)


def _shard(args):
    from .study import sharded
    result = sharded.counts(args.distribution, args.samples, seed=args.seed, batch=args.batch)
    print(json.dumps(result, indent=1))


def _camera(args):
    from . import camera
    from .study import publish
    path = camera.CameraPath(camera.load_keyframes(args.keys))
    text = camera.frames_csv(path, args.fps)
    # Check every destination before writing any, so a bad one writes nothing.
    destinations = [args.output, args.plot and Path(args.plot).with_suffix(".png"), args.animate]
    for target in filter(None, destinations):
        publish.check_writable(target)
    if args.output:
        publish.write_text(args.output, text)
    else:
        sys.stdout.write(text)
    if args.plot or args.animate:
        from .study import camera_figures, figures
        if args.plot:
            figures.save(camera_figures.plot(path, args.fps), Path(args.plot).with_suffix(""))
        if args.animate:
            camera_figures.animate(path, args.fps, args.animate)


def build_parser():
    parser = argparse.ArgumentParser(prog="python -m pchip", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"pchip {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("reproduce", help="every experiment and figure of the paper",
                       description="Run the Section III experiments (root selection, robustness, "
                                   "hypotheses, error split, timing) and draw every figure.")
    p.add_argument("--quick", action="store_true",
                   help="smaller samples (1e5-1e6 cases, 1e7 timed calls): about a minute; "
                        "written to build/quick unless --out is given")
    p.add_argument("--out", metavar="DIR", type=Path,
                   help="write DIR/results and DIR/figures (default: the current directory)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=_reproduce)

    p = sub.add_parser("report", help="rewrite REPORT.md from section3.json",
                       description="Render OUT/results/REPORT.md from an existing "
                                   "OUT/results/section3.json (no experiment is rerun).")
    p.add_argument("--out", metavar="DIR", type=Path,
                   help="use DIR/results and DIR/figures (default: the current directory)")
    p.set_defaults(func=_report)

    p = sub.add_parser("figures", help="draw Figures 1-6 (PNG and PDF)",
                       description="Draw fig1..fig6 as .png and .pdf into OUT/figures.")
    p.add_argument("--out", metavar="DIR", type=Path,
                   help="write DIR/figures (default: the current directory)")
    p.set_defaults(func=_figures)

    p = sub.add_parser("shard", help="Section III counts sharded over all local JAX devices",
                       description="Root-selection percentages and robustness counts of Eq. (26), "
                                   "drawn with jax.random on every local device (shard_map) and summed. "
                                   "For several CPU devices set "
                                   "XLA_FLAGS=--xla_force_host_platform_device_count=N.")
    p.add_argument("--samples", type=positive_int, default=1_000_000_000, help="cases (default 1e9)")
    p.add_argument("--distribution", choices=("unordered", "increasing"), default="unordered")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--batch", type=positive_int, default=1 << 20, help="cases per device per step")
    p.set_defaults(func=_shard)

    p = sub.add_parser("camera", help="sample a keyframed camera path at a frame rate",
                       description="Read KEYS.json, invert the time channel by inverse PCHIP and write "
                                   "one CSV row per frame; optionally plot the path.")
    p.add_argument("keys", metavar="KEYS.json", help='{"keyframes": [{"time": s, "position": [x, y, z], '
                                                     '"target": [x, y, z], "roll": deg, "scale": s}, ...]}')
    p.add_argument("--fps", type=positive_float, default=24.0, help="frames per second (default 24)")
    p.add_argument("-o", "--output", metavar="FRAMES.csv", help="write the frames here (default: stdout)")
    p.add_argument("--plot", metavar="PATH.png", help="also draw the path, time warp and zoom speed "
                                                       "(PATH.png and PATH.pdf)")
    p.add_argument("--animate", metavar="ZOOM.gif", help="also write a GIF of the zoom (scale channel)")
    p.set_defaults(func=_camera)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        args.func(args)
        sys.stdout.flush()
    except (ValueError, OSError) as exc:
        if isinstance(exc, BrokenPipeError):
            # The reader (| head) went away: stop quietly, as other tools do.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 1
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return 0
