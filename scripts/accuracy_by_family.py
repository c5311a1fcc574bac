"""Worst error of each method per input family, in ulps of the exact root (exact measure).

    python scripts/accuracy_by_family.py [--quick]

Not a test (``make test`` asserts the bars; this prints the numbers): for
each family the number of cases with y strictly inside the segment, and for
``fast`` and ``accurate`` (NumPy, and ``accurate`` in JAX) the largest
|t - t*| in units of the spacing of the doubles around t*, from the exact
oracle (``tests/fraction_oracle.py``), with the share of correctly rounded results.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))          # the tests' independent oracle
import fraction_oracle as oracle  # noqa: E402

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)      # pchip.jax computes in float64

from pchip import inverse, paper  # noqa: E402
from pchip import jax as pj  # noqa: E402
from pchip.study.sampling import adversarial, sample, whole_range  # noqa: E402

#: The order of the rows of one round of pchip.study.sampling.adversarial.
ADVERSARIAL_ROUND = (["y at, next to, 3 ulps from a key"] * 6 + ["flat end tangents, y near an end"] * 8
                     + ["tiny span far from zero"] + ["very unequal neighbour steps"] * 2
                     + ["decreasing segment"] + ["subnormal and huge scales"] * 4)


def families(quick):
    n = 2000 if quick else 10_000
    rng = np.random.default_rng(7)
    out = {}
    for distribution in ("unordered", "increasing"):
        x, t0 = sample(distribution, n, rng)
        out[f"random {distribution}"] = np.vstack([x, paper.pchip(*x, t0)])
    cases = adversarial()
    labels = np.array(ADVERSARIAL_ROUND * (cases.shape[1] // len(ADVERSARIAL_ROUND)))
    for label in dict.fromkeys(ADVERSARIAL_ROUND):
        out[f"adversarial: {label}"] = cases[:, labels == label]
    out["whole double range (pchip.study.sampling.whole_range)"] = whole_range(
        10 * n, np.random.default_rng(2026))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller samples")
    args = parser.parse_args(argv)
    print("| family | cases (y inside) | fast: worst ulps | accurate: worst ulps | accurate correctly rounded (%) "
          "| JAX accurate = NumPy |")
    print("|---|---|---|---|---|---|")
    for name, cases in families(args.quick).items():
        inside = np.array([oracle.convention(c[1], c[2], c[4], c[0], c[3]) is None for c in cases.T.tolist()])
        cases = cases[:, inside]
        fast = inverse(*cases, method="fast")
        accurate = inverse(*cases)
        same = np.array_equal(np.asarray(pj.inverse(*cases)), accurate)
        worst = {}
        rounded = 0
        for label, t in (("fast", fast), ("accurate", accurate)):
            errors = [oracle.ulp_distance(*c, ti) for c, ti in zip(cases.T.tolist(), t.tolist())]
            worst[label] = float(max(errors))
            if label == "accurate":
                rounded = 100.0 * float(np.mean([e <= 0.5 for e in errors]))
        print(f"| {name} | {cases.shape[1]} | {worst['fast']:.3g} | {worst['accurate']:.3g} | {rounded:.2f} "
              f"| {'yes' if same else 'NO'} |")


if __name__ == "__main__":
    main()
