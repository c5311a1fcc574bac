"""`make mutation`'s pieces: JAX switched off without a hang, and the report that words mutmut's result."""
from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import conftest

ROOT = Path(__file__).resolve().parent.parent


def _report():
    spec = importlib.util.spec_from_file_location("mutation_report", ROOT / "scripts" / "mutation_report.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_makefile_switches_jax_off_by_the_name_the_conftest_knows():
    makefile = (ROOT / "Makefile").read_text()
    match = re.search(r"^MUTATION_ENV := (.*)$", makefile, re.M)
    assert match, "the Makefile's mutation environment is not one MUTATION_ENV line"
    assert f"JAX_PLATFORMS={conftest.JAX_OFF}" in match.group(1).split()
    assert "HYPOTHESIS_PROFILE=mutation" in match.group(1).split()
    recipe = makefile.split("\nmutation:", 1)[1].split("\n\n", 1)[0]
    assert recipe.count("$(MUTATION_ENV)") == 2 and "scripts/mutation_report.py" in recipe


def test_with_jax_off_a_jax_test_is_skipped_and_a_numpy_test_still_runs():
    """A test that reaches for JAX is skipped (JAX never starts, so a fork cannot hang on its threads);
    a NumPy test still fails or passes on its own."""
    env = dict(os.environ, JAX_PLATFORMS=conftest.JAX_OFF, HYPOTHESIS_PROFILE="mutation", PCHIP_NO_NUMBA="1")
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", "-rs",
         "tests/test_certificate.py::test_hard_cases_in_jax", "tests/test_certificate.py::test_fast_hermite_on_a_steep_subnormal_segment"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "1 passed, 1 skipped" in run.stdout and "JAX is off in the mutation run" in run.stdout, run.stdout


def test_the_changed_line_is_the_mutants_first_difference():
    report = _report()
    orig = ["    a = b + c", "    return a * 2"]
    assert report.changed_line(orig, ["    a = b - c", "    return a * 2"]) == (0, "a = b + c", "a = b - c")
    assert report.changed_line(orig, ["    a = b + c", "    return a * 3"]) == (1, "return a * 2", "return a * 3")
    assert report.changed_line(orig, ["    a = b + c"])[2] == "(line removed)"


def test_the_report_scores_by_mutmuts_rule_and_counts_every_unargued_survivor():
    report = _report()
    assert [report.status(c) for c in (1, 0, 33, 24, None, 99)] == [
        "killed", "survived", "no tests", "timeout", "not checked", "other"]
    counts = Counter({"killed": 6, "timeout": 2, "survived": 2, "no tests": 5})
    rows = [("pchip/_core/a.py", 15, counts)]
    survivors = [("pchip._core.a.x_f__mutmut_1", "survived", "pchip/_core/a.py:3", "a + b", "a - b"),
                 ("pchip._core.a.x_f__mutmut_2", "survived", "pchip/_core/a.py:4", "c", "d")]
    untested = {"pchip/_core/a.py:x_g": 5}
    text, unargued = report.render(rows, survivors, untested,
                                   {"pchip._core.a.x_f__mutmut_1": "equivalent: b is 0 here"}, "0123456789abcdef")
    assert unargued == 2                                   # one survivor and one untested function
    assert "| `pchip/_core/a.py` | 15 | 6 | 2 | 2 | 5 | 0 | 0 | 80.0 % |" in text
    assert "equivalent: b is 0 here" in text and text.count("**not argued**") == 2
    assert "`0123456789ab`" in text
    _, none_left = report.render(rows, survivors[:1], {}, {"pchip._core.a.x_f__mutmut_1": "why"}, "c")
    assert none_left == 0


def test_the_report_refuses_a_folder_without_a_run(tmp_path):
    run = subprocess.run([sys.executable, "scripts/mutation_report.py", "--mutants", str(tmp_path),
                          "--out", str(tmp_path / "m.md")], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 2 and "holds no mutmut run" in run.stderr.splitlines()[-1]
    assert not (tmp_path / "m.md").exists()


def test_a_solver_survivor_is_argued_only_when_accurate_keeps_its_bits_and_fast_its_contract():
    report = _report()
    base = {"accurate same": True, "kernel decides right": True, "kernel decided": 0.99, "fast ulps": 3,
            "float32 fast ulps": 0, "fallbacks": 10}
    effects = {"slower": dict(base, fallbacks=30, **{"fast ulps": 5}),
               "unreached": dict(base),
               "wrong": dict(base, **{"accurate same": False}),
               "fast too far": dict(base, **{"fast ulps": 9}),
               "kernel wrong": dict(base, **{"kernel decides right": False}),
               "raises": {"error": "TypeError: x"}}
    arguments, findings = report.classify(base, effects)
    assert set(arguments) == {"slower"} and "fallbacks 10 -> 30" in arguments["slower"]
    assert "does not reach" in findings["unreached"] and "raises" in findings["raises"]
    assert all("must kill" in findings[k] for k in ("wrong", "fast too far", "kernel wrong", "raises"))
