"""The command line: ``python -m pchip {reproduce,render,report,figures,verify,readme,shard,camera,evaluate,exhaustive} ...``.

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
import signal
import sys
import threading
import time
import warnings
from pathlib import Path

from . import __version__

__all__ = ["build_parser", "main"]

DESCRIPTION = """\
Reproduce Fridenfalk (2014), "A Solution to Inverse Interpolation in Computer
Graphics", and use its inverse PCHIP.
"""

EPILOG = """\
OUT is the current directory unless --out DIR is given (a quick reproduce:
build/quick). Run "{prog} COMMAND --help" for the options of a command.
"""


def _program_name():
    """'pchip' for the console script, 'python -m pchip' for the module."""
    name = Path(sys.argv[0]).name if sys.argv and sys.argv[0] else ""
    return "python -m pchip" if name in ("", "__main__.py", "-c") else name


# --- argument types (argparse reports their ValueError as a usage error) ------

def bounded_int(low, high):
    """An argparse type: an integer in [low, high]."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"expected an integer from {low} to {high}, got {text!r}")
        return value
    return parse


def output_file(suffix=None, dash_is_stdout=False):
    """An argparse type: a file name to write (``suffix``: the extension it must have;
    ``dash_is_stdout``: "-" means standard output, given as None)."""
    def parse(text):
        if dash_is_stdout and text == "-":
            return None
        path = Path(text)
        if not text or not path.name or path.name in (".", ".."):
            raise argparse.ArgumentTypeError(f"expected a file name, got {text!r}")
        if suffix and path.suffix.lower() != suffix:
            raise argparse.ArgumentTypeError(f"expected a {suffix} file name, got {text!r}")
        return path
    return parse


def positive_float(text):
    """A finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan                      # not a number: the same message as for 0 or inf
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive finite number, got {text!r}")
    return value


def mpl_style(text):
    """An argparse type: a Matplotlib style drawn on top of the project's, a style name
    (``ggplot``) or the path of a readable .mplstyle file."""
    try:
        from .study.figures import check_style
    except ModuleNotFoundError as exc:
        raise argparse.ArgumentTypeError(_missing_extra("study", exc.name)) from None
    try:
        return check_style(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# --- commands ------------------------------------------------------------------

def _reproduce(args):
    from .study import reproduce
    if args.list:
        print(reproduce.steps_table())
        return
    scale = "quick" if args.quick else "full"
    for path in reproduce.run(scale, args.out, progress=not args.no_progress and sys.stderr.isatty(),
                              only=args.only):
        print(path)


def _render(args):
    from .study import render
    written = render.render(args.source, args.out, style=args.style)
    for path in written:
        print(path)
    if not written:
        print("everything rendered matches what is there (figures within their tolerance): nothing written",
              file=sys.stderr)


def _report(args):
    from .study import reproduce
    for path in reproduce.render_report(args.out):
        print(path)


def _figures(args):
    from .study import figures, reproduce
    with figures.extra_style(args.style):
        written = reproduce.figures_only(args.out)
    for path in written:
        print(path)
    if not written:
        print("every figure matches the one already there (within its tolerance): nothing written",
              file=sys.stderr)


def _verify(args):
    from .study import verify
    rows = verify.check(args.committed, args.fresh or args.out, regenerate=args.fresh is None,
                        progress=not args.no_progress and sys.stderr.isatty())
    print(verify.render_table(rows))
    if any(r[2] in verify.FAILING for r in rows):
        raise _Failed()


def _readme(args):
    from .study import reproduce
    written = reproduce.render_readme(args.out, required=True)
    for path in written:
        print(path)
    if not written:
        print("README.md already agrees with the results", file=sys.stderr)


def _shard(args):
    from .study import sharded
    result = sharded.counts(args.distribution, args.samples, seed=args.seed, batch=args.batch)
    print(json.dumps(result, indent=1))


def _camera(args):
    from . import camera
    from .study import publish
    if args.plot or args.animate:
        from .study import camera_figures, figures     # before writing anything: it needs the study extra
    keys = camera.keyframes_from(args.keys)
    try:
        path = camera.CameraPath(keys)
    except ValueError as exc:
        raise ValueError(f"{args.keys}: {exc}") from None
    text = camera.frames_csv(path, args.fps, args.max_frames, velocity=args.velocity)
    if args.output is None and sys.stdout is None:
        raise ValueError("standard output is closed: give -o FRAMES.csv")
    # All or nothing: every destination's temporary file is made before any drawing, and
    # none replaces its file unless all were written; the terminal gets the frames last.
    files = [(args.output, ".csv", lambda tmp: tmp.write_text(text))] if args.output else []
    if args.plot:
        with figures.extra_style(args.style):
            fig = camera_figures.plot(path, args.fps)
        files += [(args.plot, ".png", lambda tmp: figures.draw_into(fig, tmp, "png", style=args.style)),
                  (args.plot.with_suffix(".pdf"), ".pdf",
                   lambda tmp: figures.draw_into(fig, tmp, "pdf", style=args.style))]
    if args.animate:
        files.append((args.animate, ".gif", lambda tmp: camera_figures.animate(path, args.fps, tmp, atomic=False)))
    with publish.all_or_nothing([f[0] for f in files], [f[1] for f in files]) as temporaries:
        for (_, _, write), tmp in zip(files, temporaries):
            write(tmp)
    if args.plot:
        import matplotlib.pyplot as plt
        plt.close(fig)
    if not args.output:
        sys.stdout.write(text)


def _load_solver(spec):
    """The callable ``MODULE:FUNCTION`` names (FUNCTION may be dotted: Class.method);
    ValueError in one line for a bad spec, a module that does not import, a missing or
    non-callable name."""
    import importlib
    module_name, colon, function_name = spec.partition(":")
    if not colon or not module_name or not function_name or ":" in function_name:
        raise ValueError(f"expected MODULE:FUNCTION (for example mysolvers:bisect), got {spec!r}")
    try:
        obj = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise ValueError(f"cannot import module {module_name!r}: no module named {exc.name!r} "
                         "(run from the folder that holds it, or add that folder to PYTHONPATH)") from None
    except (Exception, SystemExit) as exc:      # noqa: BLE001 -- the user's module failed while importing
        raise ValueError(f"importing module {module_name!r} failed: {type(exc).__name__}: "
                         + " ".join(str(exc).split())) from None
    for part in function_name.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise ValueError(f"module {module_name!r} has no {function_name!r}") from None
    if not callable(obj):
        raise ValueError(f"{spec} is not callable (its type is {type(obj).__name__})")
    return obj


def _evaluate(args):
    from .study import evaluation, publish
    solver = _load_solver(args.solver)
    if args.plot:
        from .study import figures            # before the measurement: it needs the study extra
    result = evaluation.evaluate(solver, kind=args.kind, n=args.n, seed=args.seed, time_limit=args.time_limit,
                                 name=args.solver)
    print(result.table())
    if args.plot:
        fig = evaluation.comparison_figure(result, progress=sys.stderr.isatty())
        try:
            publish.make_folder(args.plot.parent)
            with publish.replacing(args.plot, suffix=".png") as tmp:
                figures.draw_into(fig, tmp, "png")
        finally:
            import matplotlib.pyplot as plt
            plt.close(fig)
        print(args.plot)


def _progress_line():
    """Progress for a log (stderr not a terminal): a line per finished shard, with the seconds since the start."""
    began = time.perf_counter()

    def report(name, done, total):
        print(f"exhaustive {name}: {done:,} of {total:,} values ({time.perf_counter() - began:.0f} s)",
              file=sys.stderr, flush=True)
    return report


def _exhaustive(args):
    from .study import exhaustive, exhaustive_bezier
    summary = exhaustive.run(args.out or Path("."), n_segments=args.segments,
                             values_per_segment=args.values_per_segment, scheduler=args.scheduler,
                             workers=args.workers, progress=True if sys.stderr.isatty() else _progress_line(),
                             workload=exhaustive_bezier.WORKLOADS[args.workload], backend=args.backend)
    fast = ("" if summary["fast_max_ulps"] is None else f"; fast within {summary['fast_max_ulps']} ulp(s) of them")
    ties = ("" if summary["double_rounding_ties"] is None else
            f"; {summary['double_rounding_ties']} float64 roots rounded to float32 wrong (double rounding)")
    print(f"{args.workload} through {args.backend}: {summary['values']:,} float32 values checked "
          f"({summary['engine']}): {summary['not_correctly_rounded']} not correctly rounded{fast}{ties}")
    print(Path(args.out or ".") / "exhaustive.json")
    if summary["not_correctly_rounded"] or summary["cross_check_disagreements"]:
        for bad in summary["first_failures"]:
            print(f"error: {args.workload} range {bad['segment']} (shard {bad['shard']}): input {bad['y']!r} "
                  f"gives {bad['accurate']!r}, the nearest float32 is {bad['nearest']!r}", file=sys.stderr)
        if summary["cross_check_disagreements"]:
            print(f"error: the filter and fractions disagree on {summary['cross_check_disagreements']} "
                  f"sampled values", file=sys.stderr)
        raise _Failed


#: The artefacts ``reproduce --only`` takes (pchip.study.artefacts.ARTEFACTS, listed here so that
#: --help needs no study import), and the exhaustive campaign.
_ARTEFACTS = ("root_selection", "robustness", "hypotheses", "error_split", "fig4_base", "solvers_in_use",
              "float32_solvers", "machine", "timing", "solvers_in_use_machine")
_CAMPAIGNS = ("exhaustive",)


def _artefact_name(text):
    if text not in _ARTEFACTS + _CAMPAIGNS:
        raise argparse.ArgumentTypeError(f"unknown artefact {text!r}: choose one of "
                                         f"{', '.join(_ARTEFACTS + _CAMPAIGNS)}")
    return text


def _out_option(parser, what):
    parser.add_argument("--out", metavar="DIR", type=Path, help=f"{what} (default: the current directory)")


def _style_option(parser, what):
    parser.add_argument("--style", metavar="STYLE", type=mpl_style,
                        help=f"draw {what} in the Matplotlib style STYLE, on top of the project's: a style name "
                             "(e.g. ggplot) or the path of a .mplstyle file (default: the project style alone, "
                             "as committed)")


def build_parser(prog=None):
    from .study.durations import stated         # package data only: the measured times the help states
    prog = prog or _program_name()
    parser = argparse.ArgumentParser(prog=prog, description=DESCRIPTION, epilog=EPILOG.format(prog=prog),
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"pchip {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands")
    parser.subcommands = sub.choices        # name -> parser: main() reports an error with its command's usage

    p = sub.add_parser("reproduce", help=f"every experiment of Section III and every figure "
                                         f"({stated('make reproduce')}; --quick: {stated('make quick')})",
                       description="Run the Section III experiments (root selection, robustness, "
                                   "hypotheses, error split, timing) and draw every figure.")
    p.add_argument("--quick", action="store_true",
                   help=f"smaller samples (1e5-1e6 cases, 1e7 timed calls): {stated('make quick')}; "
                        "written to build/quick unless --out is given")
    _out_option(p, "write DIR/results and DIR/figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument("--only", metavar="ARTEFACT", type=_artefact_name,
                   help="recompute one artefact (" + ", ".join(_ARTEFACTS) + "), keep the others in "
                        "OUT/results as they are, and render again what reads it; 'exhaustive': run the "
                        f"exhaustive float32 campaign, every run of `exhaustive` ({stated('make exhaustive')}; "
                        "shards kept "
                        "in OUT/build/exhaustive)")
    p.add_argument("--list", action="store_true", help="print the steps (what each reads and writes) and exit")
    p.set_defaults(func=_reproduce)

    p = sub.add_parser("render", help="every figure, REPORT.md, machine.md and README's block from the results",
                       description="Render every committed figure, results/REPORT.md, results/machine.md and "
                                   "README.md's generated block from the JSON and NPZ files in SOURCE/results, "
                                   f"without rerunning any experiment ({stated('render')}). A figure within its "
                                   "tolerance of the one already in OUT is kept.")
    p.add_argument("--from", dest="source", metavar="SOURCE", type=Path,
                   help="read SOURCE/results and SOURCE/README.md (default: the current directory)")
    p.add_argument("--out", metavar="DIR", type=Path,
                   help="write DIR/results, DIR/figures and DIR/README.md (default: SOURCE)")
    _style_option(p, "every figure")
    p.set_defaults(func=_render)

    p = sub.add_parser("report", help="rewrite REPORT.md and machine.md from the JSON results",
                       description="Render OUT/results/REPORT.md and machine.md from the artefacts in "
                                   "OUT/results (no experiment is rerun).")
    _out_option(p, "use DIR/results and DIR/figures")
    p.set_defaults(func=_report)

    p = sub.add_parser("figures", help="draw Figures 1-6 only (PNG and PDF)",
                       description="Draw fig1..fig6 as .png and .pdf into OUT/figures.")
    _out_option(p, "write DIR/figures")
    _style_option(p, "the figures")
    p.set_defaults(func=_figures)

    p = sub.add_parser("verify", help="regenerate everything and compare with the committed results",
                       description="Regenerate the full results (every step of reproduce) and compare every "
                                   "committed number exactly and every figure within a tolerance; the "
                                   "machine and timing files are listed, not compared. Exits 1 on any "
                                   "difference.")
    p.add_argument("--committed", metavar="DIR", type=Path,
                   help="the results to check: DIR/results, DIR/figures, DIR/README.md "
                        "(default: the current directory)")
    p.add_argument("--out", metavar="DIR", type=Path, help="regenerate into DIR (default: build/verify)")
    p.add_argument("--fresh", metavar="DIR", type=Path,
                   help="compare with the run already in DIR instead of regenerating")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=_verify)

    p = sub.add_parser("readme", help="rewrite README.md's generated block from the results",
                       description="Render the results block of OUT/README.md from the artefacts in OUT/results "
                                   "(a full-scale run).")
    _out_option(p, "use DIR/README.md and DIR/results")
    p.set_defaults(func=_readme)

    p = sub.add_parser("shard", help="the Section III counts on every local JAX device (the 1e9 scale-out)",
                       description="Root-selection percentages and robustness counts of Eq. (26), "
                                   "drawn with jax.random on every local device (shard_map) and summed. "
                                   "For several CPU devices set "
                                   "XLA_FLAGS=--xla_force_host_platform_device_count=N.")
    p.add_argument("--samples", type=bounded_int(1, 10 ** 13), default=1_000_000_000,
                   help="cases (default 1e9; rounded up to whole batches on every device)")
    p.add_argument("--distribution", choices=("unordered", "increasing"), default="unordered")
    p.add_argument("--seed", type=bounded_int(0, 2 ** 32 - 1), default=0)
    p.add_argument("--batch", type=bounded_int(1, 1 << 24), default=1 << 20,
                   help="cases per device per step (at most 2^24)")
    p.set_defaults(func=_shard)

    p = sub.add_parser("camera", help="sample a keyframed camera path at a frame rate (CSV, plots)",
                       description="Read KEYS.json, invert the time channel by inverse PCHIP and write "
                                   "one CSV row per frame; optionally plot the path.")
    p.add_argument("keys", metavar="KEYS.json", help='{"keyframes": [{"time": s, "position": [x, y, z], '
                                                     '"target": [x, y, z], "roll": deg, "scale": s}, ...]}, '
                                                     'or the name of a shipped example: flythrough, '
                                                     'zoom_1e-16_to_1e26')
    p.add_argument("--fps", type=positive_float, default=24.0, help="frames per second (default 24)")
    p.add_argument("--max-frames", type=bounded_int(1, 10 ** 9), default=10_000_000, metavar="N",
                   help="refuse to sample more than N frames (default 1e7, about 2 GB of CSV)")
    p.add_argument("-o", "--output", metavar="FRAMES.csv", type=output_file(dash_is_stdout=True),
                   help="write the frames here (default, or -: standard output)")
    p.add_argument("--velocity", action="store_true",
                   help="add the columns velocity_x, velocity_y, velocity_z: the position's derivative "
                        "in time (units per second), from the curves' derivatives")
    p.add_argument("--plot", metavar="PATH.png", type=output_file(".png"),
                   help="also draw the path, time warp and zoom speed (PATH.png and PATH.pdf)")
    _style_option(p, "--plot's figure")
    p.add_argument("--animate", metavar="ZOOM.gif", type=output_file(".gif"),
                   help="also write a GIF of the zoom (scale channel)")
    p.set_defaults(func=_camera)

    p = sub.add_parser("evaluate", help="measure your own inverse solver as the study measures the solvers in use",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="Run your solver, MODULE:FUNCTION, on the study's cases (random, increasing "
                                   "and adversarial PCHIP segments, as in REPORT section 8) and print its errors "
                                   "against the exact root t*, in ulps of t*, per set and overall, beside the "
                                   "floor (the correctly rounded root of the doubles your solver is given).",
                       epilog="The solver's arguments, by --kind:\n"
                              "  hermite  f(x1, x2, m1, m2, y) -> t   the Hermite segment, tangents rounded to doubles\n"
                              "  bezier   f(p1x, p2x, x) -> t         the CSS cubic-bezier() timing function, in [0, 1]\n"
                              "  pchip    f(x0, x1, x2, x3, y) -> t   the four PCHIP keys\n"
                              "It may take NumPy arrays (one call per set) or floats (one call per case): both\n"
                              "are tried. Return NaN for no root. MODULE is imported as Python would from the\n"
                              "current folder, e.g. mysolvers.py here gives mysolvers:bisect.")
    p.add_argument("solver", metavar="MODULE:FUNCTION", help="the solver, e.g. mysolvers:bisect")
    p.add_argument("--kind", choices=("hermite", "bezier", "pchip"), default="hermite",
                   help="the form the solver takes (default hermite; see below)")
    p.add_argument("--n", type=bounded_int(1, 10 ** 6), default=1000,
                   help="cases per set (default 1000; the report uses 8000; the exact roots, in mpmath, are "
                        "most of the time)")
    p.add_argument("--seed", type=bounded_int(0, 2 ** 32 - 1), default=20140513,
                   help="the cases' seed (default the study's, 20140513)")
    p.add_argument("--time-limit", type=positive_float, default=60.0, metavar="SECONDS",
                   help="stop with an error if one pass of the solver over one set takes longer (default 60)")
    p.add_argument("--plot", metavar="FILE.png", type=output_file(".png"),
                   help="also draw the study's error figure with your solver on top of the study's solvers, "
                        "on the same cases (runs them too, in Python: slower than the measurement)")
    p.set_defaults(func=_evaluate)

    p = sub.add_parser("exhaustive", help="check every float32 input of a workload against an exact decision (Dask)",
                       description="Check a float32 inverse on every float32 input of a workload against an "
                                   "exact decision: each answer must be the nearest float32 to the exact root "
                                   "(fast, where there is one, within a few ulps).  Workloads: 'segments', every "
                                   "float32 y of each committed float32 PCHIP segment through pchip.inverse "
                                   "(accurate and fast); 'ease', every float32 x from 0 to 1 of CSS's ease, "
                                   "cubic-bezier(0.25, 0.1, 0.25, 1), through the timing function's inverse.  "
                                   "Backends: 'numpy' (NumPy's float32 path), 'jax' (pchip.jax in JAX's default "
                                   "float32 mode: the kernel GPUs and TPUs run).  The values are split into "
                                   "shards run by Dask distributed: on this machine's cores (a LocalCluster) "
                                   "unless --scheduler names a cluster.  Finished shards are kept in "
                                   "OUT/exhaustive_shards/WORKLOAD-BACKEND and not recomputed when the command "
                                   "is run again; the result is that run's entry of OUT/exhaustive.json (other "
                                   "runs there are kept).  The committed runs took: segments through numpy "
                                   f"{stated('exhaustive segments numpy')}, ease through numpy "
                                   f"{stated('exhaustive ease numpy')}, segments through jax "
                                   f"{stated('exhaustive segments jax')}, ease through jax "
                                   f"{stated('exhaustive ease jax')}.")
    p.add_argument("--workload", choices=("segments", "ease"), default="segments",
                   help="what to check: 'segments' (the committed PCHIP segments, default) or 'ease' (CSS's "
                        "ease, every float32 x in [0, 1])")
    p.add_argument("--backend", choices=("numpy", "jax"), default="numpy",
                   help="which implementation answers: 'numpy' (default) or 'jax' (JAX's float32 kernel)")
    p.add_argument("--segments", metavar="N", type=bounded_int(1, 10 ** 6),
                   help="check the first N ranges only: segments, or for ease the ranges of x (+0 and the "
                        "subnormals, then each binade up to 1) (default: all)")
    p.add_argument("--values-per-segment", metavar="N", type=bounded_int(1, 2 ** 32),
                   help="check each range's first N values only, from its start on (default: every one)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler, e.g. tcp://host:8786 (default: a LocalCluster here)")
    p.add_argument("--workers", metavar="N", type=bounded_int(1, 4096),
                   help="workers of the LocalCluster (default: one per core; ignored with --scheduler)")
    _out_option(p, "where exhaustive.json and the finished shards go")
    p.set_defaults(func=_exhaustive)
    return parser


class _Failed(Exception):
    """A check failed; it has printed why."""


#: Modules of the extras, and the extra that brings each.
_EXTRAS = {"matplotlib": "study", "tqdm": "study", "gmpy2": "study", "PIL": "study", "sympy": "symbolic",
           "jax": "jax", "jaxlib": "jax", "dask": "study", "distributed": "study", "mpmath": "study"}


def _missing_extra(extra, module):
    """The one wording of a missing extra, with the install line for a clone."""
    return f"needs the {extra} extra (module {module} is missing): pip install \".[{extra}]\" in the clone, or make"


def _on_interrupt(signum, frame):
    from .study.publish import INTERRUPTED
    INTERRUPTED.set()
    raise KeyboardInterrupt


def main(argv=None):
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGINT, _on_interrupt)
    try:
        parser = build_parser()
        args, extra = parser.parse_known_args(argv)
        if extra:
            # argparse reports a subcommand's unknown option with the top-level usage; the
            # subcommand's own usage is the one that helps
            parser.subcommands.get(args.command, parser).error("unrecognized arguments: " + " ".join(extra))
        if args.command is None:
            parser.print_help()
            return 2
        return _run(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)


def entry_point():
    """The program ``pchip`` and ``python -m pchip``: :func:`main`, its status the process's."""
    status = main()
    if status == 130:
        # Interrupted, with every output already put back: exit with 130 at once.  CPython can exit by
        # SIGINT instead (status -2) although main() handled the interrupt (seen once, under load; its
        # flag for an unhandled interrupt is set by any PyRun_* evaluation the interrupt passed through).
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    raise SystemExit(status)


#: The commands whose --out is a folder they write (report and readme read theirs, so it must exist).
_WRITES_INTO_OUT = ("reproduce", "render", "figures", "verify", "exhaustive")


def _prepare_outputs(args):
    """The one rule for output locations: every command creates the folders its outputs go in
    (camera creates the folders of its files itself, once its frames are computed).  Returns the
    folders it created, deepest first, so that a command that fails can leave none behind."""
    if args.command in _WRITES_INTO_OUT and getattr(args, "out", None) is not None:
        from .study import publish
        new, folder = [], Path(args.out).absolute()
        while not folder.exists() and folder != folder.parent:
            new.append(folder)
            folder = folder.parent
        publish.make_folder(args.out)
        return new
    return []


def _remove_if_empty(folders):
    for folder in folders:                    # deepest first
        try:
            folder.rmdir()
        except OSError:
            return


def _one_line(exc):
    """The error's one line; an OSError from below names the user's path and its reason."""
    if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
        return f"cannot use {exc.filename}: {exc.strerror[:1].lower() + exc.strerror[1:]}"
    return str(exc)


def _run(args):
    created = []
    try:
        status = _run_command(args, created)
    except BaseException:
        _remove_if_empty(created)
        raise
    if status != 0:
        _remove_if_empty(created)             # a refusal leaves no new folder
    return status


def _run_command(args, created):
    try:
        created.extend(_prepare_outputs(args))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UserWarning)
            args.func(args)
        for w in caught:
            if issubclass(w.category, UserWarning):
                print(f"warning: {w.message}", file=sys.stderr)
        sys.stdout.flush()
    except _Failed:
        return 1
    except ModuleNotFoundError as exc:
        top = (exc.name or "").split(".")[0]
        if top not in _EXTRAS:
            raise
        extra = _EXTRAS[top]
        print(f"error: `{args.command}` {_missing_extra(extra, top)}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as exc:
        if isinstance(exc, BrokenPipeError):
            # The reader (| head) went away: stop quietly, as other tools do.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 1
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 1
    return 0
