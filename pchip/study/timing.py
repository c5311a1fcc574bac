"""Section III timing: compiled scalar calls, as the paper ran them, and batches.

The paper timed a billion calls cycling over one thousand random parameter
sets, one call at a time in C++.  Two ways to redo that here:

* :func:`compiled_listing` compiles the paper's own C++ listings
  (``pchip/study/csrc/paper_listing.cpp``: Figs. 7-11 verbatim, b1 restored, and
  Newton's method of Eqs. 10-11) with the system C++ compiler at ``-O2`` for
  the baseline x86-64 target (no FMA), and times the loop in C++.  This is
  the paper's set-up and gives the headline numbers.
* :func:`scalar_loop` makes the same loop a jit-compiled JAX ``fori_loop``
  whose body calls the solver once on parameter set ``i mod 1000``.  XLA's
  CPU runtime executes such scalar loop bodies with a per-operation overhead,
  so these numbers measure XLA rather than the algorithms; they are reported
  beside the C++ ones for completeness.

:func:`batched` measures the vectorised throughput on one batch (in JAX every
solver compiled alike, with :data:`pchip.jax.COMPILER_OPTIONS`).  All times
are in nanoseconds per call on the machine that runs them (medians of repeats
where repeated).
"""
from __future__ import annotations

import functools
import os
import shutil
import subprocess
import tempfile
import time
from importlib import resources
from pathlib import Path

import numpy as np

from .. import paper
from .experiments import PAPER
from .sampling import sample

__all__ = ["in_x64", "PARAMETER_SETS", "LISTING", "parameters", "compiler", "build_listing", "run_listing",
           "compiled_listing", "median_seconds", "scalar_solvers", "scalar_loop", "batched", "timing"]

def in_x64(function):
    """Run ``function`` with JAX's 64-bit mode on for its duration only (a scoped
    ``jax.enable_x64``): the study's JAX timings are float64, like the solver."""
    @functools.wraps(function)
    def run(*args, **kwargs):
        import jax
        with jax.enable_x64(True):
            return function(*args, **kwargs)
    return run


PARAMETER_SETS = 1000


def parameters(seed=0, n=PARAMETER_SETS, distribution="unordered"):
    """The timed parameter sets: rows (x0, x1, x2, x3, y) of random segments."""
    x, t0 = sample(distribution, n, np.random.default_rng(seed))
    y = paper.pchip(*x, t0)
    return np.stack([x[0], x[1], x[2], x[3], y], axis=1)


#: The paper's C++ listings (package data).
LISTING = resources.files(__package__) / "csrc" / "paper_listing.cpp"


def compiler():
    """The C++ compiler used for the listing ($CXX, else g++, else c++), or None."""
    for name in (os.environ.get("CXX"), "g++", "c++", "clang++"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def build_listing(directory):
    """Compile the paper's listing into ``directory``; returns the executable's path."""
    cxx = compiler()
    if cxx is None:
        raise OSError("no C++ compiler found (set CXX): the compiled timing needs one")
    exe = Path(directory) / "paper_listing"
    source = Path(directory) / "paper_listing.cpp"
    source.write_text(LISTING.read_text())
    done = subprocess.run([cxx, "-O2", "-std=c++11", "-o", str(exe), str(source)],
                          capture_output=True, text=True)
    if done.returncode:
        first = (done.stderr.strip().splitlines() or ["no message"])[0]
        raise OSError(f"compiling the paper's listing with {cxx} failed (exit {done.returncode}): {first}")
    return exe


def _as_text(params):
    return "\n".join(" ".join(repr(float(v)) for v in row) for row in params) + "\n"


def run_listing(exe, mode, params, calls=None):
    """Run the compiled listing; returns its stdout split into floats."""
    args = [str(exe), mode] + ([str(int(calls))] if calls is not None else [])
    out = subprocess.run(args, input=_as_text(params), capture_output=True, text=True, check=True)
    return np.array(out.stdout.split(), dtype=float)


def compiled_listing(calls, seed=0):
    """ns per call of the paper's Newton and analytic inverse, compiled C++ loops.

    None when no C++ compiler is installed (the report then says so).
    """
    if compiler() is None:
        return None
    params = parameters(seed)
    with tempfile.TemporaryDirectory() as tmp:
        exe = build_listing(tmp)
        newton_ns, analytic_ns, _ = run_listing(exe, "time", params, calls)
    return {"newton": float(newton_ns), "analytic": float(analytic_ns),
            "compiler": Path(compiler()).name, "flags": "-O2 -std=c++11"}


def median_seconds(call, repeats):
    """Median wall time of ``call()`` over ``repeats`` runs, after one warm-up run."""
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def scalar_solvers():
    """The JAX scalar solvers timed: the paper's two and the project's two."""
    from .. import jax as pj
    return {
        "newton": pj.paper_newton,
        "analytic": pj.paper_poly3,
        "fast": lambda *a: pj.inverse_kernel(*a, "fast"),
        "accurate": lambda *a: pj.inverse_kernel(*a, "accurate"),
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
def timing(calls, jax_calls, batch=1_000_000, seed=0, progress=False):
    """The Section III timing table: compiled scalar loops and batched throughput.

    ``calls`` compiled C++ calls per method (the paper's 1e9 in the full run);
    ``jax_calls`` per method for the JAX scalar loops.
    """
    from .. import solver as inv
    compiled = compiled_listing(calls, seed)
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
    }
