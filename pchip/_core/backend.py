"""The Backend protocol: every primitive the core's functions use, written once with its contract.

The core (:mod:`~pchip._core.candidates`, :mod:`~pchip._core.certificate`,
:mod:`~pchip._core.inversions`, :mod:`pchip.piecewise`) is written against a
backend object ``be``: ``+ - * /`` and comparisons on the values themselves,
everything else through ``be``.  A backend is where that code runs:

========================  =======================================================
backend                   module
========================  =======================================================
``numpy``, ``scalar``     :mod:`pchip._core.backends.interpreted` (NumPy arrays, Python floats)
``compiled``              :mod:`pchip._core.backends.compiled` (numba, element by element)
``jax``                   :mod:`pchip._core.backends.jax` (float64, JAX's 64-bit mode)
``jax-float32``           :mod:`pchip._core.backends.jax` (JAX's default mode; see :data:`FLOAT32_JAX_OMITS`)
``numpy-float32``         :mod:`pchip._core.backends.interpreted` (the float32 kernel on NumPy, without JAX)
========================  =======================================================

Every backend performs the same IEEE operations in the same order, so where
the arithmetic is the same the bits are the same (``tests/test_backends.py``
runs one set of cases on every backend and compares the bits).  What a backend
may not do the same way is stated in each contract: XLA's threads flush
subnormal operands and results to zero, so comparisons and scalings there are
read from the bit patterns (:mod:`pchip._core.bits`).  A new backend (a SIMD
loop, a C port, a GPU kernel) is one class that declares these names and passes
that test.
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

__all__ = ["Backend", "PRIMITIVES", "ELEMENTWISE", "FLOAT32_JAX_OMITS"]


@runtime_checkable
class Backend(Protocol):
    """The primitives of a backend.  ``v``, ``a``, ``b``: numbers or arrays of the backend's
    kind (one shape); ``c``, ``mask``: booleans of that shape; ``k``, ``e``: integers."""

    #: The backend's name, and its :class:`~pchip._core.formats.Format`.
    name: str
    fmt: object

    # --- selection and IEEE elementwise operations (NaN handling as NumPy's) ---
    def where(self, c, a, b):
        """a where c, else b (both are computed: an array select, or a conditional)."""

    def clip(self, v, lo, hi):
        """v limited to [lo, hi]; NaN passes through (the sign of a zero between zeros: unspecified)."""

    def abs(self, v):
        """|v|."""

    def sqrt(self, v):
        """The correctly rounded square root (NaN below 0)."""

    def maximum(self, a, b):
        """The larger; NaN from either side propagates (np.maximum); max(0, -0): either zero."""

    def minimum(self, a, b):
        """The smaller; NaN from either side propagates (np.minimum); min(0, -0): either zero."""

    def isfinite(self, v):
        """Neither infinite nor NaN."""

    def isnan(self, v):
        """NaN."""

    def nextafter(self, a, b):
        """The next number after a towards b (the flushing backends: where a, b and the result
        are normal or zero)."""

    def logical_not(self, c):
        """not c, elementwise."""

    def divide(self, a, b):
        """a / b where the quotient may be off by an ulp or two (JAX: a * (1 / b), which fuses, so
        there only where 1 / b is normal: the core divides by O(1) quantities of rescaled data);
        division by 0 gives +-inf or NaN, never an exception."""

    def reciprocal(self, v):
        """1 / v, correctly rounded (1 / 0 = inf)."""

    def reciprocal_fused(self, v):
        """1 / v within about an ulp, from operations a compiler fuses (JAX: :mod:`pchip.fusible`)."""

    def log(self, v):
        """The natural logarithm (log 0 = -inf, NaN below 0), subnormal v included."""

    def opaque(self, v):
        """v, hidden from a compiler's constant folding (XLA folds (1 + v) - 1 to v)."""

    def split(self, v):
        """(hi, lo), v = hi + lo exactly, with halves short enough that the product of any two
        is exact (Dekker's split in float64; JAX float32: the significand masked, so that no
        multiply-add contraction can touch it).  :mod:`pchip._core.doubleword`'s fusion-proof forms."""

    def two_prod(self, a, b, b_split=None):
        """(p, e) with p + e = a b (``b_split = split(b)`` may be passed when b is reused): exactly (Dekker's TwoProduct, p = fl(a b)) where no compiler
        contracts or duplicates a product (NumPy, Python floats, numba); within about u^2 |a b|
        on JAX, where XLA does (:func:`pchip._core.doubleword.two_prod_of`)."""

    # --- exponents, read without trusting subnormal arithmetic where the backend flushes ---
    def frexp(self, v):
        """(m, e) with v = m 2^e, 1/2 <= |m| < 1 for normal v (0: (0, 0); the flushing backends
        read subnormals as 0; inf and NaN: e = 0)."""

    def ldexp(self, v, k):
        """v 2^k rounded once, exact where the result is normal (JAX: two exponent factors)."""

    def exponent_where(self, c, a, b):
        """``where`` on integer exponents."""

    # --- order, exact for subnormals on every backend (from the bits where the FPU flushes);
    #     a NaN operand gives an unspecified answer (the callers mask NaN first) ---
    def less(self, a, b):
        """a < b."""

    def less_equal(self, a, b):
        """a <= b."""

    def equal(self, a, b):
        """a == b (-0 == +0)."""

    def searchsorted(self, sorted_keys, v):
        """The index of the first key >= v (NumPy's side="left"), subnormals ordered exactly."""

    # --- control: rare branches skipped where the backend can tell ---
    def some(self, mask):
        """Whether any element is set (traced backends: always True)."""

    def every(self, mask):
        """Whether all elements are set (traced backends: always False)."""

    # --- the solver's scalings and its exact fallback ---
    def rescale(self, x1, x2, *others):
        """((x1, x2, *others) times 2^-64 where max(|x1|, |x2|) > 2^1000, times 2^128 where it is
        below 2^-960, else as is (exact), the mask of the scaled-down elements)."""

    def normalise(self, x1, x2, *others):
        """(x1, x2, *others) times 2^-e so that max(|x1|, |x2|) is in [1/2, 1), then negated where
        x2 < x1 (so that x2 >= x1); exact where the results are normal."""

    def host_fix(self, encoded, fix, args):
        """``encoded`` (t, or -1 - t where undecided) with its undecided elements replaced by
        ``fix(*args, t)`` (the exact fallback, run on the host)."""


def _declared():
    names = [n for n, v in vars(Backend).items() if callable(v) and not n.startswith("_")]
    return tuple(names)


#: Every primitive's name, in the protocol's order.
PRIMITIVES = _declared()
#: The primitives that act element by element on numbers (the conformance test's cases).
ELEMENTWISE = ("where", "clip", "abs", "sqrt", "maximum", "minimum", "isfinite", "isnan", "nextafter",
               "logical_not", "divide", "reciprocal", "reciprocal_fused", "opaque", "frexp", "ldexp", "less",
               "less_equal", "equal")
#: What the float32 JAX backend leaves out: its kernel (:mod:`pchip._jax32`) normalises from the
#: bits and settles on the host itself (today's one remaining difference between the precisions).
FLOAT32_JAX_OMITS = ("log", "searchsorted", "rescale", "host_fix")
