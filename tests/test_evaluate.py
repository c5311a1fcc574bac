"""pchip.study.evaluate and `python -m pchip evaluate`: anyone's solver, measured like the study's."""
import subprocess
import sys
from pathlib import Path

import pytest

import pchip
from pchip.study import SolverError, evaluate

import evaluate_helpers as helpers

#: The tests of this file share module fixtures: under xdist's loadgroup (make check, make test)
#: one worker runs them all, so the fixtures are computed once.
pytestmark = pytest.mark.xdist_group("test_evaluate")

ROOT = Path(__file__).resolve().parents[1]
N = 40                       # the exact roots are slow: few cases
FIELDS = {"cases", "median_ulps", "p99_ulps", "max_ulps", "correctly_rounded", "within_1_ulp", "failures",
          "matches_floor", "ns_per_inversion"}


@pytest.fixture(scope="module")
def accurate():
    return evaluate(helpers.accurate, n=N)


def test_accurate_is_correctly_rounded_on_the_keys_and_at_the_floor_on_the_hermite_form(accurate):
    keys = evaluate(lambda *a: pchip.inverse(*a, method="accurate"), kind="pchip", n=N)
    for s in ("random", "increasing", "adversarial", "overall"):
        assert keys[s]["correctly_rounded"] == 1.0 and keys[s]["failures"] == 0 and keys[s]["max_ulps"] <= 0.5
        assert set(accurate[s]) == FIELDS and accurate[s]["cases"] == (3 * N if s == "overall" else N)
        # Fed rounded tangents, accurate returns the floor's t in every case: its row is the floor's.
        assert accurate[s]["matches_floor"] == 1.0 and accurate[s]["failures"] == 0
        assert {k: accurate[s][k] for k in accurate.floor[s]} == accurate.floor[s]
    assert accurate.vectorized and accurate["overall"]["ns_per_inversion"] > 0


def test_a_short_bisection_is_millions_of_ulps_off():
    result = evaluate(helpers.bisect20, n=N)
    assert not result.vectorized
    for s in ("random", "increasing", "overall"):
        assert result[s]["max_ulps"] > 1e6 and result[s]["median_ulps"] > 1e6
        assert result[s]["correctly_rounded"] < 0.1 and result[s]["matches_floor"] < 0.1
    assert "bisect20" in result.table() and "| random |" in result.table()


def test_scalar_and_vectorised_give_the_same_row():
    a = evaluate(helpers.bisect20, n=N, sets=("random",))
    b = evaluate(helpers.bisect20_vectorised, n=N, sets=("random",))
    c = evaluate(helpers.bisect20_vectorised, n=N, sets=("random",), vectorized=False)
    assert (a.vectorized, b.vectorized, c.vectorized) == (False, True, False)
    strip = lambda r: {k: v for k, v in r["random"].items() if k != "ns_per_inversion"}  # noqa: E731
    assert strip(a) == strip(b) == strip(c)
    with pytest.raises(SolverError, match=r"bisect20, called with NumPy arrays .*raised ValueError"):
        evaluate(helpers.bisect20, n=N, sets=("random",), vectorized=True)


def test_the_bezier_form():
    result = evaluate(helpers.bezier_bisect, kind="bezier", n=N, sets=("random", "increasing"))
    assert set(result.rows) == {"random", "increasing", "overall"}
    for s in result.rows:
        # 40 halvings: within about 2^-40 of the floor's root, far from correctly rounded
        assert result[s]["failures"] == 0 and 10 < result[s]["median_ulps"] < 1e9
        assert result.floor[s]["max_ulps"] < 100


@pytest.mark.parametrize("solver, kwargs, words", [
    (helpers.raises, {}, r"evaluate_helpers\.raises.*raised RuntimeError: this solver always fails"),
    (helpers.wrong_shape, {}, r"evaluate_helpers\.wrong_shape returned an array of shape \(3,\)"),
    (helpers.sleeps, {"time_limit": 0.2}, r"evaluate_helpers\.sleeps.*did not finish within time_limit=0\.2 s"),
    (lambda *a: (0.5, 0), {"vectorized": False}, r"<lambda>, called with floats .*returned a tuple of 2 items at case 0"),
])
def test_a_failing_solver_is_named(solver, kwargs, words):
    with pytest.raises(SolverError, match=words) as info:
        evaluate(solver, n=5, sets=("random",), **kwargs)
    assert isinstance(info.value, ValueError) and "\n" not in str(info.value)


@pytest.mark.parametrize("kwargs, word", [
    ({"kind": "cubic"}, "kind"), ({"n": 0}, "n"), ({"n": 2.5}, "n"), ({"n": True}, "n"), ({"seed": -1}, "seed"),
    ({"sets": ("random", "nope")}, "sets"), ({"sets": ()}, "sets"), ({"time_limit": 0}, "time_limit"),
    ({"vectorized": "yes"}, "vectorized"),
])
def test_bad_arguments_are_named(kwargs, word):
    with pytest.raises(ValueError, match=f"^{word} must"):
        evaluate(helpers.bisect20, **kwargs)
    with pytest.raises(TypeError, match="callable"):
        evaluate(42)


def run(*args):
    return subprocess.run([sys.executable, "-m", "pchip", "evaluate", *args], cwd=ROOT, capture_output=True,
                          text=True)


def test_the_command_prints_the_row():
    out = run("tests.evaluate_helpers:bisect20", "--n", "10")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("tests.evaluate_helpers:bisect20: hermite form")
    for s in ("random", "increasing", "adversarial", "overall"):
        assert any(line.startswith(f"| {s} |") for line in lines) and any(
            line.startswith(f"| {s}: floor |") for line in lines)


def test_the_readme_command_names_a_shipped_file(tmp_path):
    """README's `python -m pchip evaluate pchip.examples.solvers:bisect20 ... --plot mine.png`, from any folder."""
    out = subprocess.run([sys.executable, "-m", "pchip", "evaluate", "pchip.examples.solvers:bisect20", "--n", "10",
                          "--plot", "mine.png"], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("pchip.examples.solvers:bisect20: hermite form") and (tmp_path / "mine.png").exists()
    assert "pchip.examples.solvers:bisect20 --n 1000 --plot mine.png" in (ROOT / "README.md").read_text()


@pytest.mark.parametrize("spec, words", [
    ("nosuchmodule:f", "cannot import module 'nosuchmodule'"),
    ("pchip:nosuchfunction", "module 'pchip' has no 'nosuchfunction'"),
    ("no_colon", "expected MODULE:FUNCTION"),
    ("tests.evaluate_helpers:not_callable", "is not callable"),
    ("tests.evaluate_helpers:raises", "raised RuntimeError"),
])
def test_the_command_refuses_in_one_line(spec, words):
    out = run(spec, "--n", "3")
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert out.stderr.startswith("error: ") and words in out.stderr and out.stderr.count("\n") == 1


def test_the_command_explains_itself():
    out = run("--help")
    assert out.returncode == 0
    for word in ("MODULE:FUNCTION", "--kind", "hermite", "bezier", "f(x1, x2, m1, m2, y)", "--plot", "--time-limit"):
        assert word in out.stdout
    out = run("x:y", "--n", "0")
    assert out.returncode == 2 and "--n" in out.stderr and "Traceback" not in out.stderr


def test_a_solver_that_writes_into_its_inputs_does_not_change_the_reference():
    row = evaluate(helpers.mutating_accurate, kind="pchip", n=60)["overall"]
    assert row["correctly_rounded"] == 1.0 and row["failures"] == 0
