"""The command line: ``python -m pchip {reproduce,figures,camera} ...``.

Errors in the input are reported as one line on stderr with a non-zero exit
status, never as a traceback.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

DESCRIPTION = """\
Reproduce Fridenfalk (2014), "A Solution to Inverse Interpolation in Computer
Graphics", and use its inverse PCHIP.

commands:
  reproduce   run every experiment of Section III and draw Figures 1-6
              (results/ and figures/; --quick for a run of about a minute)
  figures     draw Figures 1-6 only (figures/fig1.png ... fig6.pdf)
  report      rewrite results/REPORT.md from the results/section3.json there
  camera      sample a keyframed target camera at a frame rate (CSV, plots)
  shard       root selection and robustness counts on every local JAX device
              (the billion-sample scale-out; GPUs or many CPU devices)

Run "python -m pchip COMMAND --help" for the options of a command.
"""


class CommandError(Exception):
    """A problem with the user's input, reported in one line."""


def _reproduce(args):
    from . import reproduce
    scale = "quick" if args.quick else "full"
    results = Path(args.out) / "results" if args.out else None
    figures = Path(args.out) / "figures" if args.out else None
    for path in reproduce.run(scale, results, figures, progress=not args.no_progress):
        print(path)


def _report(args):
    from . import reproduce
    results = Path(args.out) / "results" if args.out else None
    figures = Path(args.out) / "figures" if args.out else None
    try:
        print(reproduce.render_report(results, figures))
    except FileNotFoundError as exc:
        raise CommandError(str(exc)) from None


def _figures(args):
    from . import figures
    out = Path(args.out) if args.out else Path(__file__).resolve().parents[1] / "figures"
    for path in figures.write_all(out):
        print(path)


def _shard(args):
    import json
    from . import sharded
    if args.samples < 1:
        raise CommandError("--samples must be a positive integer")
    result = sharded.counts(args.distribution, args.samples, seed=args.seed, batch=args.batch)
    print(json.dumps(result, indent=1))


def _camera(args):
    from . import camera
    camera.command(args)


def build_parser():
    parser = argparse.ArgumentParser(prog="python -m pchip", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("reproduce", help="every experiment and figure of the paper",
                       description="Run the Section III experiments (root selection, robustness, "
                                   "hypotheses, error split, timing) and draw every figure.")
    p.add_argument("--quick", action="store_true",
                   help="smaller samples (1e5-1e6 cases, 1e7 timed calls): about a minute")
    p.add_argument("--out", metavar="DIR",
                   help="write DIR/results and DIR/figures instead of the repository's results/ and figures/")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=_reproduce)

    p = sub.add_parser("report", help="rewrite REPORT.md from section3.json",
                       description="Render results/REPORT.md from an existing results/section3.json "
                                   "(no experiment is rerun).")
    p.add_argument("--out", metavar="DIR", help="use DIR/results and DIR/figures")
    p.set_defaults(func=_report)

    p = sub.add_parser("figures", help="draw Figures 1-6 (PNG and PDF)",
                       description="Draw fig1..fig6 as .png and .pdf.")
    p.add_argument("--out", metavar="DIR", help="output directory (default: the repository's figures/)")
    p.set_defaults(func=_figures)

    p = sub.add_parser("shard", help="Section III counts sharded over all local JAX devices",
                       description="Root-selection percentages and robustness counts of Eq. (26), "
                                   "drawn with jax.random on every local device (shard_map) and summed. "
                                   "For several CPU devices set "
                                   "XLA_FLAGS=--xla_force_host_platform_device_count=N.")
    p.add_argument("--samples", type=int, default=1_000_000_000, help="cases (default 1e9)")
    p.add_argument("--distribution", choices=("unordered", "increasing"), default="unordered")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--batch", type=int, default=1 << 20, help="cases per device per step")
    p.set_defaults(func=_shard)

    p = sub.add_parser("camera", help="sample a keyframed camera path at a frame rate",
                       description="Read KEYS.json, invert the time channel by inverse PCHIP and write "
                                   "one CSV row per frame; optionally plot the path.")
    p.add_argument("keys", metavar="KEYS.json", help='{"keyframes": [{"time": s, "position": [x, y, z], '
                                                     '"target": [x, y, z], "roll": deg, "scale": s}, ...]}')
    p.add_argument("--fps", type=float, default=24.0, help="frames per second (default 24)")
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
    except CommandError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0
