"""The certificate's bound, recomputed from its error model (run: ``python -m pchip._core.bound``).

:func:`pchip._core.certificate.certify` accepts t1 when the computed
residuals at the two midpoints around it are beyond +-E, with
E = BOUND_RELATIVE * M + BOUND_ABSOLUTE and M the sum of the residual's
absolute terms.  This module derives both constants from the operations the
certificate performs, with exact rational arithmetic (``fractions``), so the
constants in the code are a computation, not prose:
``tests/test_certificate.py`` checks that :func:`derive` gives the code's
relative constant exactly and an absolute one no larger than the code's.

The error model (u = 2^-53, the unit roundoff of a double):

* an error-free transformation (TwoSum, Dekker's TwoProduct) is exact;
* a sloppy double-double addition (Hida, Li & Bailey) errs by at most
  2 u^2 (|a| + |b|); a double-double times double product by at most
  2 u^2 |a b|;
* a double operation errs by at most u of its result, and k of them in a
  row by gamma_k = k u / (1 - k u) (Higham, *Accuracy and Stability*, 3.1);
* the harmonic tangents reach 2^-100 of themselves
  (:func:`pchip._core.tangents.double_double`, ``tests/test_certificate.py``);
* after normalisation max(|x1|, |x2|) is in [1/2, 1), the tangents are at
  most 3 d1 and d1 <= 2, t is in [2^-960, 1] and the Newton correction
  |h| <= 2^-49 t + ulp(t) / 2 <= (2^-49 + 2^-53) t;
* underflow, or XLA's flush to zero, loses at most 2^-1022 per operation,
  and a lost quantity reaches the residual times at most 16.

The margin: the bound is 2^4 times the smallest power of two above the
budget, so that a slip in the model by a factor below 16 still leaves the
certificate sound.
"""
from __future__ import annotations

import math
from fractions import Fraction

__all__ = ["MARGIN", "budget", "derive", "budget_single", "derive_single"]

U = Fraction(1, 2 ** 53)
MARGIN = 16


def _gamma(k):
    return k * U / (1 - k * U)


def budget():
    """(relative, absolute, items): the certificate's error budget, item by item.

    Relative items are multiples of M; the absolute item is in units of 1.
    """
    dd_add = 2 * U ** 2                 # per sloppy addition, relative to |a| + |b| <= M
    dd_mul = 2 * U ** 2                 # per dd-times-double product, relative to |a b| <= M
    items = {
        # A = (m1 + m2) - 2 d1 and B = (3 d1 - 2 m1) - m2: four additions and
        # one product, each bounded by its share of M's t^2 and t^3 terms.
        "coefficients A, B": 4 * dd_add + dd_mul,
        # Horner: three products by t and three additions, each partial
        # result bounded by M.
        "Horner residual r(t0)": 3 * (dd_mul + dd_add),
        # The last sum s + (e + r_lo) after TwoSum(r_hi, correction).
        "shifted residual sum": dd_add,
        # m1, m2 within 2^-100 of themselves; their terms are part of M.
        "harmonic tangents": Fraction(1, 2 ** 100),
        # correction = h (P'(t0) + h (P''/2 + h A)) in double: P' from its
        # absolute terms (at most 3 M / t), six operations in a row, times |h|.
        "h P'(t0) in double": (Fraction(1, 2 ** 49) + Fraction(1, 2 ** 53)) * 3 * _gamma(6),
    }
    relative = sum(items.values())
    operations = 130                    # the certificate's double operations, counted in certify and residual_dd
    absolute = operations * 16 * Fraction(1, 2 ** 1022)
    return relative, absolute, items


U_SINGLE = Fraction(1, 2 ** 24)
#: The float-float harmonic tangents of the float32 kernel (:mod:`pchip._jax32`) reach 2^-43 of
#: themselves in ``tests/test_jax32.py``; the budget takes twice that.
SINGLE_TANGENT_ERROR = Fraction(1, 2 ** 42)


def budget_single():
    """(relative, absolute, items): the float32 certificate's budget (:mod:`pchip._jax32`).

    The float32 kernel evaluates the residual directly at the two float32
    midpoints around its Newton iterate t1, each midpoint an exact float-float
    pair (t1, +-ulp / 2), by Horner's rule in float-float (u = 2^-24):

    * coefficients A, B: four sloppy float-float additions (2 u^2 each) and
      one float-float times float product (2 u^2), each relative to its share of M;
    * Horner: three float-float times float-float products (the dropped
      lo * lo and two rounded cross terms, 5 u^2 with the renormalisation)
      and three additions (2 u^2), each partial result bounded by M;
    * the harmonic tangents (:data:`SINGLE_TANGENT_ERROR`) and a neighbour
      beyond 2^48 d1 replaced by 2^48 d1 (the tangent moves by 2^-48 of itself);
    * flush to zero: after normalisation (max(|x1|, |x2|) in [1/2, 1)) a key
      or a result below 2^-126 is lost, 2^-126 per operation of about 150
      and 2^-125 per input, reaching the residual times at most 16.
    """
    u2 = U_SINGLE ** 2
    items = {
        "coefficients A, B": 4 * 2 * u2 + 2 * u2,
        "Horner at a float-float midpoint": 3 * (5 * u2 + 2 * u2),
        "harmonic tangents": SINGLE_TANGENT_ERROR,
        "neighbour cap 2^48 d1": Fraction(1, 2 ** 48),
    }
    relative = sum(items.values())
    absolute = 150 * 16 * Fraction(1, 2 ** 126) + 5 * 16 * Fraction(1, 2 ** 125)
    return relative, absolute, items


def derive_single():
    """(relative, absolute) bound of the float32 certificate, from :func:`budget_single` with :data:`MARGIN`."""
    relative, absolute, _ = budget_single()
    return MARGIN * _power_above(relative), MARGIN * _power_above(absolute)


def _power_above(v):
    """The smallest power of two >= v (exactly, for a positive Fraction)."""
    k = math.ceil(math.log2(v))
    while Fraction(2) ** k < v:
        k += 1
    while Fraction(2) ** (k - 1) >= v:
        k -= 1
    return Fraction(2) ** k


def derive():
    """(BOUND_RELATIVE, smallest sound BOUND_ABSOLUTE) from :func:`budget` with :data:`MARGIN`."""
    relative, absolute, _ = budget()
    return MARGIN * _power_above(relative), MARGIN * _power_above(absolute)


if __name__ == "__main__":                               # pragma: no cover
    rel, ab, parts = budget()
    lines = [f"{name:28s} 2^{math.log2(v):8.3f} M" for name, v in parts.items()]
    lines.append(f"{'total (relative)':28s} 2^{math.log2(rel):8.3f} M")
    lines.append(f"{'total (absolute)':28s} 2^{math.log2(ab):8.3f}")
    r, a = derive()
    lines.append(f"bound: 2^{math.log2(r):.0f} M + 2^{math.log2(a):.0f} (margin {MARGIN})")
    rel, ab, parts = budget_single()
    lines += [f"float32 {name:20s} 2^{math.log2(v):8.3f} M" for name, v in parts.items()]
    r, a = derive_single()
    lines.append(f"float32 bound: 2^{math.log2(r):.0f} M + 2^{math.log2(a):.0f} (margin {MARGIN})")
    import sys
    sys.stdout.write("\n".join(lines) + "\n")
