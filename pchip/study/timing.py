"""Section III timing: compiled scalar calls, as the paper ran them, and batches.

The paper timed a billion calls cycling over one thousand random parameter
sets, one call at a time in C++.  Two ways to redo that here:

* :func:`compiled_listing` compiles the paper's own C++ listings
  (``pchip/study/csrc/paper_listing.cpp``: Figs. 7-11 verbatim, b1 restored, and
  Newton's method of Eqs. 10-11) with the system C++ compiler at ``-O2`` for
  the baseline x86-64 target (no FMA), and times the loop in C++.  This is
  the paper's set-up and gives the headline numbers.
* :func:`compiled_configurations` builds and times the same listing under
  each of :data:`CONFIGURATIONS` (-O0 to -O3, -ffast-math, and 32-bit x87
  and SSE2 builds, which need a multilib toolchain): does any of them give the
  paper's ratio?  Each row also records which floating-point unit the build's
  own arithmetic runs on, and how far its answers are from the -O2 build's.
* :func:`scalar_loop` makes the same loop a jit-compiled JAX ``fori_loop``
  whose body calls the solver once on parameter set ``i mod 1000``.  XLA's
  CPU runtime executes such scalar loop bodies with a per-operation overhead,
  so these numbers measure XLA rather than the algorithms; they are reported
  beside the C++ ones for completeness.

:func:`batched` measures the vectorised throughput on one batch (in JAX every
solver compiled alike, with :data:`pchip.jax.COMPILER_OPTIONS`).  All times
are in nanoseconds per call on the machine that runs them (medians of repeats
where repeated, :func:`pchip.study.clock.median_seconds`).  Finding a
compiler, building the listing and probing a build's arithmetic are
:mod:`pchip.study.toolchain`'s; this module holds the experiments only.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from .. import paper
from . import toolchain
from .clock import median_seconds
from .experiments import PAPER
from .jax_scope import in_x64
from .sampling import sample
from .toolchain import BASELINE_FLAGS

__all__ = ["PARAMETER_SETS", "CONFIGURATIONS", "parameters", "compiled_listing", "compiled_configurations", "scalar_solvers", "scalar_loop", "batched", "timing"]

PARAMETER_SETS = 1000


def parameters(seed=0, n=PARAMETER_SETS, distribution="unordered"):
    """The timed parameter sets: rows (x0, x1, x2, x3, y) of random segments."""
    x, t0 = sample(distribution, n, np.random.default_rng(seed))
    y = paper.pchip(*x, t0)
    return np.stack([x[0], x[1], x[2], x[3], y], axis=1)


#: The named builds of the listing timed by :func:`compiled_configurations`
#: (each with -std=c++11).  The 32-bit ones need a multilib toolchain.
CONFIGURATIONS = (
    ("-O0", ("-O0",)),
    ("-O1", ("-O1",)),
    ("-O2", BASELINE_FLAGS),
    ("-O3", ("-O3",)),
    ("-O2 -ffast-math", ("-O2", "-ffast-math")),
    ("32-bit x87", ("-O2", "-m32", "-mfpmath=387")),
    ("32-bit SSE2", ("-O2", "-m32", "-msse2", "-mfpmath=sse")),
)

def compiled_listing(calls, seed=0):
    """ns per call of the paper's Newton and analytic inverse, compiled C++ loops.

    None when no C++ compiler is installed (the report then says so).
    """
    if toolchain.compiler() is None:
        return None
    params = parameters(seed)
    with tempfile.TemporaryDirectory() as tmp:
        exe = toolchain.build_listing(tmp)
        newton_ns, analytic_ns, _ = toolchain.run_listing(exe, "time", params, calls)
    return {"newton": float(newton_ns), "analytic": float(analytic_ns),
            "compiler": Path(toolchain.compiler()).name, "flags": "-O2 -std=c++11"}


def compiled_configurations(calls, seed=0, progress=False, configurations=CONFIGURATIONS):
    """Build and time the paper's listing under each named configuration.

    One row per configuration: its ``name`` and ``flags`` (each also with
    -std=c++11), ``newton_ns_per_call``, ``analytic_ns_per_call``,
    ``analytic_over_newton`` (its verdict is :func:`pchip.study.verdicts.timing`'s), the
    ``floating_point`` unit of its arithmetic (:func:`pchip.study.toolchain.floating_point`), and
    ``eval_max_abs_diff`` (newton, analytic) of its answers on the timed
    parameter sets from the -O2 build's.  A configuration that cannot be built
    here (no C++ compiler; no 32-bit toolchain for -m32) gets a row with
    ``missing`` (one line: how to get it) and ``reason`` instead of the numbers.
    """
    cxx = toolchain.compiler()
    params = parameters(seed)
    configurations = items = [(name, tuple(flags)) for name, flags in configurations]
    if progress:
        from tqdm.auto import tqdm
        items = tqdm(configurations, desc="timing (compiler configurations)", leave=False)
    if cxx is None:
        return [{"name": name, "flags": " ".join(flags),
                 "missing": "not built: no C++ compiler found; install g++ (Debian: apt-get install g++) or set CXX",
                 "reason": "no $CXX, g++, c++ or clang++ on PATH"} for name, flags in items]
    rows, answers = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        m32 = {}
        for k, (name, flags) in enumerate(items):
            row = {"name": name, "flags": " ".join(flags)}
            if "-m32" in flags:
                if "missing" not in m32:
                    m32["missing"] = toolchain.multilib_missing(tmp, cxx)
                if m32["missing"] is not None:
                    row["missing"], row["reason"] = m32["missing"]
                    rows.append(row)
                    continue
            folder = Path(tmp) / f"configuration_{k}"
            folder.mkdir()
            exe = toolchain.build_listing(folder, flags)
            answers[k] = toolchain.run_listing(exe, "eval", params).reshape(-1, 2)
            newton_ns, analytic_ns, _ = toolchain.run_listing(exe, "time", params, calls)
            ratio = float(analytic_ns) / float(newton_ns)
            rows.append({**row, "newton_ns_per_call": float(newton_ns), "analytic_ns_per_call": float(analytic_ns),
                         "analytic_over_newton": ratio,
                         "floating_point": toolchain.floating_point(folder, flags, cxx)})
        baseline = [k for k, (_, flags) in enumerate(configurations) if flags == BASELINE_FLAGS and k in answers]
        if baseline:
            reference = answers[baseline[0]]
        else:
            (Path(tmp) / "baseline").mkdir()
            reference = toolchain.run_listing(toolchain.build_listing(Path(tmp) / "baseline"), "eval",
                                              params).reshape(-1, 2)
    for k, row in enumerate(rows):
        if k in answers:
            diff = np.abs(answers[k] - reference)
            row["eval_max_abs_diff"] = {"newton": float(np.max(diff[:, 0])), "analytic": float(np.max(diff[:, 1]))}
    return rows


def scalar_solvers():
    """The JAX scalar solvers timed: the paper's two and the project's two."""
    from .. import jax as pj
    from .paper_jax import paper_newton, paper_poly3
    return {
        "newton": paper_newton,
        "analytic": paper_poly3,
        "fast": lambda *a: pj.inverse_unjitted(*a, "fast"),
        "accurate": lambda *a: pj.inverse_unjitted(*a, "accurate"),
    }


@in_x64
def scalar_loop(solver, calls, seed=0, repeats=3):
    """ns per call of ``solver`` over ``calls`` compiled scalar calls (median of repeats)."""
    import jax
    import jax.numpy as jnp
    from jax import lax

    params = jnp.asarray(parameters(seed))
    n_params = params.shape[0]

    @jax.jit
    def run(params, n):
        def body(i, acc):
            p = params[i % n_params]
            return acc + solver(p[0], p[1], p[2], p[3], p[4])
        return lax.fori_loop(0, n, body, jnp.float64(0.0))

    run(params, 10).block_until_ready()          # compile once
    return 1e9 * median_seconds(lambda: run(params, calls).block_until_ready(), repeats) / calls


@in_x64
def batched(solver, size, seed=0, repeats=5, backend="numpy"):
    """ns per inversion for one batch of ``size`` inputs (median of repeats)."""
    x, t0 = sample("unordered", size, np.random.default_rng(seed))
    y = paper.pchip(*x, t0)
    args = (x[0], x[1], x[2], x[3], y)
    if backend == "jax":
        import jax
        import jax.numpy as jnp

        from ..jax import COMPILER_OPTIONS   # the same compilation for every solver timed
        args = tuple(jnp.asarray(a) for a in args)
        fn = jax.jit(jax.vmap(solver), compiler_options=COMPILER_OPTIONS)
        call = lambda: fn(*args).block_until_ready()  # noqa: E731
    else:
        call = lambda: solver(*args)  # noqa: E731
    return 1e9 * median_seconds(call, repeats) / size


@in_x64
def timing(calls, jax_calls, batch=1_000_000, seed=0, progress=False, configuration_calls=None):
    """The Section III timing table: compiled scalar loops and batched throughput.

    ``calls`` compiled C++ calls per method (the paper's 1e9 in the full run);
    ``jax_calls`` per method for the JAX scalar loops; ``configuration_calls``
    per method and compiler configuration (:func:`compiled_configurations`;
    ``calls`` unless given).
    """
    from .. import solver as inv
    compiled = compiled_listing(calls, seed)
    configuration_calls = calls if configuration_calls is None else configuration_calls
    configurations = compiled_configurations(configuration_calls, seed, progress=progress)
    solvers = scalar_solvers()
    names = list(solvers)
    if progress:
        from tqdm.auto import tqdm
        names = tqdm(names, desc="timing (JAX scalar loops)", leave=False)
    scalar = {name: scalar_loop(solvers[name], jax_calls, seed) for name in names}
    numpy_batch = {
        "newton": batched(paper.inv_pchip_newton, batch, seed),
        "analytic": batched(paper.inv_pchip_poly3, batch, seed),
        "fast": batched(lambda *a: inv.inverse(*a, method="fast"), batch, seed),
        "accurate": batched(lambda *a: inv.inverse(*a, method="accurate"), batch, seed),
    }
    jax_batch = {name: batched(solvers[name], batch, seed, backend="jax") for name in solvers}
    if compiled is None:  # no C++ compiler: fall back on the JAX scalar loop, and say so
        compiled = {"newton": scalar["newton"], "analytic": scalar["analytic"],
                    "compiler": "none found; JAX scalar loop", "flags": ""}
    return {
        "calls": int(calls),
        "parameter_sets": PARAMETER_SETS,
        "newton_ns_per_call": compiled["newton"],
        "analytic_ns_per_call": compiled["analytic"],
        "analytic_over_newton": compiled["analytic"] / compiled["newton"],
        "paper_analytic_over_newton": PAPER["analytic_over_newton"],
        "compiler": f"{compiled['compiler']} {compiled['flags']}".strip(),
        "cpu_count": os.cpu_count(),
        "jax_scalar_calls": int(jax_calls),
        "jax_scalar_ns_per_call": scalar,
        "jax_scalar_analytic_over_newton": scalar["analytic"] / scalar["newton"],
        "batch_size": int(batch),
        "numpy_batched_ns_per_call": numpy_batch,
        "jax_batched_ns_per_call": jax_batch,
        "configuration_calls": int(configuration_calls),
        "configurations": configurations,
    }
