"""Speed of the inverse PCHIP on this machine: a table of medians and ratios.

    python benchmarks/run.py [--quick]

Measured in one run on the same inputs (float64, 2e6 random segments of the
"unordered" distribution), per inversion:

* pchip.inverse (NumPy) and pchip.jax.inverse, fast and accurate, the JAX
  one called directly (compiled with pchip.jax.COMPILER_OPTIONS) and inside
  a user's jit (XLA's default options);
* the paper's Newton and analytic methods as the paper ran them: its C++
  listing compiled at -O2, one scalar call at a time (pchip.study.timing);
* the paper's methods vectorised with NumPy (pchip.paper);
* the memory bound: NumPy copying the 48 bytes one inversion reads and writes;
* Spline.inverse on 1e6 queries against a 1000-key spline, and SciPy's
  PchipInterpolator.solve on a subset of the same queries (it takes one y at
  a time);
* one call on Python floats, the paper's use (one inversion per frame):
  pchip.inverse cycling over 1000 random parameter sets, as the compiled
  listing does, against the compiled paper Newton per call.

Timings are medians of repeats, the batch rows (and the two Spline rows)
taking turns round by round so that drift on a shared machine affects them
alike; the bars of the issue are checked at the end.
This is a benchmark, not a test: nothing here runs in `make test`.
"""
from __future__ import annotations

import argparse
import gc
import os
import subprocess
import sys
import time
from pathlib import Path

import jax
import numpy as np

from pchip.study.platform_record import describe

jax.config.update("jax_enable_x64", True)      # pchip.jax computes in float64


ONE_CORE = """
import os, sys
os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
import numpy as np, jax, jax.numpy as jnp
jax.config.update("jax_enable_x64", True)
from pchip import jax as pj, paper
from pchip.study.sampling import sample
from pchip.study.timing import median_seconds
n, repeats = int(sys.argv[1]), int(sys.argv[2])
x, t0 = sample("unordered", n, np.random.default_rng(1))
args = [jnp.asarray(a) for a in (*x, paper.pchip(*x, t0))]
print(1e9 * median_seconds(lambda: pj.inverse(*args, method="fast").block_until_ready(), repeats) / n)
"""


def one_core_fast(n, repeats):
    """ns per inversion of JAX fast in a subprocess pinned to one CPU (None where unsupported)."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    out = subprocess.run([sys.executable, "-c", ONE_CORE, str(n), str(repeats)],
                         capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    parser.add_argument("--readme", action="store_true",
                        help="also write the table into README.md (between its benchmark markers)")
    args = parser.parse_args(argv)

    import jax
    import jax.numpy as jnp
    from scipy.interpolate import PchipInterpolator

    from pchip import Spline, inverse, paper
    from pchip.study import timing
    from pchip import jax as pj
    from pchip.study.sampling import sample
    from pchip.study.timing import median_seconds as median_time

    n = 200_000 if args.quick else 2_000_000
    repeats = 3 if args.quick else 9
    calls_compiled = 10_000_000 if args.quick else 100_000_000
    x, t0 = sample("unordered", n, np.random.default_rng(1))
    y = paper.pchip(*x, t0)
    jargs = [jax.device_put(jnp.asarray(a)) for a in (*x, y)]

    rows = {}

    def record(name, seconds, per=n):
        rows[name] = 1e9 * seconds / per

    def interleaved(calls, per=n):
        """Median time of each call, the calls taking turns round by round.

        Taking turns spreads the machine's drift (other tenants, frequency)
        over every row alike, so that the ratios below compare like with like.
        """
        for call in calls.values():
            call()                                   # compile, warm the caches
        times = {name: [] for name in calls}
        for _ in range(repeats):
            for name, call in calls.items():
                start = time.perf_counter()
                call()
                times[name].append(time.perf_counter() - start)
        for name, ts in times.items():
            record(name, float(np.median(ts)), per)

    # XLA's floor for this much arithmetic: one fused chain of 9 divisions.
    def chain(a, b, c, d, e):
        t = a
        for _ in range(9):
            t = (t * b + c) / (t + d) + e
        return t
    fused = jax.jit(chain)
    block = np.empty((n, 6))
    block[:, :5] = np.stack([*x, y], axis=1)
    dest = np.empty_like(block)
    calls = {}
    for method in ("fast", "accurate"):
        calls[f"pchip.inverse NumPy {method}"] = lambda m=method: inverse(*x, y, method=m)
        calls[f"pchip.jax.inverse {method}"] = (
            lambda m=method: pj.inverse(*jargs, method=m).block_until_ready())
        # Called inside a user's jit, the solver compiles without pchip.jax's
        # compiler options (XLA's default 4-wide vectors).
        nested = jax.jit(lambda *a, m=method: pj.inverse(*a, method=m))
        calls[f"pchip.jax.inverse {method}, inside a user's jit"] = (
            lambda f=nested: f(*jargs).block_until_ready())
    calls["reference: XLA, one fused chain of 9 divisions"] = lambda: fused(*jargs).block_until_ready()
    calls["paper analytic, NumPy batch"] = lambda: paper.inv_pchip_poly3(*x, y)
    calls["paper Newton, NumPy batch"] = lambda: paper.inv_pchip_newton(*x, y)
    calls["NumPy copy of 48 bytes (the memory bound)"] = lambda: np.copyto(dest, block)
    interleaved(calls)
    one_core = one_core_fast(n, repeats)
    if one_core is not None:
        rows["pchip.jax.inverse fast, one core (pinned subprocess)"] = one_core
    compiled = timing.compiled_listing(calls_compiled)
    if compiled:
        rows["paper Newton, compiled C++ scalar loop"] = compiled["newton"]
        rows["paper analytic, compiled C++ scalar loop"] = compiled["analytic"]

    # Spline.inverse against SciPy's PchipInterpolator.solve.
    keys = np.cumsum(np.random.default_rng(2).uniform(0.1, 1.0, 1000))
    spline = Spline(keys)
    q = np.random.default_rng(3).uniform(keys[0], keys[-1], 100_000 if args.quick else 1_000_000)
    jq = jnp.asarray(q)
    interleaved({
        "Spline.inverse (1000 keys), NumPy accurate": lambda: spline.inverse(q),
        "Spline.inverse (1000 keys), JAX accurate": lambda: spline.inverse(jq, backend="jax").block_until_ready(),
    }, q.size)
    scipy_spline = PchipInterpolator(np.arange(1000.0), keys)
    sub = q[:200]
    record("SciPy PchipInterpolator.solve, per query",
           median_time(lambda: [scipy_spline.solve(v) for v in sub], 3), sub.size)

    # One call on Python floats, cycling over 1000 parameter sets.
    xs, ts = sample("unordered", 1000, np.random.default_rng(4))
    scalar_args = [tuple(float(v) for v in row) for row in np.vstack([xs, paper.pchip(*xs, ts)]).T]

    def per_call(method):
        def run():
            # As timeit does: the garbage collector off while timing (this
            # process holds millions of objects from the rows above, and a
            # full collection triggered by the calls' small tuples is not
            # what a caller in a render loop pays).
            gc.disable()
            try:
                for a in scalar_args:
                    inverse(*a, method=method)
            finally:
                gc.enable()
        return run

    interleaved({"pchip.inverse, one call on Python floats, fast": per_call("fast"),
                 "pchip.inverse, one call on Python floats, accurate": per_call("accurate")},
                len(scalar_args))

    lines = [f"machine: {describe()['cpu']}, {os.cpu_count()} cores; numpy {np.__version__}, jax {jax.__version__}",
             f"{n} segments, {repeats} interleaved repeats (medians); compiled loop {calls_compiled} calls",
             ""]
    width = max(len(k) for k in rows) + 8
    lines.append(f"{'':{width}}  ns per inversion")
    lines += [f"{name:{width}}  {ns:12.2f}" for name, ns in rows.items()]
    lines.append("")
    fast = rows["pchip.jax.inverse fast"]
    bars = [
        ("JAX fast <= 1/4 of the compiled paper Newton",
         fast / rows.get("paper Newton, compiled C++ scalar loop", float("nan")), 0.25),
        ("JAX fast <= 2x the NumPy copy of 48 bytes", fast / rows["NumPy copy of 48 bytes (the memory bound)"], 2.0),
        ("JAX accurate <= 4x JAX fast", rows["pchip.jax.inverse accurate"] / fast, 4.0),
        ("NumPy accurate <= 4x NumPy fast",
         rows["pchip.inverse NumPy accurate"] / rows["pchip.inverse NumPy fast"], 4.0),
    ]
    newton = rows.get("paper Newton, compiled C++ scalar loop", float("nan"))
    bars += [
        ("one call on floats, fast <= 100x the compiled paper Newton per call",
         rows["pchip.inverse, one call on Python floats, fast"] / newton, 100.0),
        ("one call on floats, accurate <= 300x the compiled paper Newton per call",
         rows["pchip.inverse, one call on Python floats, accurate"] / newton, 300.0),
    ]
    speedup = rows["SciPy PchipInterpolator.solve, per query"] / min(
        rows["Spline.inverse (1000 keys), NumPy accurate"], rows["Spline.inverse (1000 keys), JAX accurate"])
    lines.append(f"{'bar':{width}}   ratio   limit  met")
    lines += [f"{name:{width}}  {ratio:6.2f}  {limit:6.2f}  {'yes' if ratio <= limit else 'NO'}"
              for name, ratio, limit in bars]
    lines.append(f"{'Spline.inverse speed-up over SciPy solve, per query':{width}}  {speedup:6.0f}  "
                 f">= 1e4  {'yes' if speedup >= 1e4 else 'NO'}")
    table = "\n".join(lines)
    print(table)
    if args.readme:
        from pchip.study.report import replace_block
        readme = Path(__file__).resolve().parents[1] / "README.md"
        readme.write_text(replace_block(readme.read_text(), "benchmark", "```\n" + table + "\n```"))


if __name__ == "__main__":
    main()
