"""What each surviving mutant of pchip/_core/bound.py does to the derived bounds (run by
scripts/mutation_report.py, inside mutmut's ``mutants/`` folder, on the mutated package).

bound.py is a derivation: its output is five constants (both certificates' relative and
absolute bounds and the float32 midpoint factor), rounded up to powers of two.  For each
mutant named on standard input (one per line) this switches the mutant on (mutmut's
trampolines read MUTANT_UNDER_TEST), imports bound.py again (what it computes at import is
the mutant's too), derives again and prints, as JSON, the unrounded
budgets before and after and whether the constants the code ships are still the derived
ones (the check of tests/test_bound.py::test_the_constants_are_the_derivation).
"""
from __future__ import annotations

import functools
import importlib
import json
import math
import os
import sys
from fractions import Fraction


def _clear(module):
    for value in vars(module).values():
        if isinstance(value, functools._lru_cache_wrapper):
            value.cache_clear()


def _hex(q):
    """A rational as hex numerator/denominator (exact; decimal strings of 4,300+ digits are refused)."""
    return f"{q.numerator:x}/{q.denominator:x}"


def _unhex(text):
    numerator, denominator = text.split("/")
    return Fraction(int(numerator, 16), int(denominator, 16))


def _derivation(bound, certificate):
    import numpy as np
    _clear(bound)
    budgets = [bound.budget(f)[:2] for f in (bound.DOUBLE, bound.DOUBLE_XLA)]
    rel64, abs64 = max(b[0] for b in budgets), max(b[1] for b in budgets)
    rel32, abs32, _ = bound.budget_single()
    derived, derived32 = bound.derive(), bound.derive_single()
    shipped = (Fraction(certificate.BOUND_RELATIVE) == derived[0]
               and Fraction(certificate.BOUND_ABSOLUTE) >= derived[1]
               and (Fraction(certificate.SINGLE_BOUND_RELATIVE), Fraction(certificate.SINGLE_BOUND_ABSOLUTE))
               == tuple(derived32)
               and Fraction(float(np.float32(certificate.SINGLE_MIDPOINT_FACTOR))) >= bound.midpoint_factor_single())
    return {"float64": math.log2(rel64), "float64 absolute": math.log2(abs64), "float32": math.log2(rel32),
            "float32 absolute": math.log2(abs32), "shipped": bool(shipped),
            "exact": [_hex(Fraction(v)) for v in (rel64, abs64, rel32, abs32)]}


def _reloaded():
    """bound.py imported again with the mutant switched on, so that what it computes at import
    (its formats, the float32 tangent error) is the mutant's too."""
    from pchip._core import bound
    return importlib.reload(bound)


def main():
    from pchip._core import certificate
    os.environ["MUTANT_UNDER_TEST"] = ""
    before = _derivation(_reloaded(), certificate)
    out = {"original": before}
    for name in (line.strip() for line in sys.stdin):
        if not name:
            continue
        os.environ["MUTANT_UNDER_TEST"] = name
        try:
            after = _derivation(_reloaded(), certificate)
            after["relative change"] = [float((_unhex(a) - _unhex(b)) / _unhex(b))
                                        for a, b in zip(after["exact"], before["exact"])]
            out[name] = after
        except Exception as error:          # a mutant that breaks the derivation outright
            out[name] = {"error": f"{type(error).__name__}: {error}"[:200]}
    os.environ["MUTANT_UNDER_TEST"] = ""
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
