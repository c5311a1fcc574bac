"""Where the study writes: every default output location, in one place.

A run writes under one folder OUT, given on the command line (``--out``):
``OUT/results`` (JSON and REPORT.md), ``OUT/figures`` (PNG, PDF, GIF), and,
after a full-scale run, the generated block of ``OUT/README.md`` when that
file exists (in a checkout of the repository, OUT is its root).  Without
``--out`` OUT is the current directory, and for a quick run
``build/quick`` under it, so a quick run never overwrites full-scale
results.  Nothing is derived from where the package is installed.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["DEFAULT_OUT", "QUICK_OUT", "VERIFY_OUT", "default_out", "results", "figures", "readme"]

#: OUT when ``--out`` is not given (relative to the working directory).
DEFAULT_OUT = Path(".")

#: OUT of a quick run when ``--out`` is not given.
QUICK_OUT = Path("build") / "quick"

#: Where ``verify`` regenerates the full results when ``--fresh`` is not given.
VERIFY_OUT = Path("build") / "verify"


def default_out(scale):
    """OUT for a run at ``scale`` ("full" or "quick") without ``--out``."""
    return QUICK_OUT if scale == "quick" else DEFAULT_OUT


def results(out):
    """The results folder under ``out``."""
    return Path(out) / "results"


def figures(out):
    """The figures folder under ``out``."""
    return Path(out) / "figures"


def readme(out):
    """The README whose generated block a full-scale run rewrites."""
    return Path(out) / "README.md"
