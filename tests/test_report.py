"""pchip.study.report (the rendering of REPORT.md's sections) and pchip.study.verdicts (their rules)."""
from pchip.study import artefacts, experiments, report, verdicts


def test_split_section_renders_correctly_rounded():
    s = experiments.error_split("increasing", 200, seed=2)
    s = {k: v for k, v in s.items() if k != "arrays"}
    over = {"increasing": {m: verdicts.over_represented(s, m) for m in ("analytic", "newton")}}
    beyond = {"increasing": verdicts.beyond_1_ulp(s)}
    text = report._split_section({"increasing": s}, over, beyond, lambda name: name)
    assert "correctly rounded (%)" in text and "within 1 ulp (%)" in text
    row = next(line for line in text.splitlines() if line.startswith("| accurate |"))
    assert report._fmt(s["methods"]["accurate"]["ulps"]["correctly_rounded"], 2) in row


from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from pchip.study.experiments import PAPER  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_the_verdict_rules():
    n = 10 ** 6
    # the exact test separates the two rand() readings against the paper's 17 / 2 / 0 and 23
    assert verdicts.count_verdict(16, n, 17).verdict == "agrees"
    assert verdicts.count_verdict(33, n, 17).verdict == "differs"
    assert verdicts.count_verdict(21, n, 23).verdict == "agrees"
    assert verdicts.count_verdict(40, n, 23).verdict == "differs"
    assert verdicts.count_verdict(1, n, 17).verdict == "differs"
    # counts that small cannot decide, at any scale; a quick run's 1e5 cases cannot tell 17 in 1e6 from 0
    assert verdicts.count_verdict(4, n, 2).verdict == "too few cases to decide"
    assert verdicts.count_verdict(0, 10 ** 5, 17).verdict == "too few cases to decide"
    assert verdicts.count_verdict(0, 10 ** 6, 17).verdict == "differs"
    ours = {"t1_of_t1_t2": 4.4, "t2_of_t1_t2": 95.6, "t3": 0.1}
    assert verdicts.roots_agree(ours, PAPER["root_selection"]["unordered"])
    assert not verdicts.roots_agree({**ours, "t3": 0.7}, PAPER["root_selection"]["unordered"])
    assert verdicts.timing_agrees(2.25) and not verdicts.timing_agrees(1.2)
    hits, closest = verdicts.fig4_answer([["a", "b", "c", 3.1462], ["d", "e", "f", 3.0]])
    assert len(hits) == 1 and closest[3] == 3.1462


def _committed():
    return artefacts.load_all(ROOT / "results")


def _summary(data):
    return report.readme_summary(data, verdicts.portable(data))


def _headlines(summary):
    """The bold verdict that opens each line of the README's summary."""
    return [line.split("**")[1] for line in summary.splitlines() if line.startswith("* **")]


def test_readme_agrees_with_the_committed_results():
    readme = (ROOT / "README.md").read_text()
    assert report.replace_block(readme, "results", _summary(_committed())) == readme, \
        "README's generated block is not the committed results': run `make readme`"


def test_the_summary_renders_its_verdicts():
    data = _committed()
    text = _summary(data)
    assert "Root selection reproduces" in text
    rs = data["root_selection"]
    moved = {**data, "root_selection": {**rs, "unordered": {**rs["unordered"], "t3": 2.0}}}
    assert "Root selection differs" in _summary(moved)
    for value in ("10 / 2 / 0", "17 / 2 / 0"):            # paper values come from the one table
        assert value in text
    assert "3.146" in text and "184591" not in text


def test_a_missing_block_is_named():
    with pytest.raises(ValueError, match="README.md has no generated block"):
        report.replace_block("no markers here", "results", "x", source="README.md")


def _thinned(data, factor, rng):
    """The committed results as a run of ``factor`` times the cases would have drawn them
    (each count thinned binomially; ``rng=None``: the expected counts, rounded)."""
    def thin(node):
        if isinstance(node, dict):
            out = {k: thin(v) for k, v in node.items()}
            if "samples" in node:
                out["samples"] = int(node["samples"] * factor)
            return out
        if isinstance(node, int) and not isinstance(node, bool):
            return int(round(node * factor)) if rng is None else int(rng.binomial(node, factor))
        return node
    return {**data, "robustness": thin(data["robustness"]), "hypotheses": [thin(h) for h in data["hypotheses"]]}


def test_a_quick_run_never_contradicts_the_full_one():
    """The rules at the quick scale (the sample sizes of reproduce --quick) on the committed full-scale
    results, thinned: every verdict is the full run's or 'too few cases to decide'."""
    import numpy as np
    from pchip.study.scales import SCALES
    data = _committed()
    factor = SCALES["quick"]["hypotheses"] / SCALES["full"]["hypotheses"]
    full = {h["hypothesis"]: verdicts.hypothesis_verdict(h) for h in data["hypotheses"]}
    assert full["15-bit rand()/(RAND_MAX+1) inputs"][1:3] == ("explained", "explained")
    assert full["15-bit rand()/RAND_MAX inputs"][1] == "not explained"
    for rng in [None] + [np.random.default_rng(seed) for seed in range(20)]:
        quick = _thinned(data, factor, rng)
        for h in quick["hypotheses"]:
            for q, f in zip(verdicts.hypothesis_verdict(h), full[h["hypothesis"]]):
                assert q in (f, "too few cases to decide"), (h["hypothesis"], q, f)
        summary = report.render(quick, verdicts.portable(quick), "figures", "results").split("## 1.")[0]
        assert "Robustness, Newton: too few cases to decide" in summary
        assert "Robustness, analytic: not reproduced" in summary       # 1e5 cases decide 79916 against 1
        # each headline of the quick summary is the full one's or 'too few cases to decide'
        for said, full_said in zip(_headlines(_summary(quick)), _headlines(_summary(data)), strict=True):
            assert said == full_said or "too few cases to decide" in said, (said, full_said)


def test_the_exhaustive_runs_a_result_lacks_are_named_with_the_command_that_makes_them():
    data = _committed()
    one = {**data, "exhaustive": {"runs": {"ease-jax": data["exhaustive"]["runs"]["ease-jax"]}}}
    verdict = verdicts.portable(one)
    assert verdict["exhaustive"]["missing"] == ["segments-numpy", "segments-jax", "ease-numpy"]
    section = report.render(one, verdict, "figures", "results").split("## 9.")[1]
    assert section.count("not in this exhaustive.json") == 3
    assert "`python -m pchip exhaustive --workload segments --backend jax` runs it" in section


def test_an_undecided_verdict_does_not_read_as_an_explanation():
    """A quick run's counts too few to decide said "explained by: too few cases to decide" (a contradiction)."""
    from pchip.study import report
    assert report._explained([], True, 100000, "no hypothesis tested") == \
        "are not decided (too few cases to decide, n = 100000)"
    assert report._explained(["a", "b"], True, 100000, "x") == "are explained by: a, b"
    assert report._explained([], False, 100000, "no hypothesis tested") == "are explained by: no hypothesis tested"
