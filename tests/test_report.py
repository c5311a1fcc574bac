"""pchip.study.report: the rendering of REPORT.md's sections."""
from pchip.study import experiments, report


def test_split_section_renders_correctly_rounded():
    s = experiments.error_split("increasing", 200, seed=2)
    s = {k: v for k, v in s.items() if k != "arrays"}
    text = report._split_section({"increasing": s}, lambda name: name)
    assert "correctly rounded (%)" in text and "within 1 ulp (%)" in text
    row = next(line for line in text.splitlines() if line.startswith("| accurate |"))
    assert report._fmt(s["methods"]["accurate"]["ulps"]["correctly_rounded"], 2) in row
