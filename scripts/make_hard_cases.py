"""Writes pchip/_core/hard_cases.json: the inversions hardest for the certificate.

Run ``python scripts/make_hard_cases.py`` to regenerate (deterministic).  Each
case carries the correctly rounded answer from the independent oracle
(``tests/fraction_oracle.py``, integers and fractions only), so the file is ground
truth that ``tests/test_certificate.py`` reads, as correct-rounding libraries
commit their hard cases:

* ``pchip``: exact ties and near-ties (linear keys +-2^k: t* = 1/2 + y/2^(k+1)),
  curved near-ties (the root within about 2^-54 ulps of a midpoint), subnormal
  and huge keys, infinite neighbours;
* ``hermite``: t^3 and 1 - (1 - t)^3 ends (tangent ratios 0 and 3), flat
  inflections (both ratios 3), subnormal segments with steep tangents;
* ``bezier``: x(t) = t^3, 1 - (1 - t)^3, the flat inflection (1, ., 0, .),
  tiny x down to the smallest subnormal.

Values are stored as hex strings (float.hex), exact.
"""
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))          # the tests' independent oracle
import fraction_oracle as oracle  # noqa: E402
from test_whole_range import _ties_and_near_ties  # noqa: E402

OUT = HERE.parent / "pchip" / "_core" / "hard_cases.json"


def hexes(values):
    return [float(v).hex() for v in values]


def main():
    rng = np.random.default_rng(2026)
    pchip = list(_ties_and_near_ties())
    tiny = 5e-324
    pchip += [(-3 * tiny, -tiny, tiny, 3 * tiny, 0.0), (0.0, 0.0, 2 * tiny, 5 * tiny, tiny),
              (-1e308, -1.7e308 / 2, 1.7e308, 1.75e308, 1e308), (-math.inf, 0.0, 1.0, math.inf, 0.3),
              (-1.0, 0.0, 1.0, 2.0, 1e-310), (0.0, 1e-300, 1.0, 1e300, 0.5)]
    for _ in range(40):
        k = int(rng.integers(-1070, 1020))
        keys = np.sort(np.ldexp(rng.uniform(-1, 1, 4), k))
        pchip.append((*keys, keys[1] + (keys[2] - keys[1]) * rng.random() ** 8))
    hermite = []
    for k in (0, -1000, 1000, -1070):
        d = math.ldexp(1.0, k)
        for m1, m2 in ((0.0, 3 * d), (3 * d, 0.0), (3 * d, 3 * d), (0.0, 0.0)):
            for y in (10.0 ** -np.arange(1, 300, 23)).tolist() + [0.5, 0.5 + 2 ** -30, 1 - 1e-9]:
                hermite.append((0.0, d, m1, m2, math.ldexp(y, k)))
    hermite += [(-1.93e-322, -1.83e-322, 3e-323, 3e-323, -1.9e-322)]
    bezier = []
    for p1x, p2x in ((0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0), (1 / 3, 2 / 3), (0.42, 0.58)):
        for x in (10.0 ** -np.arange(0.5, 324, 17)).tolist() + [5e-324, 0.5, 1 - 1e-12, 1 - 2 ** -53]:
            bezier.append((p1x, p2x, x))
    data = {
        "about": "Hard cases of the certified inverse with the oracle's correctly rounded answers "
                 "(scripts/make_hard_cases.py writes it, tests/test_certificate.py reads it).",
        "pchip": [hexes(c) + [oracle.expected(*c).hex()] for c in pchip],
        "hermite": [hexes(c) + [oracle.expected_hermite(*c).hex()] for c in hermite],
        "bezier": [hexes(c) + [oracle.expected_bezier(*c).hex()] for c in bezier],
    }
    OUT.write_text(json.dumps(data, indent=0) + "\n")
    return OUT


if __name__ == "__main__":
    main()
