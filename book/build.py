"""Build the book: ``python book/build.py [OUT]`` (default ``build/book``; ``make book``).

Runs Sphinx with myst-nb (configuration: ``book/conf.py``) on the repository
root into ``OUT/html``; myst-nb executes every notebook on the way (their
images go to ``OUT/jupyter_execute``).  ``-E`` re-reads every page, so every
notebook runs again on every build; ``-W --keep-going`` makes every Sphinx
warning (a broken link, a missing image) an error, reported all at once, and
a cell that raises stops the build; ``-T`` prints that cell and its traceback.  ``OUT/html`` is emptied first, so a removed notebook
leaves no stale page behind.  No network is used.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "build" / "book"


def command(out, quiet=False, source=ROOT):
    """The sphinx-build command line that renders the book (of ``source``) into ``out/html``."""
    out = Path(out)
    return [sys.executable, "-m", "sphinx", "-b", "html", "-E", "-W", "--keep-going", "-T",
            *(["-q"] if quiet else []),
            "-c", str(ROOT / "book"), "-d", str(out / "doctrees"), str(source), str(out / "html")]


def build(out=DEFAULT_OUT, quiet=False, source=ROOT, **run_options):
    """Render the book into ``out/html``; returns the CompletedProcess (``run_options`` go to
    subprocess.run: ``check=True`` raises on failure, ``capture_output=True`` keeps the log)."""
    out = Path(out)
    shutil.rmtree(out / "html", ignore_errors=True)
    # The notebooks' kernels warn, one line each, that a local TCP kernel is not
    # encrypted: a kernel profile of the build's own keeps only their errors.
    profile = out / "ipython" / "profile_default"
    profile.mkdir(parents=True, exist_ok=True)
    (profile / "ipython_kernel_config.py").write_text('c.IPKernelApp.log_level = "ERROR"\n')
    env = {**os.environ, "IPYTHONDIR": str((out / "ipython").resolve())}
    return subprocess.run(command(out, quiet, source), cwd=source, env={**env, **run_options.pop("env", {})},
                          **run_options)


#: What the notebooks read: the results of `make reproduce`.
REQUIRED_RESULTS = ("results/solvers_in_use.json", "results/solvers_in_use_machine.json")


def missing_results(source=ROOT):
    """The results the notebooks read that are not in ``source``."""
    return [name for name in REQUIRED_RESULTS if not (Path(source) / name).is_file()]


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else DEFAULT_OUT
    missing = missing_results()
    if missing:
        print(f"book: {', '.join(missing)} not found: run `make reproduce` first", file=sys.stderr)
        return 1
    return build(out).returncode


if __name__ == "__main__":
    sys.exit(main())
