"""Speed of every public inverse on this machine: each row beside its reference, with the ratio.

    python benchmarks/run.py [--quick] [--out FILE] [--readme]

One run, one process, the same inputs for the rows that are compared
(float64).  Each target set for the solver (docs/speed.md says which
are missed and why) is printed with its ratio, its limit and whether it is met.

* **One call on Python floats** (the paper's use, one inversion per frame):
  ``inverse``, ``inverse_hermite``, ``Spline(1000 keys, knots=...).inverse``
  (fast and accurate) and ``CubicBezier.parameter``, each cycling over 1000
  parameter sets, against the paper's Newton compiled from its C++ listing
  (``-O2``, one scalar call at a time, pchip.study.timing) and SciPy's
  ``CubicHermiteSpline([0, 1], ...).solve`` on one segment.
* **NumPy arrays** (1e6 elements; 2e5 with --quick): the same inverses on
  four input families (uniform PCHIP keys, a spline with knots, steep
  Hermite segments with tangent ratios 0-3, CSS curves), against JAX's fast
  ``pchip.jax.inverse`` on the PCHIP keys.
* **JAX**: ``bezier_parameter`` against ``inverse_hermite`` fast; the first
  call's compile time of each public JAX function; ``Spline.inverse`` with
  ``backend="jax"`` on 1e6 keys, one query, against NumPy's; fast
  ``inverse`` against NumPy copying the same bytes (the memory bound).
* **SciPy**: ``Spline.inverse`` per query against ``PchipInterpolator.solve``.

Timings are medians of interleaved repeats (rows compared with each other
take turns, so that drift on a shared machine affects them alike).  This is
a benchmark, not a test: nothing here runs in ``make test``.  For the row
"without AVX-512" run it under ``NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL
AVX512_SPR" XLA_FLAGS=--xla_cpu_max_isa=AVX2 NUMBA_CPU_NAME=haswell`` (NumPy's
dispatch, XLA's and numba's code generation all capped at AVX2; ``make
benchmark`` does both).
"""
from __future__ import annotations

import argparse
import gc
import os
import sys
import time
from pathlib import Path

import numpy as np


def median_of(calls, repeats):
    """Median seconds of each call, the calls taking turns round by round."""
    for call in calls.values():
        call()                                   # compile, warm the caches
    times = {name: [] for name in calls}
    for _ in range(repeats):
        for name, call in calls.items():
            gc.disable()
            try:
                start = time.perf_counter()
                call()
                times[name].append(time.perf_counter() - start)
            finally:
                gc.enable()
    return {name: float(np.median(ts)) for name, ts in times.items()}


#: Every compiled kernel's first call, in a fresh process (what a new user's first calls compile).
_FIRST_USE = """
import time, numpy as np
start = time.perf_counter()
import pchip
pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5); pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5, method="fast")
pchip.inverse_hermite(1.0, 2.0, 1.0, 1.0, 1.5); pchip.inverse_hermite(1.0, 2.0, 1.0, 1.0, 1.5, method="fast")
a = np.linspace(1.0, 2.0, 5)
pchip.inverse(0.0, 1.0, 2.0, 3.0, a); pchip.inverse(0.0, 1.0, 2.0, 3.0, a, method="fast")
pchip.inverse_hermite(1.0, 2.0, 1.0, 1.0, a); pchip.inverse_hermite(1.0, 2.0, 1.0, 1.0, a, method="fast")
s = pchip.Spline([0.0, 1.0, 3.0], knots=[0.0, 1.0, 3.0]); s.inverse(1.5); s.inverse(a); s.inverse(a, method="fast")
b = pchip.CubicBezier(0.25, 0.1, 0.25, 1.0); b.parameter(0.5); b.parameter(a / 2)
print(time.perf_counter() - start)
"""


def first_use_seconds():
    """(compile into an empty cache, load from that cache): seconds, each in a fresh interpreter."""
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "PCHIP_CACHE_DIR": cache}
        runs = [float(subprocess.run([sys.executable, "-c", _FIRST_USE], env=env, capture_output=True, text=True,
                                     check=True).stdout) for _ in range(2)]
    return runs


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    parser.add_argument("--out", type=Path, help="also write the table to this file")
    parser.add_argument("--readme", action="store_true",
                        help="also write the table into README.md (between its benchmark markers)")
    args = parser.parse_args(argv)

    import jax
    import jax.numpy as jnp
    from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

    import pchip
    from pchip import CubicBezier, Spline, paper
    from pchip import jax as pj
    from pchip._core import compiled as compiled_kernel
    from pchip.study import timing
    from pchip.study.platform_record import describe
    from pchip.study.sampling import sample

    jax.config.update("jax_enable_x64", True)      # pchip.jax computes in float64
    n = 200_000 if args.quick else 1_000_000
    repeats = 3 if args.quick else 7
    calls_compiled = 10_000_000 if args.quick else 100_000_000
    rng = np.random.default_rng(1)
    rows = {}                                     # name -> (ns, reference name or None)

    # --- inputs -------------------------------------------------------------
    x, t0 = sample("unordered", n, rng)
    y = paper.pchip(*x, t0)
    jargs = [jax.device_put(jnp.asarray(a)) for a in (*x, y)]
    d = rng.uniform(0.1, 1.0, n)
    h1 = rng.standard_normal(n)
    hermite_args = (h1, h1 + d, d * rng.uniform(0, 3, n), d * rng.uniform(0, 3, n), h1 + d * rng.random(n))
    jhermite = [jax.device_put(jnp.asarray(a)) for a in hermite_args]
    knots = np.cumsum(rng.uniform(0.1, 1.0, 1000))
    keys = np.cumsum(rng.uniform(0.0, 1.0, 1000))
    spline = Spline(keys, knots=knots)
    queries = rng.uniform(keys[0], keys[-1], n)
    p1x, p2x, bx = rng.random(n), rng.random(n), rng.random(n)
    jbez = [jax.device_put(jnp.asarray(a)) for a in (p1x, p2x, bx)]
    curves = CubicBezier(p1x, 0.0, p2x, 1.0)

    # --- JAX compile times (first call of each public function, new shapes) ----
    compile_s = {}
    small = 4096 + 17
    for name, call in (
            ("pchip.jax.inverse", lambda: pj.inverse(*(a[:small] for a in jargs))),
            ("pchip.jax.inverse_hermite", lambda: pj.inverse_hermite(*(a[:small] for a in jhermite))),
            ("pchip.jax.bezier_parameter", lambda: pj.bezier_parameter(*(a[:small] for a in jbez))),
            ("Spline.inverse(backend='jax')", lambda: spline.inverse(jnp.asarray(queries[:small]), backend="jax"))):
        start = time.perf_counter()
        jax.block_until_ready(call())
        compile_s[name] = time.perf_counter() - start

    # --- NumPy and JAX arrays -----------------------------------------------
    block = np.empty((n, 6))
    block[:, :5] = np.stack([*x, y], axis=1)
    dest = np.empty_like(block)
    calls = {
        "JAX inverse fast": lambda: pj.inverse(*jargs, method="fast").block_until_ready(),
        "JAX inverse accurate": lambda: pj.inverse(*jargs).block_until_ready(),
        "JAX inverse_hermite fast": lambda: pj.inverse_hermite(*jhermite, method="fast").block_until_ready(),
        "JAX bezier_parameter": lambda: pj.bezier_parameter(*jbez).block_until_ready(),
        "NumPy copy of the 48 bytes an inversion reads and writes": lambda: np.copyto(dest, block),
    }
    for method in ("fast", "accurate"):
        calls[f"NumPy inverse {method} (PCHIP keys)"] = lambda m=method: pchip.inverse(*x, y, method=m)
        calls[f"NumPy inverse_hermite {method} (ratios 0-3)"] = (
            lambda m=method: pchip.inverse_hermite(*hermite_args, method=m))
        calls[f"NumPy Spline(knots).inverse {method}"] = lambda m=method: spline.inverse(queries, method=m)
    calls["NumPy CubicBezier.parameter"] = lambda: curves.parameter(bx)
    for name, seconds in median_of(calls, repeats).items():
        rows[name] = 1e9 * seconds / n

    # --- Spline.inverse on 1e6 keys, one query: JAX keeps its tables on the device
    big = Spline(np.cumsum(rng.uniform(0.0, 1.0, 1_000_000)))
    one = np.array([big.values[123_456] + 0.25])
    jone = jnp.asarray(one)
    for name, seconds in median_of({
            "NumPy Spline(1e6 keys).inverse, one query": lambda: big.inverse(one),
            "JAX Spline(1e6 keys).inverse, one query": lambda: big.inverse(jone, backend="jax").block_until_ready(),
    }, 9).items():
        rows[name] = 1e9 * seconds

    # --- SciPy per query ------------------------------------------------------
    scipy_spline = PchipInterpolator(knots, keys)
    sub = queries[:200]
    rows["SciPy PchipInterpolator.solve, per query"] = 1e9 * median_of(
        {"s": lambda: [scipy_spline.solve(v) for v in sub]}, 3)["s"] / sub.size

    # --- one call on Python floats ---------------------------------------------
    m = 1000
    pchip_rows = [tuple(float(v[i]) for v in (*x, y)) for i in range(m)]
    hermite_rows = [tuple(float(v[i]) for v in hermite_args) for i in range(m)]
    spline_rows = [float(v) for v in queries[:m]]
    bezier_rows = [(CubicBezier(float(p1x[i]), 0.0, float(p2x[i]), 1.0), float(bx[i])) for i in range(m)]
    segments = [CubicHermiteSpline([0.0, 1.0], [r[0], r[1]], [r[2], r[3]]) for r in hermite_rows]

    def loop(body, items):
        def run():
            for item in items:
                body(item)
        return run

    scalar_calls = {
        "SciPy CubicHermiteSpline([0, 1]).solve, one segment": loop(
            lambda item: item[0].solve(item[1], extrapolate=False), list(zip(segments, (r[4] for r in hermite_rows)))),
        "CubicBezier.parameter": loop(lambda item: item[0].parameter(item[1]), bezier_rows),
    }
    for method in ("fast", "accurate"):
        scalar_calls[f"inverse {method}"] = loop(lambda r, mm=method: pchip.inverse(*r, method=mm), pchip_rows)
        scalar_calls[f"inverse_hermite {method}"] = loop(
            lambda r, mm=method: pchip.inverse_hermite(*r, method=mm), hermite_rows)
        scalar_calls[f"Spline(1000 keys, knots).inverse {method}"] = loop(
            lambda v, mm=method: spline.inverse(v, method=mm), spline_rows)
    for name, seconds in median_of(scalar_calls, repeats).items():
        rows[f"one call: {name}"] = 1e9 * seconds / m
    compiled = timing.compiled_listing(calls_compiled)
    newton = compiled["newton"] if compiled else float("nan")
    rows["paper Newton, compiled C++ scalar loop, per call"] = newton

    # --- the table --------------------------------------------------------------
    width = max(len(k) for k in rows) + 2
    lines = [f"machine: {describe()['cpu']}, {os.cpu_count()} cores; numpy {np.__version__}, jax {jax.__version__}; "
             f"NPY_DISABLE_CPU_FEATURES={os.environ.get('NPY_DISABLE_CPU_FEATURES', '')!r} "
             f"XLA_FLAGS={os.environ.get('XLA_FLAGS', '')!r} NUMBA_CPU_NAME={os.environ.get('NUMBA_CPU_NAME', '')!r}; "
             "compiled kernel: "
             f"{'numba' if compiled_kernel.AVAILABLE else 'none (interpreted)'}",
             f"{n} elements per array row, {repeats} interleaved repeats (medians)", "",
             f"{'':{width}}  ns per inversion (per call for 'one call')"]
    lines += [f"{name:{width}}  {ns:12.1f}" for name, ns in rows.items()]
    lines += ["", f"{'first call of a new shape (JAX compile)':{width}}  seconds"]
    lines += [f"{name:{width}}  {s:12.2f}" for name, s in compile_s.items()]
    compile_first, load_first = first_use_seconds()
    lines += ["", f"{'first use of the compiled kernel (numba), a fresh process':{width}}  seconds",
              f"{'import pchip and every public inverse once, empty cache (compile)':{width}}  {compile_first:12.2f}",
              f"{'the same, the kernels loaded from the disk cache':{width}}  {load_first:12.2f}"]

    jax_fast = rows["JAX inverse fast"]
    scipy_one = rows["one call: SciPy CubicHermiteSpline([0, 1]).solve, one segment"]
    targets = []
    for name in ("inverse fast", "inverse accurate", "inverse_hermite fast", "inverse_hermite accurate",
                 "Spline(1000 keys, knots).inverse fast", "Spline(1000 keys, knots).inverse accurate",
                 "CubicBezier.parameter"):
        ns = rows[f"one call: {name}"]
        targets.append((f"one call {name} / compiled paper Newton", ns / newton, 25.0))
        targets.append((f"one call {name} / SciPy one-segment solve", ns / scipy_one, 1.0))
    array_rows = [k for k in rows if k.startswith("NumPy ") and "copy" not in k and "1e6 keys" not in k]
    for name in array_rows:
        targets.append((f"{name} / JAX inverse fast", rows[name] / jax_fast, 3.0))
    for family in ("inverse {} (PCHIP keys)", "inverse_hermite {} (ratios 0-3)", "Spline(knots).inverse {}"):
        fast, accurate = rows["NumPy " + family.format("fast")], rows["NumPy " + family.format("accurate")]
        targets.append((f"NumPy {family.format('accurate')} / fast", accurate / fast, 1.5))
        targets.append((f"NumPy {family.format('fast')} / accurate (fast never slower)", fast / accurate, 1.0))
    targets.append(("JAX bezier_parameter / JAX inverse_hermite fast",
                    rows["JAX bezier_parameter"] / rows["JAX inverse_hermite fast"], 2.0))
    targets.append(("JAX slowest first-call compile, seconds", max(compile_s.values()), 3.0))
    targets.append(("JAX Spline(1e6 keys) one query / NumPy's",
                    rows["JAX Spline(1e6 keys).inverse, one query"] / rows["NumPy Spline(1e6 keys).inverse, one query"],
                    2.0))
    targets.append(("JAX inverse fast / NumPy copy of the same bytes",
                    jax_fast / rows["NumPy copy of the 48 bytes an inversion reads and writes"], 2.0))
    speedup = rows["SciPy PchipInterpolator.solve, per query"] / rows["NumPy Spline(knots).inverse accurate"]
    twidth = max(len(t[0]) for t in targets) + 2
    lines += ["", f"{'target':{twidth}}  {'ratio':>9}  {'limit':>7}  met"]
    lines += [f"{name:{twidth}}  {ratio:9.2f}  {limit:7.2f}  {'yes' if ratio <= limit else 'NO'}"
              for name, ratio, limit in targets]
    lines.append(f"{'SciPy solve per query / NumPy Spline.inverse accurate':{twidth}}  {speedup:9.0f}  "
                 f"{'>= 1e4':>7}  {'yes' if speedup >= 1e4 else 'NO'}")
    missed = sum(r > lim for _, r, lim in targets) + (speedup < 1e4)
    lines.append(f"{len(targets) + 1 - missed} of {len(targets) + 1} targets met")
    table = "\n".join(lines)
    sys.stdout.write(table + "\n")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(table + "\n")
    if args.readme:
        from pchip.study.report import replace_block
        readme = Path(__file__).resolve().parents[1] / "README.md"
        readme.write_text(replace_block(readme.read_text(), "benchmark", "```\n" + table + "\n```"))


if __name__ == "__main__":
    main()
