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
where repeated).
"""
from __future__ import annotations

import functools
import os
import platform
import re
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

__all__ = ["in_x64", "PARAMETER_SETS", "LISTING", "BASELINE_FLAGS", "CONFIGURATIONS", "TIMING_TOLERANCE",
           "MULTILIB_HOWTO", "parameters", "compiler", "ratio_agrees", "build_listing", "run_listing",
           "compiled_listing", "multilib_missing", "floating_point", "compiled_configurations",
           "median_seconds", "scalar_solvers", "scalar_loop", "batched", "timing"]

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

#: The headline build's flags (with -std=c++11): -O2 for the compiler's
#: default target, baseline x86-64 on x86-64 (SSE2, no FMA contraction).
BASELINE_FLAGS = ("-O2",)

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

#: The timing ratio agrees when within this much of the paper's (the rule of
#: REPORT's timing verdict; here so that timing need not import report).
TIMING_TOLERANCE = 0.3

#: What a row says when the 32-bit builds cannot be made.
MULTILIB_HOWTO = ("not built: this C++ compiler cannot build 32-bit x86 programs; install a multilib "
                  "toolchain (Debian/Ubuntu: apt-get install g++-multilib)")


def compiler():
    """The C++ compiler used for the listing ($CXX, else g++, else c++), or None."""
    for name in (os.environ.get("CXX"), "g++", "c++", "clang++"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def ratio_agrees(ratio, paper=PAPER["analytic_over_newton"]):
    """The analytic / Newton time ratio agrees within :data:`TIMING_TOLERANCE` of the paper's."""
    return abs(ratio - paper) <= TIMING_TOLERANCE


def _first_line(text):
    return (text.strip().splitlines() or ["no message"])[0]


def build_listing(directory, flags=BASELINE_FLAGS):
    """Compile the paper's listing into ``directory`` with ``flags`` (and -std=c++11);
    returns the executable's path."""
    cxx = compiler()
    if cxx is None:
        raise OSError("no C++ compiler found (set CXX): the compiled timing needs one")
    exe = Path(directory) / "paper_listing"
    source = Path(directory) / "paper_listing.cpp"
    source.write_text(LISTING.read_text())
    done = subprocess.run([cxx, *flags, "-std=c++11", "-o", str(exe), str(source)],
                          capture_output=True, text=True)
    if done.returncode:
        raise OSError(f"compiling the paper's listing with {cxx} {' '.join(flags)} failed "
                      f"(exit {done.returncode}): {_first_line(done.stderr)}")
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


#: A trivial program that needs what the listing needs (libstdc++, libm, stdio).
_PROBE = """#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>
int main(int argc, char **){
    std::vector<double> v(1, std::pow(2., argc));
    auto t = std::chrono::steady_clock::now();
    (void)t;
    std::printf("%g\\n", v[0]);
    return 0;
}
"""


def _on_x86():
    return platform.machine().lower() in ("x86_64", "amd64", "i386", "i686", "x86")


def _error_line(text):
    """The compiler's first line that names an error (else its first line)."""
    lines = text.strip().splitlines() or ["no message"]
    return next((line for line in lines if "error" in line.lower() or "cannot find" in line.lower()), lines[0])


def multilib_missing(directory, cxx=None):
    """None when ``cxx`` builds and runs a trivial 32-bit (-m32) C++ program here;
    else (the one-line how-to-get-it, the reason) for the rows that need one."""
    cxx = cxx or compiler()
    if not _on_x86():
        return ("not built: the 32-bit x86 builds need an x86 machine", f"this is {platform.machine()}")
    source, exe = Path(directory) / "probe_m32.cpp", Path(directory) / "probe_m32"
    source.write_text(_PROBE)
    done = subprocess.run([cxx, "-m32", "-std=c++11", "-o", str(exe), str(source)],
                          capture_output=True, text=True)
    if done.returncode:
        return MULTILIB_HOWTO, (f"{Path(cxx).name} -m32 (exit {done.returncode}): "
                                f"{_error_line(done.stderr + done.stdout)}")
    try:
        ran = subprocess.run([str(exe)], capture_output=True, text=True)
        failure = f"exit {ran.returncode}: {_error_line(ran.stderr)}" if ran.returncode else None
    except OSError as error:
        failure = str(error)
    if failure:
        return ("not built: this machine cannot run 32-bit x86 programs (a kernel without IA-32 emulation)",
                f"running a -m32 program failed ({failure})")
    return None


#: x87 and scalar SSE arithmetic (double and single) in AT&T or Intel syntax.
_X87 = re.compile(r"^\s*f(add|sub|subr|mul|div|divr)[pls]?\b|^\s*fsqrt\b", re.MULTILINE)
_SSE = re.compile(r"^\s*v?(add|sub|mul|div|sqrt)s[sd]\b|^\s*v?f(n?)m(add|sub)\d*s[sd]\b", re.MULTILINE)


def floating_point(directory, flags, cxx=None):
    """Which unit the build's own arithmetic runs on: the compiler's __FLT_EVAL_METHOD__
    (2: x87 extended precision; 0: each operation rounded to double) and the
    x87 and SSE arithmetic instructions in the listing's assembly.  (The C
    library's pow, atan2, cos and sin are the library's, whatever the flags.)"""
    cxx = cxx or compiler()
    macros = subprocess.run([cxx, *flags, "-std=c++11", "-dM", "-E", "-x", "c++", os.devnull],
                            capture_output=True, text=True, check=True).stdout
    found = re.search(r"#define __FLT_EVAL_METHOD__ (-?\d+)", macros)
    eval_method = int(found.group(1)) if found else None
    if not _on_x86():          # other instruction sets spell their own arithmetic fadd, fmul ...
        return {"unit": platform.machine(), "flt_eval_method": eval_method,
                "x87_arithmetic_instructions": None, "sse_arithmetic_instructions": None}
    source, assembly = Path(directory) / "paper_listing.cpp", Path(directory) / "paper_listing.s"
    source.write_text(LISTING.read_text())
    subprocess.run([cxx, *flags, "-std=c++11", "-S", "-o", str(assembly), str(source)],
                   capture_output=True, text=True, check=True)
    text = assembly.read_text()
    x87, sse = len(_X87.findall(text)), len(_SSE.findall(text))
    unit = "x87" if x87 and not sse else "SSE" if sse and not x87 else "mixed" if x87 else "none found"
    return {"unit": unit, "flt_eval_method": eval_method,
            "x87_arithmetic_instructions": x87, "sse_arithmetic_instructions": sse}


def compiled_configurations(calls, seed=0, progress=False, configurations=CONFIGURATIONS):
    """Build and time the paper's listing under each named configuration.

    One row per configuration: its ``name`` and ``flags`` (each also with
    -std=c++11), ``newton_ns_per_call``, ``analytic_ns_per_call``,
    ``analytic_over_newton`` and ``agrees`` (:func:`ratio_agrees`), the
    ``floating_point`` unit of its arithmetic (:func:`floating_point`), and
    ``eval_max_abs_diff`` (newton, analytic) of its answers on the timed
    parameter sets from the -O2 build's.  A configuration that cannot be built
    here (no C++ compiler; no 32-bit toolchain for -m32) gets a row with
    ``missing`` (one line: how to get it) and ``reason`` instead of the numbers.
    """
    cxx = compiler()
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
                    m32["missing"] = multilib_missing(tmp, cxx)
                if m32["missing"] is not None:
                    row["missing"], row["reason"] = m32["missing"]
                    rows.append(row)
                    continue
            folder = Path(tmp) / f"configuration_{k}"
            folder.mkdir()
            exe = build_listing(folder, flags)
            answers[k] = run_listing(exe, "eval", params).reshape(-1, 2)
            newton_ns, analytic_ns, _ = run_listing(exe, "time", params, calls)
            ratio = float(analytic_ns) / float(newton_ns)
            rows.append({**row, "newton_ns_per_call": float(newton_ns), "analytic_ns_per_call": float(analytic_ns),
                         "analytic_over_newton": ratio, "agrees": bool(ratio_agrees(ratio)),
                         "floating_point": floating_point(folder, flags, cxx)})
        baseline = [k for k, (_, flags) in enumerate(configurations) if flags == BASELINE_FLAGS and k in answers]
        if baseline:
            reference = answers[baseline[0]]
        else:
            (Path(tmp) / "baseline").mkdir()
            reference = run_listing(build_listing(Path(tmp) / "baseline"), "eval", params).reshape(-1, 2)
    for k, row in enumerate(rows):
        if k in answers:
            diff = np.abs(answers[k] - reference)
            row["eval_max_abs_diff"] = {"newton": float(np.max(diff[:, 0])), "analytic": float(np.max(diff[:, 1]))}
    return rows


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
