"""pchip.study.experiments and pchip.study.timing on small samples (the full runs are `make reproduce`)."""
import numpy as np
import pytest

from pchip import paper
from pchip.study import experiments, timing, toolchain


def test_robustness_counts_are_nested_and_complete():
    r = experiments.robustness("unordered", 20_000, seed=3)
    for m in ("analytic", "newton", "newton_delta_1e-8", "newton_delta_1e-10", "fast", "accurate"):
        c = [r[m][t] for t in experiments.THRESHOLDS]
        assert all(a >= b for a, b in zip(c, c[1:]))            # counts above larger thresholds are fewer
    # No solver beats the exact inverse at the loosest threshold by much: the
    # forward rounding of y is in every method's eps.
    assert r["accurate"]["1e-14"] <= r["analytic"]["1e-14"]
    assert r["accurate"]["1e-9"] == 0 and r["fast"]["1e-9"] == 0


@pytest.mark.parametrize("inputs", ["uniform", "rand15"])
def test_results_depend_on_the_seed_and_size_only(monkeypatch, inputs):
    # Blocks of 1000 inputs; chunks of 1, 3 and 100 blocks (the last one
    # covering the whole sample) must give the same counts.
    monkeypatch.setattr(experiments, "BLOCK", 1000)
    runs = []
    for chunk in (1000, 3000, 100_000):
        monkeypatch.setattr(experiments, "CHUNK", chunk)
        runs.append(experiments.robustness("increasing", 7500, seed=4, inputs=inputs,
                                           methods=("analytic", "newton")))
        runs.append(experiments.root_selection("unordered", 7500, seed=4))
    assert runs[0] == runs[2] == runs[4] and runs[1] == runs[3] == runs[5]
    assert runs[0]["samples"] == 7500
    other = experiments.robustness("increasing", 7500, seed=5, inputs=inputs, methods=("analytic", "newton"))
    assert other != runs[0]          # and the seed does matter


def test_the_correctly_rounded_libm_is_the_default():
    cr = experiments.root_selection("unordered", 200_000, seed=8)
    platform = experiments.root_selection("unordered", 200_000, seed=8, libm="platform")
    assert cr["libm"] == "correctly-rounded" and platform["libm"] == "platform"
    assert sum(cr["counts"].values()) == sum(platform["counts"].values()) == 200_000
    with pytest.raises(ValueError, match="libm"):
        experiments.root_selection("unordered", 10, libm="fast-math")
    with pytest.raises(ValueError, match="float64 only"):
        experiments.robustness("unordered", 10, dtype="float32", libm="correctly-rounded")


def test_hypotheses_split_into_portable_and_machine_rows():
    portable = experiments.hypotheses(2000, seed=1, which="portable")
    machine = experiments.hypotheses(2000, seed=1, which="machine")
    assert {r["dtype"] for r in portable} == {"float64"} and all(r["libm"] == "correctly-rounded" for r in portable)
    assert {r["dtype"] for r in machine} == {"float32", "longdouble"}
    assert len(portable) + len(machine) == len(experiments.HYPOTHESES)


def test_rand15_inputs_make_newton_fail_at_flat_ends():
    r = experiments.robustness("unordered", 200_000, seed=5, inputs="rand15_open", methods=("newton",))
    tail = r["newton_tail"]
    assert tail["cases"] == r["newton"]["1e-9"]
    assert tail["flat_tangent_at_t0"] == tail["cases"]


def test_longdouble_shrinks_the_analytic_counts():
    a = experiments.robustness("unordered", 20_000, seed=6, methods=("analytic",))
    b = experiments.robustness("unordered", 20_000, seed=6, dtype="longdouble", methods=("analytic",))
    assert b["analytic"]["1e-16"] < a["analytic"]["1e-16"]


def test_error_split_small():
    s = experiments.error_split("unordered", 300, seed=7)
    assert s["methods"]["accurate"]["ulps"]["max"] <= 1.0
    assert s["methods"]["fast"]["ulps"]["q50"] <= 1.0
    assert s["methods"]["analytic"]["ulps"]["max"] > s["methods"]["accurate"]["ulps"]["max"]
    assert s["arrays"]["analytic"].shape == (300,)
    for m, r in s["methods"].items():
        u = r["ulps"]
        assert {"within_1_ulp", "correctly_rounded"} <= set(u)
        assert 0.0 <= u["correctly_rounded"] <= u["within_1_ulp"] <= 100.0
        a = s["arrays"][m]
        assert u["correctly_rounded"] == pytest.approx(100.0 * np.mean(a <= 0.5))
        assert "correctly_rounded" not in r["eps_abs"]
    assert "correctly_rounded" not in s["forward_abs"]
    # the errors are exact, not whole ulps
    assert np.mean(s["arrays"]["fast"] != np.round(s["arrays"]["fast"])) > 0.5


def test_summary_keys():
    u = experiments._summary([0.0, 0.25, 0.5, 0.75, 1.0, 3.0])
    assert u["correctly_rounded"] == pytest.approx(50.0)
    assert u["within_1_ulp"] == pytest.approx(100.0 * 5 / 6)
    assert u["correctly_rounded"] <= u["within_1_ulp"]
    assert "within_1_ulp" not in experiments._summary([1e-17, 2e-17], in_ulps=False)


def test_compiled_listing_matches_the_mirror():
    """The paper's C++ listing, compiled, against pchip.paper on the same inputs."""
    if toolchain.compiler() is None:
        pytest.skip("no C++ compiler")
    import tempfile
    params = timing.parameters(seed=8)
    with tempfile.TemporaryDirectory() as tmp:
        exe = toolchain.build_listing(tmp)
        out = toolchain.run_listing(exe, "eval", params).reshape(-1, 2)
        newton_ns, analytic_ns, _ = toolchain.run_listing(exe, "time", params, 10_000)
    x, y = params[:, :4].T, params[:, 4]
    assert np.array_equal(out[:, 0], paper.inv_pchip_newton(*x, y))
    # The C library's pow/atan2/cos/sin and NumPy's differ in the last bits.
    assert np.max(np.abs(out[:, 1] - paper.inv_pchip_poly3(*x, y))) < 1e-12
    assert newton_ns > 0 and analytic_ns > 0


def test_jax_paper_solvers_match_numpy():
    import jax
    from pchip.study import paper_jax as pj
    params = timing.parameters(seed=9)
    x, y = params[:, :4].T, params[:, 4]
    tn = np.asarray(jax.vmap(pj.paper_newton)(*x, y))
    ta = np.asarray(jax.vmap(pj.paper_poly3)(*x, y))
    # XLA contracts a*b + c into FMAs, so agreement is to rounding, not bits;
    # Newton may then stop one step apart (|step| < delta = 1e-9).
    assert np.max(np.abs(tn - paper.inv_pchip_newton(*x, y))) < 1e-9
    assert np.max(np.abs(ta - paper.inv_pchip_poly3(*x, y))) < 1e-12
    codes = np.asarray(jax.vmap(pj.paper_poly3_code)(*x, y))
    _, ref = paper.poly3(*paper.cubic_coefficients(*x, y), return_root=True)
    assert np.mean(codes == ref) > 0.99


def test_scalar_loop_and_batched_timings_run():
    from pchip.study import paper_jax as pj
    assert timing.scalar_loop(pj.paper_newton, 1000, repeats=1) > 0
    assert timing.batched(paper.inv_pchip_poly3, 1000, repeats=1) > 0
