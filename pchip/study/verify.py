"""``python -m pchip verify``: regenerate everything and compare it with what is committed.

Every portable number must come out exactly and every figure within
:data:`pchip.study.compare.IMAGE_TOLERANCE`; the machine files are listed,
not compared; the portable verdicts (:mod:`pchip.study.verdicts`) of both
runs must agree, and README's generated block with the committed results.
Any difference or missing file makes the check fail.
"""
from __future__ import annotations

import shutil
from pathlib import Path

from . import artefacts, compare, paths, report, reproduce, verdicts

__all__ = ["FAILING", "check", "render_table"]

#: Statuses that fail the check.
FAILING = ("DIFFERS", "MISSING")


def _files(root):
    root = Path(root)
    return {str(p.relative_to(root)) for folder in (paths.results(root), paths.figures(root)) if folder.is_dir()
            for p in folder.rglob("*") if p.is_file() and not p.name.startswith(".")}


def _readme_row(committed):
    readme = paths.readme(committed)
    if not readme.is_file():
        return ("README.md", "summary", "MISSING", str(readme))
    try:
        text = readme.read_text()
        report.replace_block(text, "results", "", source=readme)          # the markers first
        results = artefacts.load_all(paths.results(committed))
        expected = report.replace_block(text, "results", report.readme_summary(results, verdicts.portable(results)),
                                        source=readme)
    except (OSError, ValueError, UnicodeDecodeError, KeyError, TypeError) as exc:
        return ("README.md", "summary", "DIFFERS", f"cannot render its block: {str(exc).splitlines()[0]}")
    return ("README.md", "summary", "same" if expected == text else "DIFFERS",
            "" if expected == text else "its generated block is not the committed results' "
                                        "(`make readme` renders it from a full run)")


def _verdict_row(committed, fresh):
    """The portable verdicts (:mod:`pchip.study.verdicts`) of both runs, compared."""
    try:
        ours, theirs = (verdicts.portable(artefacts.load_all(paths.results(root))) for root in (committed, fresh))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return ("verdicts", "verdicts", "DIFFERS", f"cannot compute them: {str(exc).splitlines()[0]}")
    changed = [key for key in ours if ours[key] != theirs.get(key)]
    return ("verdicts", "verdicts", "same" if not changed else "DIFFERS",
            "" if not changed else "changed: " + ", ".join(changed))


def check(committed=None, fresh=None, regenerate=True, progress=True):
    """Rows (file, kind, status, detail) comparing ``committed`` (default the
    current directory) with ``fresh`` (default build/verify), after
    regenerating the full results into ``fresh`` when ``regenerate``."""
    committed = Path(paths.DEFAULT_OUT if committed is None else committed)
    fresh = Path(paths.VERIFY_OUT if fresh is None else fresh)
    if regenerate:
        # the exhaustive campaign is not rerun (make exhaustive): its committed result is an input
        kept = paths.results(committed) / artefacts.EXHAUSTIVE_FILE
        if kept.is_file():
            paths.results(fresh).mkdir(parents=True, exist_ok=True)
            shutil.copyfile(kept, paths.results(fresh) / artefacts.EXHAUSTIVE_FILE)
        reproduce.run("full", fresh, progress=progress)
    names = sorted(_files(committed) | _files(fresh))
    if not names:
        raise FileNotFoundError(f"no results or figures under {committed} or {fresh}")
    return compare.compare_trees(committed, fresh, names) + [_verdict_row(committed, fresh), _readme_row(committed)]


def render_table(rows):
    """The rows as a plain-text table, and a closing line with the counts."""
    widths = [max(len(str(r[i])) for r in rows + [("file", "kind", "status", "detail")]) for i in range(4)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(("file", "kind", "status", "detail"), widths))]
    lines += ["  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    bad = [r for r in rows if r[2] in FAILING]
    lines.append(f"{len(rows) - len(bad)} matched, {len(bad)} failed" if bad else f"{len(rows)} matched, 0 failed")
    return "\n".join(lines)
