"""The exhaustive float32 check (issue 20), small: two segments, a sample of values, a 2-worker LocalCluster.

The committed run (results/exhaustive.json, ``make exhaustive``) checked every
value; here the same command on the first values of two segments, a
deliberately wrong answer in one shard found and reported, a run resumed from
its kept shards, and the filter's decisions against ``fractions``.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")

from pchip.study import exhaustive  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_the_command_checks_the_first_values_of_two_segments_on_a_local_cluster(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pchip", "exhaustive", "--segments", "2", "--values-per-segment",
                           "200000", "--workers", "2", "--out", str(tmp_path)], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    result = json.loads((tmp_path / "exhaustive.json").read_text())
    committed = json.loads((ROOT / "results" / "exhaustive.json").read_text())
    assert set(result) == set(committed)
    assert result["values"] == 400000 and result["not_correctly_rounded"] == 0
    assert result["segment_inputs"] == committed["segment_inputs"][:2]
    assert result["engine"] == "dask.distributed LocalCluster, 2 workers"
    assert result["fast_max_ulps"] <= 2 and result["cross_check_disagreements"] == 0
    # run again: every shard is kept, nothing recomputed
    again = subprocess.run([sys.executable, "-m", "pchip", "exhaustive", "--segments", "2", "--values-per-segment",
                            "200000", "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert json.loads((tmp_path / "exhaustive.json").read_text())["values_this_run"] == 0


def test_a_wrong_answer_in_one_shard_is_found_and_reported(tmp_path):
    summary = exhaustive.run(tmp_path, n_segments=2, values_per_segment=50000, workers=2, progress=False,
                             corrupt=(1, 31337), shard_values=1 << 14)
    assert summary["not_correctly_rounded"] == 1
    bad, = summary["first_failures"]
    assert bad["segment"] == 1 and bad["index"] == 31337 and bad["shard"] == "s001-0000016384"
    keys = exhaustive.segments()[1]["keys"]
    y = exhaustive.values(keys, 31337, 31338)[0]
    assert bad["y"] == float(y) and bad["nearest"] != bad["accurate"]
    import pchip
    assert bad["nearest"] == float(pchip.inverse(*(np.float32(k) for k in keys), y))


def test_the_filter_agrees_with_fractions_where_it_decides():
    rng = np.random.default_rng(40)
    for segment in exhaustive.segments():
        keys = segment["keys"]
        count = exhaustive.value_count(keys)
        picks = np.unique(rng.integers(0, count, size=40))
        y = exhaustive.values(keys, 0, 0)   # empty
        assert y.size == 0
        ys = np.concatenate([exhaustive.values(keys, int(i), int(i) + 1) for i in picks])
        import pchip
        a = pchip.inverse(*(np.float32(k) for k in keys), ys)
        wrong = np.nextafter(a, np.float32(2.0))
        for answers in (a, wrong):
            status = exhaustive._filter(keys, ys, answers)
            for yi, ai, si in zip(ys.tolist(), answers.tolist(), status.tolist()):
                if si != 2:
                    assert si == exhaustive.exact_status(keys, yi, ai), (keys, yi, ai, si)


def test_every_family_the_issue_names_is_committed_and_the_run_is_complete():
    families = {s["family"] for s in exhaustive.segments()}
    assert {"ordinary", "flat end tangents", "tangent ratios near 2", "tiny magnitudes", "huge magnitudes",
            "subnormal keys", "decreasing"} <= families
    committed = json.loads((ROOT / "results" / "exhaustive.json").read_text())
    assert committed["segments"] == len(exhaustive.segments()) >= 32
    assert committed["values"] == sum(exhaustive.value_count(s["keys"]) for s in exhaustive.segments()) >= 10 ** 9
    assert committed["not_correctly_rounded"] == 0 and committed["cross_check_disagreements"] == 0
    assert committed["segment_inputs"] == [s["keys"] for s in exhaustive.segments()]


def test_bad_arguments_are_one_line_errors(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pchip", "exhaustive", "--segments", "999", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and done.stderr.startswith("error: --segments 999: there are")
    assert len(done.stderr.strip().splitlines()) == 1
