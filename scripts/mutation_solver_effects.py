"""What each surviving mutant of the solver's core does to its answers (run by
scripts/mutation_report.py, inside mutmut's ``mutants/`` folder, on the mutated package).

For each mutant named on standard input (one per line) this switches the mutant on
(mutmut's trampolines read MUTANT_UNDER_TEST) and inverts a fixed sample larger than the
tests' (float64 PCHIP keys over the whole range and the adversarial families, Hermite
segments, CSS timing functions, the same in float32 through NumPy and through the float32
kernel on NumPy), then prints, as JSON, per mutant: whether ``accurate`` gave the same bits
as without the mutant, the largest distance of ``fast`` from the unmutated ``accurate`` in
ulps (the contract: 8 float64, 2 float32), whether anything raised, and how many elements
went to the exact fallback.  ``accurate`` is correctly rounded without the mutant (the
tests say so), so the same bits mean the mutant changed no answer on the sample.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np

N = 4000


def _sample():
    from pchip.study.sampling import adversarial, whole_range
    rng = np.random.default_rng(2027)
    pchip64 = np.hstack([whole_range(N, rng), adversarial(rounds=10)])
    x1 = rng.uniform(-4, 4, N)
    x2 = x1 + rng.uniform(1e-3, 4, N)
    d = x2 - x1
    m1, m2 = d * rng.choice([0.0, 0.5, 1.0, 2.0, 2.9], N), d * rng.choice([0.0, 1.0, 2.5], N)
    y = x1 + d * rng.random(N)
    hermite = np.vstack([x1, x2, m1, m2, y])
    bezier = np.vstack([rng.random(N), rng.random(N), rng.random(N) ** 3])
    with np.errstate(all="ignore"):
        keys32 = np.sort(rng.uniform(-1, 1, (4, N)), axis=0).astype(np.float32)
        y32 = (keys32[1] + (keys32[2] - keys32[1]) * rng.random(N)).astype(np.float32)
    return pchip64, hermite, bezier, np.vstack([keys32, y32[None]])


def _ulps(a, b):
    """The largest distance in ulps (NaN to NaN: 0; NaN to a number: 2^62)."""
    from pchip._core.bits import ordered
    from pchip._core.formats import FLOAT32, FLOAT64
    fmt = FLOAT64 if a.dtype == np.float64 else FLOAT32
    apart = np.abs(ordered(a, fmt).astype(np.int64) - ordered(b, fmt).astype(np.int64))
    d = np.where(np.isfinite(a) & np.isfinite(b), apart, np.where(np.isnan(a) & np.isnan(b), 0, 2 ** 62))
    return int(d.max()) if d.size else 0


def _answers(sample):
    import pchip
    from pchip._core import exact, inversions
    from pchip._core.backends.interpreted import NUMPY32
    pchip64, hermite, bezier, pchip32 = sample
    calls = []
    real = exact.pchip_roots, exact.hermite_roots, exact.bezier_roots

    def counting(fn):
        return lambda *a: calls.append(a[0].size) or fn(*a)

    exact.pchip_roots, exact.hermite_roots, exact.bezier_roots = (counting(f) for f in real)
    out = {}
    try:
        with np.errstate(all="ignore"):
            for method in ("accurate", "fast"):
                out[f"pchip {method}"] = pchip.inverse(*pchip64, method=method)
                out[f"hermite {method}"] = pchip.inverse_hermite(*hermite, method=method)
                out[f"float32 {method}"] = pchip.inverse(*pchip32, method=method)
                out[f"kernel32 {method}"] = inversions.pchip_encoded_direct(NUMPY32, *pchip32, method == "accurate")
            out["bezier accurate"] = np.array([pchip.CubicBezier(a, 0.0, b, 1.0).parameter(v)
                                               for a, b, v in bezier.T[:500].tolist()])
    finally:
        exact.pchip_roots, exact.hermite_roots, exact.bezier_roots = real
    return out, sum(calls)


def _effect(base, got):
    same = all(np.array_equal(base[k].view(np.uint8), got[k].view(np.uint8))
               for k in base if k.endswith("accurate") and not k.startswith("kernel32"))
    kernel = got["kernel32 accurate"]
    decided = ~(kernel <= -1)
    kernel_right = bool(np.array_equal(kernel[decided], base["float32 accurate"][decided]))
    fast = max(_ulps(got[f"{k} fast"], base[f"{k} accurate"]) for k in ("pchip", "hermite"))
    fast32 = _ulps(got["float32 fast"], base["float32 accurate"])
    kdec = ~(got["kernel32 fast"] <= -1)
    fast32k = _ulps(got["kernel32 fast"][kdec], base["float32 accurate"][kdec])
    return {"accurate same": bool(same), "kernel decides right": kernel_right,
            "kernel decided": float(decided.mean()), "fast ulps": fast, "float32 fast ulps": max(fast32, fast32k)}


def main():
    os.environ["MUTANT_UNDER_TEST"] = ""
    sample = _sample()
    base, base_calls = _answers(sample)
    out = {"original": dict(_effect(base, base), fallbacks=base_calls)}
    for name in (line.strip() for line in sys.stdin):
        if not name:
            continue
        os.environ["MUTANT_UNDER_TEST"] = name
        try:
            got, calls = _answers(sample)
            out[name] = dict(_effect(base, got), fallbacks=calls)
        except Exception as error:
            out[name] = {"error": f"{type(error).__name__}: {error}"[:200]}
        finally:
            os.environ["MUTANT_UNDER_TEST"] = ""
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
