"""pchip.study.report: the rendering of REPORT.md's sections."""
from pchip.study import experiments, report


def test_split_section_renders_correctly_rounded():
    s = experiments.error_split("increasing", 200, seed=2)
    s = {k: v for k, v in s.items() if k != "arrays"}
    text = report._split_section({"increasing": s}, lambda name: name)
    assert "correctly rounded (%)" in text and "within 1 ulp (%)" in text
    row = next(line for line in text.splitlines() if line.startswith("| accurate |"))
    assert report._fmt(s["methods"]["accurate"]["ulps"]["correctly_rounded"], 2) in row


import json  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from pchip.study.experiments import PAPER  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_the_verdict_rules():
    assert report.consistent(17, 23) and not report.consistent(0, 17)
    ours = {"t1_of_t1_t2": 4.4, "t2_of_t1_t2": 95.6, "t3": 0.1}
    assert report.roots_agree(ours, PAPER["root_selection"]["unordered"])
    assert not report.roots_agree({**ours, "t3": 0.7}, PAPER["root_selection"]["unordered"])
    assert report.timing_agrees(2.25) and not report.timing_agrees(1.2)
    hits, closest = report.fig4_answer([["a", "b", "c", 3.1462], ["d", "e", "f", 3.0]])
    assert len(hits) == 1 and closest[3] == 3.1462


def test_readme_agrees_with_the_committed_results():
    readme = (ROOT / "README.md").read_text()
    data = json.loads((ROOT / "results" / "section3.json").read_text())
    assert report.replace_block(readme, "results", report.readme_summary(data)) == readme, \
        "README's generated block is not the committed results': run `make readme`"


def test_the_summary_renders_its_verdicts():
    data = json.loads((ROOT / "results" / "section3.json").read_text())
    text = report.readme_summary(data)
    assert "Root selection reproduces" in text
    rs = data["root_selection"]
    moved = {**data, "root_selection": {**rs, "unordered": {**rs["unordered"], "t3": 2.0}}}
    assert "Root selection differs" in report.readme_summary(moved)
    for value in ("10 / 2 / 0", "17 / 2 / 0"):            # paper values come from the one table
        assert value in text
    assert "3.146" in text and "184591" not in text


def test_a_missing_block_is_named():
    with pytest.raises(ValueError, match="README.md has no generated block"):
        report.replace_block("no markers here", "results", "x", source="README.md")
