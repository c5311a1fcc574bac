"""Every stated time comes from one file of measurements (pchip/study/data/durations.json).

README's "How long" block and the command line's help texts are written from it
(:mod:`pchip.study.durations`); no other text of the repository a newcomer reads
(README, Makefile, docs/, REPORT, tests/README.md, the notebooks' words, every
``--help``) states how long something takes.
"""
import ast
import json
import re
from pathlib import Path

import pytest

from pchip import cli
from pchip.study import durations, report

ROOT = Path(__file__).resolve().parents[1]

#: A wall time in words: "3 min", "9 min 30 s", "2,156 s", "a few minutes", "hours", "about an hour".
TIME = re.compile(r"(?<![\w.^*-])\d[\d,.]*\s?(?:s|secs?|seconds?|min|mins|minutes?|h|hrs?|hours?)\b"
                  r"|\b(?:a few|several|a couple of|many) (?:seconds|minutes|hours)\b"
                  r"|\b(?:half an|an|about an|about a|under a|a) (?:hour|minute)\b|\bhours\b", re.I)

#: Pages that are measurements themselves, made by their own command, not statements of a command's time:
#: docs/speed.md (benchmarks/run.py's tables: per-call and first-call times), docs/mutation.md
#: (scripts/mutation_report.py's output), results/machine.md (the machine's measured rows).
MEASUREMENT_PAGES = {"docs/speed.md", "docs/mutation.md"}


def texts():
    """(where, text) of every page and help a newcomer reads, the generated durations block cut out."""
    readme = (ROOT / "README.md").read_text()
    start, end = f"<!-- {durations.README_BLOCK}:start -->", f"<!-- {durations.README_BLOCK}:end -->"
    yield "README.md", readme[:readme.index(start)] + readme[readme.index(end):]
    for path in [ROOT / "Makefile", ROOT / "tests" / "README.md", ROOT / "results" / "REPORT.md",
                 *sorted((ROOT / "docs").glob("*.md"))]:
        name = str(path.relative_to(ROOT))
        if name not in MEASUREMENT_PAGES:
            yield name, path.read_text()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb.read_text())["cells"]
        yield nb.name, "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    yield from helps()


def helps():
    parser = cli.build_parser()
    yield "--help", parser.format_help()
    for name, sub in parser.subcommands.items():
        yield f"{name} --help", sub.format_help()


def stated_names():
    """The names cli.py passes to durations.stated(...)."""
    tree = ast.parse((ROOT / "pchip" / "cli.py").read_text())
    return sorted({node.args[0].value for node in ast.walk(tree)
                   if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "stated"})


def without_stated(text):
    """``text`` with every time the file states removed (argparse may wrap them: spaces normalised)."""
    text = " ".join(text.split())
    names = list(durations.measurements()["measurements"]) + ["make exhaustive"]
    for phrase in sorted({durations.stated(n) for n in names}, key=len, reverse=True):
        text = text.replace(phrase, "<stated>")
    return text


def test_no_other_text_states_a_time():
    found = [(where, hit.group(0)) for where, text in texts() for hit in TIME.finditer(without_stated(text))]
    assert found == []


def test_the_pattern_sees_the_times_the_newcomer_found():
    """The old texts' times (README, Makefile, help): the check fails on each."""
    for old in ("make test  # lint and every test (10 min)", "(under 5 min)", "about 10 minutes", "(under a minute)",
                "a few minutes (3 on 2 cores)", "hours on 2 cores", "about half an hour", "took 938 s",
                "4 min 45 s in a fresh clone", "2,156 s"):
        assert TIME.search(without_stated(old)), old
    for not_a_time in ("8 ulps", "m1, m2", "1e7 timed calls", "2^-53", "x0..x3", "t*-s", "SSE2 timing rows"):
        assert not TIME.search(not_a_time), not_a_time


def test_every_time_the_help_states_is_measured():
    names = stated_names()
    assert "make quick" in names and "render" in names            # the help states some
    measured = durations.measurements()["measurements"]
    for name in names:
        assert name in measured or name == "make exhaustive", f"cli.py states {name!r}, which durations.json lacks"
    assert all(run in measured for run in durations.CAMPAIGN)
    for where, text in helps():
        assert "not measured yet" not in text, where


def test_each_measurement_says_where_and_when():
    for name, m in durations.measurements()["measurements"].items():
        assert m["seconds"] > 0 and m["command"] and m["machine"] and m["cores"] >= 1, name
        assert re.fullmatch(r"\d{4}-\d\d-\d\d", m["date"]), name
        assert "fresh clone at " in m["how"] or "results/exhaustive.json" in m["how"], name


def test_the_exhaustive_times_are_the_committed_runs():
    runs = json.loads((ROOT / "results" / "exhaustive.json").read_text())["runs"]
    measured = durations.measurements()["measurements"]
    for name in durations.CAMPAIGN:
        workload, backend = name.split()[1:]
        assert measured[name]["seconds"] == runs[f"{workload}-{backend}"]["wall_seconds_this_run"]


def test_the_readme_block_is_the_file():
    readme = (ROOT / "README.md").read_text()
    assert report.replace_block(readme, durations.README_BLOCK, durations.readme_table()) == readme


@pytest.mark.parametrize("seconds, words", [(42.4, "42 s"), (99.4, "99 s"), (100, "2 min"), (572, "10 min"),
                                            (5999, "100 min"), (6000, "1.7 hours")])
def test_times_in_words(seconds, words):
    assert durations._words(seconds) == words
