"""The certificates' bounds (pchip._core.bound): each rule against the code, the constants against
the derivation, and the bounds against the certificates' behaviour.

* The rules bound what the code does (measured <= derived): the fused reciprocal over every
  float32 significand of a binade (a proof for float32: the first guess and the Newton steps scale
  with the binade) and its first guess in both formats; the float32 TwoProduct, products and
  sums; the harmonic tangents of both precisions, NumPy and XLA.
* The operation counts come from the code (a counting number, the jaxpr's backward slice; the
  float32 kernel's, recorded in pchip._core.bound, are checked to be the jaxpr's).
* The code's constants are the derivation's.
* Behaviour: inputs whose exact margin (the residual at the midpoint next to the root, in
  fractions) is a known multiple of the bound: well below it the certificate stays undecided,
  2^4 above it decides.  A bound shrunk or grown by 2^8 in either precision fails here.
"""
from __future__ import annotations

import math
from fractions import Fraction

import jax
import numpy as np
import pytest

import pchip
from pchip import _jax32, fusible
from pchip._core import bound, certificate, doubleword, tangents
from pchip._core import inversions
from pchip._core.backends.interpreted import NUMPY, NUMPY32
from pchip._core.backends.jax import BACKEND as JAX64
from pchip._core.backends.jax import BACKEND32

F32 = np.float32


@pytest.fixture(autouse=True)
def _derived_afresh():
    """The derivation's one cache (bound.operations, filled at import) emptied: each test derives
    from the code as it is when the test runs (a mutant switched on after import included)."""
    bound.operations.cache_clear()


def relative_errors(got_hi, got_lo, exact):
    """max |hi + lo - exact| / |exact| over the rows, in fractions."""
    return max(abs(Fraction(float(high)) + Fraction(float(low)) - e) / abs(e)
               for high, low, e in zip(np.ravel(got_hi), np.ravel(got_lo), exact))


# --- the rules against the code ------------------------------------------------------------

@pytest.mark.parametrize("constants, f", [(fusible._FLOAT64, bound.DOUBLE), (fusible._FLOAT32, bound.SINGLE)],
                         ids=["float64", "float32"])
def test_the_first_guess_is_within_the_model(constants, f):
    assert bound.first_guess_error(constants.magic, f) <= bound.FIRST_GUESS
    if f is bound.SINGLE:            # every significand: the discrete maximum, under the continuous one
        a = (np.arange(2 ** 23, dtype=np.uint32) | np.uint32(127 << 23)).view(F32)
        r0 = (np.uint32(constants.magic) - a.view(np.uint32)).view(F32)
        worst = np.max(np.abs(a.astype(float) * r0.astype(float) - 1.0))       # exact in float64
        assert bound.first_guess_error(constants.magic, f) - Fraction(2 ** -20) < Fraction(worst) \
            <= bound.first_guess_error(constants.magic, f)


def test_the_float32_reciprocal_over_every_significand_of_binades():
    recip = jax.jit(fusible.reciprocal)
    derived = bound.reciprocal_error(bound.SINGLE)
    for exponent in (127, 127 - 90, 127 + 90):
        a = (np.arange(2 ** 23, dtype=np.uint32) | np.uint32(exponent << 23)).view(F32)
        r = np.asarray(recip(a))
        assert r.dtype == F32
        worst = np.max(np.abs(a.astype(float) * r.astype(float) - 1.0))         # exact in float64
        assert Fraction(worst) <= derived, (exponent, worst)
    assert worst > 2.0 ** -25                # what it measures: the error reaches about u


def test_the_float64_reciprocal_is_within_its_bound():
    rng = np.random.default_rng(50)
    a = np.ldexp(rng.uniform(1.0, 2.0, 20000), rng.integers(-60, 60, 20000))
    for recip in (jax.jit(fusible.reciprocal), fusible.reciprocal):
        r = np.asarray(recip(a))
        worst = max(abs(Fraction(float(x)) * Fraction(float(y)) - 1) for x, y in zip(a, r))
        assert worst <= bound.reciprocal_error(bound.DOUBLE), float(worst)


def test_the_float32_float_float_operations_are_within_their_rules():
    rng = np.random.default_rng(51)
    n = 3000

    def pair():                              # normalised by TwoSum: |lo| <= u |hi|
        hi = (rng.uniform(0.5, 1.0, n) * np.exp2(rng.integers(-20, 20, n))).astype(F32)
        lo = (hi.astype(float) * rng.uniform(-1, 1, n) * 2.0 ** -24).astype(F32)
        return tuple(np.asarray(v) for v in jax.jit(doubleword.two_sum)(hi, lo))

    (ah, al), (bh, bl) = pair(), pair()
    f = bound.SINGLE
    be = BACKEND32                          # the float32 kernel's float-float forms are the core's

    def mul(x, y):
        return doubleword.dw_mul(be, x, y)
    cases = [  # (operation, operands, derived, exact result, what the rule is relative to)
        (be.two_prod, (ah, bh), bound.two_product_error(f), lambda i: F(ah[i]) * F(bh[i]), np.abs(ah * bh)),
        (mul, ((ah, al), (bh, bl)), bound.mul_error(f),
         lambda i: (F(ah[i]) + F(al[i])) * (F(bh[i]) + F(bl[i])), np.abs(ah * bh)),
        (lambda x, f: doubleword.dw_mul_word(be, x, f), ((ah, al), bh), bound.mul_double_error(f),
         lambda i: (F(ah[i]) + F(al[i])) * F(bh[i]), np.abs(ah * bh)),
        (doubleword.dd_add_sloppy, ((ah, al), (bh, bl)), bound.add_error(f),
         lambda i: F(ah[i]) + F(al[i]) + F(bh[i]) + F(bl[i]), np.abs(ah) + np.abs(bh)),
    ]
    for op, operands, derived, exact, scale in cases:
        hi, lo = (np.asarray(v) for v in jax.jit(op)(*operands))
        worst = max(abs(F(hi[i]) + F(lo[i]) - exact(i)) / F(scale[i]) for i in range(n))
        assert worst <= derived, (op.__name__, float(worst), float(derived))
        assert worst > derived / 2 ** 6 or worst == derived == 0, (op.__name__, float(worst), float(derived))


def F(v):
    """A float32 or float64 value as a Fraction."""
    return Fraction(float(v))


def _steps(rng, n, span):
    """Positive steps: seg in [1/2, 2) (any d1 scales so), the neighbour 2^(+-span) times it."""
    seg = rng.uniform(0.5, 2.0, n)
    return seg, seg * np.exp2(rng.uniform(-span, span, n))


def test_the_float64_tangents_are_within_the_derived_error():
    rng = np.random.default_rng(52)
    seg, other = _steps(rng, 4000, 60)
    other[:200] = seg[:200] * 2.0 ** 112 * rng.uniform(1, 4, 200)        # beyond the cap
    exact = [2 * Fraction(g) * Fraction(o) / (Fraction(g) + Fraction(o)) for g, o in zip(seg, other)]
    derived = bound.tangent_error(bound.DOUBLE, "dd")

    def numpy_tangent(g, o):
        return tangents.double_double(NUMPY, (g, 0.0 * g), (o, 0.0 * o))

    xla = jax.jit(lambda g, o: tangents.double_double(JAX64, (g, 0.0 * g), (o, 0.0 * o)))
    for tangent in (numpy_tangent, xla):
        hi, lo = tangent(seg, other)
        worst = relative_errors(hi, lo, exact)
        assert worst <= derived, float(worst)
    assert worst > derived / 2 ** 8          # the measurement sees the errors it bounds


def test_the_float32_tangents_are_within_the_derived_error():
    rng = np.random.default_rng(53)
    seg, other = (v.astype(F32) for v in _steps(rng, 20000, 30))
    other[:500] = (seg[:500] * 2.0 ** 50).astype(F32)                   # beyond the cap
    hi, lo = jax.jit(lambda g, o: tangents.double_word(BACKEND32, (g, 0.0 * g), (o, 0.0 * o), _jax32.CAP))(seg, other)
    exact = [2 * Fraction(float(g)) * Fraction(float(o)) / (Fraction(float(g)) + Fraction(float(o)))
             for g, o in zip(seg, other)]
    worst = relative_errors(hi, lo, exact)
    assert bound.SINGLE_TANGENT_ERROR / 2 ** 4 < worst <= bound.SINGLE_TANGENT_ERROR, float(worst)


# --- the operation counts ------------------------------------------------------------------

def test_the_counts_are_the_codes():
    c = bound._Counter()
    a, b = bound._Counted(0.5, c), bound._Counted(0.25, c)
    doubleword.two_sum(a, b)
    assert c.n == 6
    doubleword.dd_add_sloppy((a, b), (b, a))
    assert c.n == 6 + 11                     # its docstring's count
    jaxpr = jax.make_jaxpr(lambda x: jax.lax.optimization_barrier(x * 2.0) + x * 3.0 - x)(F32(1.0)).jaxpr
    assert bound._slice_count(jaxpr, [True], np.dtype(F32))[0] == 3      # behind the barrier: not counted
    n_certify, n_tangents = bound.operations()
    assert n_certify > 200 and n_tangents > 100
    # the float32 budget's counts are the kernel's (pchip._core cannot import the kernel to count them)
    assert bound.operations_single(_jax32.pchip32_encoded, _jax32.hermite32_encoded) == bound.SINGLE_OPERATIONS


# --- the constants are the derivation --------------------------------------------------------

def test_the_formats_built_again_are_ieees_and_derive_the_constants(monkeypatch):
    """The model's three formats, built again here (the module builds its own at import): u is 2^-p,
    the smallest normal and the exponent width are NumPy's, every field is as given, and the
    derivation on the rebuilt formats gives the shipped constants."""
    fields = ("name", "digits", "exponent_bits", "smallest_normal", "split", "cap", "smallest_step", "divides")
    for name, dtype in (("DOUBLE", np.float64), ("DOUBLE_XLA", np.float64), ("SINGLE", np.float32)):
        old = getattr(bound, name)
        new = bound.Format(*(getattr(old, k) for k in fields))
        assert all(getattr(new, k) == getattr(old, k) for k in fields + ("u",)), name
        info = np.finfo(dtype)
        assert new.u == Fraction(1, 2 ** (info.nmant + 1)) and new.digits == info.nmant + 1
        assert new.smallest_normal == Fraction(float(info.tiny)) and new.exponent_bits == info.nexp
        monkeypatch.setattr(bound, name, new)
    relative, absolute = bound.derive()
    assert Fraction(certificate.BOUND_RELATIVE) == relative and Fraction(certificate.BOUND_ABSOLUTE) >= absolute
    assert (Fraction(certificate.SINGLE_BOUND_RELATIVE), Fraction(certificate.SINGLE_BOUND_ABSOLUTE)) == \
        bound.derive_single()


def test_the_constants_are_the_derivation():
    relative, absolute = bound.derive()
    assert Fraction(certificate.BOUND_RELATIVE) == relative
    assert Fraction(certificate.BOUND_ABSOLUTE) >= absolute          # the code keeps more margin there
    relative, absolute = bound.derive_single()
    assert Fraction(certificate.SINGLE_BOUND_RELATIVE) == relative
    assert Fraction(certificate.SINGLE_BOUND_ABSOLUTE) == absolute
    # the code's factor on M, as the kernel applies it (a float32), covers the derived one ...
    needed = bound.midpoint_factor_single()
    assert Fraction(float(F32(certificate.SINGLE_MIDPOINT_FACTOR))) >= needed, float(needed)
    total, _, items = bound.budget()
    assert relative != total and bound.derive()[0] >= bound.MARGIN * total


# --- behaviour: a bound shrunk or grown by 2^8 is caught --------------------------------------

#: The exact margins (in units of the derived bound) the certificates must leave undecided, and decide.
BELOW, ABOVE = (2.0 ** -6, 2.0 ** -2), (2.0 ** 4,)


def cubic(x1, x2, m1, m2, y, t):
    """The exact residual P(t) - y of the Hermite cubic (all arguments Fractions)."""
    d = x2 - x1
    return x1 - y + m1 * t + (3 * d - 2 * m1 - m2) * t ** 2 + (m1 + m2 - 2 * d) * t ** 3


def M(D, c, o, d, t):
    """M of the code, from the hi parts, exactly."""
    D, c, o, d, t = (v if isinstance(v, Fraction) else F(v) for v in (D, c, o, d, t))
    D, c, o = abs(D), abs(c), abs(o)
    return D + t * (c + t * ((3 * d + 2 * c + o) + t * (2 * d + c + o)))


def double_cases(seed, n):
    """Segments, a double t1 and the tangent m1 solved (exactly, then split into a pair) so that the
    exact residual at the midpoint above t1 is theta times the derived bound, for each theta."""
    relative, _ = bound.derive()
    rng = np.random.default_rng(seed)
    rows, thetas = [], []
    for theta in BELOW + ABOVE:
        for _ in range(n):
            x1, x2 = rng.uniform(-0.49, 0.4), rng.uniform(0.5, 0.99)
            d = Fraction(x2) - Fraction(x1)
            m2 = float(rng.uniform(0.2, 1.8) * float(d))
            m1 = float(rng.uniform(0.2, 1.8) * float(d))
            t1 = rng.uniform(0.2, 0.8)
            mid = (Fraction(t1) + Fraction(math.nextafter(t1, 2.0))) / 2
            y = float(Fraction(x1) + cubic(Fraction(0), d, Fraction(m1), Fraction(m2), Fraction(0), mid))
            target = Fraction(theta) * relative * M(x1 - y, m1, m2, float(d), t1)       # the code's D, d: rounded
            # P(mid) = x1 + m1 mid (1 - mid)^2 + (the rest): solve for m1
            rest = cubic(Fraction(x1), Fraction(x2), Fraction(0), Fraction(m2), Fraction(y), mid)
            exact_m1 = (target - rest) / (mid * (1 - mid) ** 2)
            m1h = float(exact_m1)
            rows.append((t1, x1, x2, m1h, float(exact_m1 - Fraction(m1h)), m2, y))
            thetas.append(theta)
    return np.array(rows).T, np.array(thetas)


def double_margins(cols):
    """The exact residual at the upper midpoint over the derived bound at t1, per row."""
    relative, absolute = bound.derive()
    out = []
    for t1, x1, x2, m1h, m1l, m2, y in cols.T:
        mid = (Fraction(t1) + Fraction(math.nextafter(t1, 2.0))) / 2
        r = cubic(Fraction(x1), Fraction(x2), Fraction(m1h) + Fraction(m1l), Fraction(m2), Fraction(y), mid)
        out.append(r / (relative * M(x1 - y, m1h, m2, x2 - x1, t1) + absolute))
    return np.array([float(v) for v in out])


@pytest.mark.parametrize("backend", ["numpy", "xla"])
def test_the_float64_certificate_decides_by_its_bound(backend):
    cols, thetas = double_cases(54, 12)
    margins = double_margins(cols)
    assert np.allclose(margins, thetas, rtol=2.0 ** -8)               # the construction hit its targets
    t1, x1, x2, m1h, m1l, m2, y = cols

    def run(*a):
        t0, x1, x2, m1h, m1l, m2, y = a
        return certificate.certify(NUMPY if backend == "numpy" else JAX64, t0, x1, x2, (m1h, m1l),
                                   (m2, 0.0 * m2), y)
    got, decided = run(*cols) if backend == "numpy" else jax.jit(run)(*cols)
    assert np.array_equal(np.asarray(got), t1)                          # the root lies below the midpoint
    decided = np.asarray(decided)
    assert not decided[margins < 1].any(), margins[(margins < 1) & decided]
    assert decided[margins >= 2 ** 4].all(), margins[(margins >= 2 ** 4) & ~decided]


def float32_cases(seed, n):
    """Random float32 Hermite segments (a seeded search) with the exact margin of each at the float32
    midpoint next to its root, over the derived bound in the kernel's frame (mirrored above s = 1/2)."""
    relative, absolute = bound.derive_single()
    rng = np.random.default_rng(seed)
    x1 = rng.uniform(-1.0, 0.0, n).astype(F32)
    x2 = (x1 + rng.uniform(0.1, 2.0, n)).astype(F32)
    d32 = (x2 - x1).astype(F32)                                         # the kernel's d1[0]
    m1, m2 = ((d32.astype(float) * rng.uniform(0.0, 2.9, n)).astype(F32) for _ in range(2))
    s = rng.uniform(0.02, 0.98, n)
    s = s[np.abs(s - 0.5) > 0.05]
    y = (x1[:s.size] + d32[:s.size] * s).astype(F32)
    x1, x2, d32, m1, m2 = (v[:s.size] for v in (x1, x2, d32, m1, m2))
    w = [v.astype(float) for v in (x1, x2, m1, m2, y)]
    t64 = pchip.inverse_hermite(*w)                                     # the float64 root: within 2^-53
    t32 = t64.astype(F32)
    side = np.where(t64 > t32.astype(float), F32(2.0), F32(-1.0))
    other = np.nextafter(t32, side)
    mid = (t32.astype(float) + other.astype(float)) / 2
    # float64 estimate of the margin over the bound, to keep the few worth an exact look
    dp = (m1 + (2 * (3 * d32 - 2 * m1 - m2) + 3 * (m1 + m2 - 2 * d32) * t64) * t64).astype(float)
    rough = np.abs(dp * (t64 - mid)) / (2.0 ** -37 * (np.abs(m1) * t64 + 3 * d32 * t64 ** 2 + np.abs(y - x1)))
    keep = np.flatnonzero(((rough < 2.0 ** -1) | ((rough > 2.0 ** 3) & (rough < 2.0 ** 6)))
                          & (t64 > 2.0 ** -10) & (t64 < 1 - 2.0 ** -10))
    rows, margins, answers = [], [], []
    for i in keep:
        a, b, k1, k2, v = (Fraction(float(q[i])) for q in (x1, x2, m1, m2, y))
        midpoint = Fraction(float(mid[i]))
        r = cubic(a, b, k1, k2, v, midpoint)
        lower, upper = sorted((float(t32[i]), float(other[i])))
        if s[i] > 0.5:                                  # the mirrored frame: tau = 1 - t, from x2
            base = float(F32(1.0) - F32(upper if r < 0 else lower))
            m = M(float(F32(x2[i]) - F32(y[i])), k2, k1, Fraction(float(d32[i])), Fraction(base))
        else:
            base = upper if r < 0 else lower
            m = M(float(F32(x1[i]) - F32(y[i])), k1, k2, Fraction(float(d32[i])), Fraction(base))
        rows.append(i)
        margins.append(float(abs(r) / (relative * m + absolute)))
        answers.append(upper if r < 0 else lower)                       # the nearest float32
    rows = np.array(rows, dtype=int)
    return [q[rows] for q in (x1, x2, m1, m2, y)], np.array(margins), np.array(answers, dtype=F32)


@pytest.mark.parametrize("backend", ["numpy-float32", "xla"])
def test_the_float32_kernel_decides_by_its_bound(backend):
    """The float32 kernel, traced by XLA and run in NumPy float32 (NUMPY32: the same functions)."""
    args, margins, answers = float32_cases(55, 2 ** 18)
    below, above = margins <= max(BELOW), (margins >= min(ABOVE)) & (margins <= 2 ** 7)
    # cases close enough to the bound that one 2^8 away would decide them, or not
    assert np.sum(below & (margins >= 2.0 ** -7)) >= 3 and np.sum(above) >= 20, (margins[below], np.sum(above))
    if backend == "xla":
        encoded = np.asarray(jax.jit(_jax32.hermite32_encoded, static_argnums=5)(*args, True))
    else:
        with np.errstate(all="ignore"):
            encoded = inversions.hermite_encoded_direct(NUMPY32, *args, True)
    assert not (encoded[below] >= 0).any(), margins[below & (encoded >= 0)]
    assert np.array_equal(encoded[above], answers[above]), margins[above & (encoded != answers)]
