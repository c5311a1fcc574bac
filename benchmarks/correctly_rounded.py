"""What the correctly rounded libm costs the study (a benchmark, not a test).

Times the paper's analytic inverse (InvPCHIP_Poly3, Fig. 11) on one batch of
random segments with NumPy's own pow, atan2, cos and sin and with
:mod:`pchip.study.correctly_rounded`, and reports the share of elements the
long double test could not decide (evaluated with MPFR) and how many results
differ.  Then, for each function, the share of random arguments (atan2 and
cos on U(-3, 3), pow of U(0, 3) to the 1/3) where NumPy's own result is not
the correctly rounded one.  Medians of interleaved repeats, one run.

    python benchmarks/correctly_rounded.py [N]
"""
import sys
import time

import numpy as np

from pchip import paper
from pchip.backend import NUMPY
from pchip.study import correctly_rounded as cr
from pchip.study.platform_record import describe
from pchip.study.sampling import sample


def main(n=200_000, repeats=5):
    x, t0 = sample("unordered", n, np.random.default_rng(0))
    y = paper.pchip(*x, t0)
    times = {"NumPy's libm": [], "correctly rounded": []}
    results = {}
    with np.errstate(all="ignore"):
        for _ in range(repeats):
            for name, be in (("NumPy's libm", NUMPY), ("correctly rounded", cr.BACKEND)):
                start = time.perf_counter()
                results[name] = paper.inv_pchip_poly3.kernel(be, *x, y)
                times[name].append(time.perf_counter() - start)
    p = describe()
    print(f"machine: {p['cpu']}, {p['cores']} cores; NumPy {p['numpy']} dispatching to {p['numpy_simd']}, "
          f"{p['libc']}, gmpy2 {p['gmpy2']}")
    print(f"{n} analytic inversions, {repeats} interleaved repeats (medians)")
    for name, ts in times.items():
        print(f"  {name:20s} {1e9 * np.median(ts) / n:8.0f} ns per inversion")
    ratio = np.median(times["correctly rounded"]) / np.median(times["NumPy's libm"])
    differ = int(np.sum(results["NumPy's libm"] != results["correctly rounded"]))
    print(f"  ratio {ratio:.1f}x; results that differ: {differ}")
    for name, (count, share) in cr.fallback_share().items():
        if count:
            print(f"  {name}: {100 * share:.2f} % of {count} elements evaluated with MPFR")
    rng = np.random.default_rng(0)
    a, b = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
    with np.errstate(all="ignore"):
        pairs = {"arctan2": (np.arctan2(a, b), cr.arctan2(a, b)), "cos": (np.cos(a), cr.cos(a)),
                 "sin": (np.sin(a), cr.sin(a)),
                 "power": (np.power(np.abs(a), 1 / 3), cr.power(np.abs(a), 1 / 3))}
    print(f"NumPy's own result is not the correctly rounded one, on {n} random arguments:")
    for name, (numpy_value, correct) in pairs.items():
        print(f"  {name:8s} {100 * np.mean(numpy_value != correct):6.2f} %")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200_000)
