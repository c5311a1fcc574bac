"""The command line: help, refusals, and the quick reproduction (deterministic)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "pchip", *args], cwd=cwd, capture_output=True, text=True)


def test_help_names_every_command():
    out = run("--help")
    assert out.returncode == 0
    for word in ("reproduce", "figures", "camera", "--quick"):
        assert word in out.stdout
    assert run().returncode != 0
    assert run("reproduce", "--help").returncode == 0


def test_unknown_option_is_one_line_and_nonzero():
    out = run("reproduce", "--samples", "3")
    assert out.returncode != 0 and "Traceback" not in out.stderr


@pytest.fixture(scope="module")
def quick_runs(tmp_path_factory):
    dirs = [tmp_path_factory.mktemp(f"run{i}") for i in range(2)]
    for d in dirs:
        out = run("reproduce", "--quick", "--no-progress", "--out", str(d))
        assert out.returncode == 0, out.stderr
    return dirs


def test_quick_reproduction_writes_every_file(quick_runs):
    d = quick_runs[0]
    for name in [f"fig{k}.{ext}" for k in range(1, 7) for ext in ("png", "pdf")]:
        assert (d / "figures" / name).stat().st_size > 0
    for name in ("section3.json", "timing.json", "REPORT.md"):
        assert (d / "results" / name).stat().st_size > 0
    data = json.loads((d / "results" / "section3.json").read_text())
    rs = data["root_selection"]
    for dist in ("unordered", "increasing"):
        assert {"samples", "t1", "t2", "t3", "poly2", "none"} <= set(rs[dist])
    assert "paper" in rs
    rob = data["robustness"]
    assert {"samples", "distribution", "analytic", "newton", "paper"} <= set(rob)
    assert set(rob["analytic"]) == {"1e-16", "1e-15", "1e-14", "1e-9", "1e-8", "1e-7"}
    assert all(isinstance(v, int) for v in rob["newton"].values())
    t = data["timing"]
    assert {"calls", "newton_ns_per_call", "analytic_ns_per_call", "analytic_over_newton",
            "paper_analytic_over_newton"} <= set(t)
    assert t["paper_analytic_over_newton"] == 2.0


def test_quick_reproduction_is_deterministic(quick_runs):
    a, b = quick_runs
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    for rel in files:
        if rel.name in ("timing.json", "section3.json", "REPORT.md"):
            continue
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    sa, sb = (json.loads((d / "results" / "section3.json").read_text()) for d in (a, b))
    sa.pop("timing"), sb.pop("timing")
    assert sa == sb
