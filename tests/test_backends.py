"""The backend protocol, held once over every backend: the same cases, the same bits.

:class:`pchip._core.backend.Backend` declares the primitives the core uses; each backend
(NumPy arrays, Python floats, the numba-compiled scalar backend, JAX float64, JAX float32)
declares them, and every elementwise primitive runs here on one set of hard inputs (signed
zeros, subnormals, the ends of the range, infinities, NaN) against NumPy's own IEEE result.
What a backend may do differently is what its contract says: XLA's threads flush subnormal
operands and results to zero (so there a subnormal result may be a zero of the same sign, and
``frexp`` reads a subnormal as 0), and ``divide``/``reciprocal_fused`` on JAX are within 2 ulps.
Comparisons are exact for subnormals everywhere.  The error-free products of
:mod:`pchip._core.doubleword` are checked exact on each backend's compiled program
(XLA's contraction of a product into a multiply-add would break Dekker's TwoProduct).
"""
from fractions import Fraction

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from pchip._core import compiled, doubleword
from pchip._core.backend import ELEMENTWISE, FLOAT32_JAX_OMITS, PRIMITIVES, Backend
from pchip._core.backends import compiled as compiled_backend
from pchip._core.backends.interpreted import NUMPY, NUMPY32, SCALAR
from pchip._core.backends.jax import BACKEND, BACKEND32

numba = pytest.importorskip("numba")

# The primitives are fed every special value (inf, NaN, subnormals, the largest double), raw: the
# public entry points run them under np.errstate, these tests do not, and NumPy's overflow and
# division warnings are expected here (the results are compared bit for bit instead).
pytestmark = pytest.mark.filterwarnings("ignore:.*encountered in:RuntimeWarning")

F64 = np.array([0.0, -0.0, 5e-324, -5e-324, 1e-310, 2.2250738585072014e-308, 1e-300, 0.5, 1.0, 1.5, 3.0,
                -2.5, 1e300, 1.7976931348623157e308, np.inf, -np.inf, np.nan])
F32 = np.array([0.0, -0.0, 1e-45, -1e-45, 1e-40, 1.1754944e-38, 1e-30, 0.5, 1.0, 1.5, 3.0, -2.5, 1e30,
                3.4028235e38, np.inf, -np.inf, np.nan], dtype=np.float32)
#: Unary, binary and ternary cases: every value, every pair, and pairs against three bounds.
ARITY = {"abs": 1, "sqrt": 1, "isfinite": 1, "isnan": 1, "reciprocal": 1, "reciprocal_fused": 1, "opaque": 1,
         "frexp": 1, "maximum": 2, "minimum": 2, "nextafter": 2, "divide": 2, "less": 2, "less_equal": 2,
         "equal": 2, "logical_not": 1, "where": 3, "clip": 3, "ldexp": 2}
#: Where the JAX backends' contract allows an ulp or two.
APPROXIMATE_ON_JAX = ("divide", "reciprocal_fused")
#: Whose contract is exact for subnormals on every backend (read from the bits), NaN left out.
ORDER = ("less", "less_equal", "equal")
#: Whose zero result's sign is unspecified between zeros of both signs (IEEE's maxNum).
SIGNLESS_ZEROS = ("maximum", "minimum", "clip")


def test_every_backend_declares_the_protocol():
    for be in (NUMPY, SCALAR, BACKEND, NUMPY32):
        assert isinstance(be, Backend), be.name
        assert [p for p in PRIMITIVES if not callable(getattr(be, p, None))] == [], be.name
    assert [p for p in PRIMITIVES if p not in FLOAT32_JAX_OMITS and not callable(getattr(BACKEND32, p, None))] == []
    compiled.library()                                  # registers the compiled primitives
    assert sorted(set(PRIMITIVES) - set(compiled_backend.DECLARED)) == ["host_fix"]
    assert set(ELEMENTWISE) <= set(PRIMITIVES) and set(ARITY) == set(ELEMENTWISE)
    for be in (NUMPY, SCALAR, BACKEND, BACKEND32, compiled_backend.SCALAR_NB):
        assert be.fmt.name == ("float32" if be is BACKEND32 else "float64")


def operands(name, values):
    """Flat operand arrays for primitive ``name`` over the hard values."""
    n = ARITY[name]
    if name == "logical_not":
        return (np.array([True, False]),)
    if name == "ldexp":
        v, k = np.meshgrid(values, np.array([-1100, -200, -60, -1, 0, 1, 60, 200, 1100]), indexing="ij")
        return v.ravel(), k.ravel().astype(np.int64)
    if n == 1:
        return (values,)
    a, b = np.meshgrid(values, values, indexing="ij")
    if n == 2:
        return a.ravel(), b.ravel()
    if name == "where":
        c = (np.arange(a.size) % 3 == 0)
        return c, a.ravel(), b.ravel()
    lo, hi = np.meshgrid(values, values, indexing="ij")
    v = np.tile(values[:, None], (1, values.size)).ravel()[: lo.size]
    keep = ~(np.isnan(lo.ravel()) | np.isnan(hi.ravel())) & (lo.ravel() <= hi.ravel())
    return v[keep], lo.ravel()[keep], hi.ravel()[keep]


def reference(name, args, dtype):
    """NumPy's own IEEE result (the contract), in ``dtype``."""
    with np.errstate(all="ignore"):
        if name == "frexp":
            m, e = np.frexp(args[0])
            return m, e.astype(np.int64)
        if name == "ldexp":
            return (np.ldexp(args[0], args[1].astype(np.int32)),)
        if name in ("reciprocal", "reciprocal_fused"):
            return (np.array(1, dtype) / args[0],)
        if name == "opaque":
            return (args[0],)
        fn = {"divide": np.divide, "less": np.less, "less_equal": np.less_equal, "equal": np.equal,
              "clip": np.clip}.get(name, getattr(np, name))
        return (np.asarray(fn(*args)),)


def run_numpy(name, args, be=NUMPY):
    out = getattr(be, name)(*args)
    return tuple(np.asarray(o) for o in out) if isinstance(out, tuple) else (np.asarray(out),)


def run_scalar(name, args):
    rows = [getattr(SCALAR, name)(*(a.item() for a in row)) for row in zip(*args)]
    if rows and isinstance(rows[0], tuple):
        return tuple(np.array(c) for c in zip(*rows))
    return (np.array(rows),)


_COMPILED = {}


def run_compiled(name, args):
    if name not in _COMPILED:
        compiled.library()
        nb = compiled_backend.SCALAR_NB
        params = ", ".join(f"a{i}" for i in range(len(args)))
        source = (f"def call({params}, out):\n    for i in range(out.shape[0]):\n"
                  f"        out[i] = be.{name}({', '.join(f'a{i}[i]' for i in range(len(args)))})\n")
        if name == "frexp":
            source = (f"def call({params}, out, out_e):\n    for i in range(out.shape[0]):\n"
                      f"        out[i], out_e[i] = be.frexp(a0[i])\n")
        scope = {"be": nb}
        exec(source, scope)
        _COMPILED[name] = numba.njit(error_model="numpy")(scope["call"])
    result_dtype = bool if name in ("isfinite", "isnan", "less", "less_equal", "equal", "logical_not") else float
    out = np.empty(args[0].shape, dtype=result_dtype)
    if name == "frexp":
        e = np.empty(args[0].shape, dtype=np.int64)
        _COMPILED[name](*args, out, e)
        return out, e
    _COMPILED[name](*args, out)
    return (out,)


def run_jax(be, name, args):
    fn = jax.jit(lambda *a: getattr(be, name)(*a))
    out = fn(*(jnp.asarray(a) for a in args))
    return tuple(np.asarray(o) for o in out) if isinstance(out, tuple) else (np.asarray(out),)


def flushed(x, dtype):
    """Where ``x`` is subnormal, the zero of its sign (what a flushing backend may give)."""
    tiny = np.finfo(dtype).tiny
    with np.errstate(invalid="ignore"):
        return np.where(np.abs(x) < tiny, np.copysign(np.zeros_like(x), x), x)


def agree(name, got, want, args, dtype, flushes):
    """The bits of ``got`` are ``want``'s, within the contract of a flushing backend."""
    if name in APPROXIMATE_ON_JAX and flushes:
        g, w = np.asarray(got, dtype), np.asarray(want, dtype)
        tiny = np.finfo(dtype).tiny
        # the contract: where 1 / b is normal (a * (1 / b) on JAX)
        keep = np.abs(args[-1]) <= 1 / tiny
        args, g, w = tuple(a[keep] for a in args), g[keep], w[keep]
        finite = np.isfinite(w) & (np.abs(w) >= tiny) & np.all([np.abs(a) >= tiny for a in args], axis=0)
        ulp = np.spacing(np.abs(w[finite]))
        assert np.all(np.abs(g[finite] - w[finite]) <= 2 * ulp), name
        normal = np.all([(np.abs(a) >= np.finfo(dtype).tiny) | (a == 0) | ~np.isfinite(a) for a in args], axis=0)
        assert np.array_equal(np.isnan(g)[normal], np.isnan(w)[normal]), name
        return
    g, w = np.asarray(got), np.asarray(want)
    if g.dtype.kind == "f":
        g, w = g.astype(dtype), w.astype(dtype)
        exact = (g.view(np.uint8).reshape(g.size, -1) == w.view(np.uint8).reshape(w.size, -1)).all(axis=1)
        exact |= np.isnan(g) & np.isnan(w)
        if name in SIGNLESS_ZEROS:
            exact |= (g == 0) & (w == 0)
        if flushes and name not in ORDER:
            subnormal = np.zeros(g.shape, bool)
            for a in args:
                if np.asarray(a).dtype.kind == "f":
                    subnormal |= (np.abs(a) < np.finfo(dtype).tiny) & (a != 0)
            subnormal |= (np.abs(w) < np.finfo(dtype).tiny) & (w != 0)
            # a flushing backend sees a subnormal operand as a zero of its sign: NumPy's answer
            # on the flushed operands is allowed, and so is a flushed result
            alt = reference(name, tuple(flushed(a, dtype) if np.asarray(a).dtype.kind == "f" else a
                                        for a in args), dtype)[0].astype(dtype)
            ok = (g == flushed(w, dtype)) | (g == alt) | (g == flushed(alt, dtype)) | (np.isnan(g) & np.isnan(alt))
            exact |= subnormal & ok
        bad = np.flatnonzero(~exact)
        assert bad.size == 0, (name, [tuple(np.asarray(a)[i] for a in args) for a in [0] for i in bad[:5]],
                               g[bad[:5]], w[bad[:5]])
    else:
        assert np.array_equal(g.astype(w.dtype), w), name


RUNNERS = {
    "numpy": (run_numpy, np.float64, False),
    "scalar": (run_scalar, np.float64, False),
    "compiled": (run_compiled, np.float64, False),
    "jax": (lambda name, args: run_jax(BACKEND, name, args), np.float64, True),
    "jax-float32": (lambda name, args: run_jax(BACKEND32, name, args), np.float32, True),
    "numpy-float32": (lambda name, args: run_numpy(name, args, NUMPY32), np.float32, False),
}


@pytest.mark.parametrize("backend", list(RUNNERS))
@pytest.mark.parametrize("name", ELEMENTWISE)
def test_every_elementwise_primitive_gives_numpys_bits(backend, name):
    run, dtype, flushes = RUNNERS[backend]
    args = operands(name, F32 if dtype == np.float32 else F64)
    want = reference(name, args, dtype)
    if backend == "jax-float32":
        with jax.enable_x64(False):
            got = run(name, tuple(a.astype(np.int32) if a.dtype == np.int64 else a for a in args))
    else:
        got = run(name, args)
    if name == "frexp" and flushes:
        # the flushing backends read a subnormal (and its exponent) as 0; the rest exactly
        normal = ~((np.abs(args[0]) < np.finfo(dtype).tiny) & (args[0] != 0))
        finite = np.isfinite(args[0])
        agree(name, got[0][normal & finite], want[0][normal & finite], (args[0][normal & finite],), dtype, False)
        assert np.array_equal(got[1][normal & finite], want[1][normal & finite])
        assert np.all(got[0][~normal] == 0)
        return
    if name == "frexp":
        agree(name, got[0], want[0], args, dtype, False)
        finite = np.isfinite(args[0])
        assert np.array_equal(got[1][finite], want[1][finite])
        return
    if name in ORDER:
        keep = ~np.any([np.isnan(a) for a in args], axis=0)
        args, want, got = tuple(a[keep] for a in args), (want[0][keep],), (got[0][keep],)
    if name == "nextafter" and flushes:
        tiny = np.finfo(dtype).tiny
        keep = np.all([(np.abs(a) >= tiny) | (a == 0) | ~np.isfinite(a) for a in args + want], axis=0)
        args, want, got = tuple(a[keep] for a in args), (want[0][keep],), (got[0][keep],)
    if name == "ldexp" and flushes:
        # contract: exact where the result is normal (|k| within the backend's range)
        keep = np.abs(args[1]) <= 250 if dtype == np.float32 else np.abs(args[1]) <= 1100
        args, want, got = (tuple(a[keep] for a in args), (want[0][keep],), (got[0][keep],))
    agree(name, got[0], want[0], args, dtype, flushes)


def random_doubles(rng, n, emax):
    m = rng.uniform(0.5, 1.0, n) * rng.choice([-1.0, 1.0], n)
    return np.ldexp(m, rng.integers(-emax, emax, n))


@pytest.mark.parametrize("backend", list(RUNNERS))
def test_every_backends_two_prod_is_within_its_bound_on_its_compiled_program(backend):
    """TwoSum and the backend's TwoProduct (``be.two_prod``) on each backend's compiled program:
    Dekker's exact on NumPy, Python floats and numba; the fusion-proof forms on JAX within
    :func:`pchip._core.bound.two_product_error` of their format (float64: Dekker's formula on
    26 + 27-bit masked halves, the product behind a select; float32: partial products of 12 + 12-bit
    halves), whatever XLA contracts or recomputes."""
    from pchip._core import bound
    rng = np.random.default_rng(30)
    single = backend in ("jax-float32", "numpy-float32")
    a, b = random_doubles(rng, 4000, 60 if single else 400), random_doubles(rng, 4000, 60 if single else 400)
    a[:1000] = np.round(a[:1000] * 2.0 ** 20) / 2.0 ** 20 + 1.0      # near-integers: long products
    if single:
        a, b = a.astype(np.float32), b.astype(np.float32)
    fmt = {"jax": bound.DOUBLE_XLA, "jax-float32": bound.SINGLE, "numpy-float32": bound.SINGLE}.get(backend, bound.DOUBLE)
    if backend in ("numpy", "numpy-float32"):
        be = NUMPY32 if single else NUMPY
        (p, e), (s, f) = be.two_prod(a, b), doubleword.two_sum(a, b)
    elif backend == "scalar":
        rows = [(SCALAR.two_prod(x, y), doubleword.two_sum(x, y)) for x, y in zip(a.tolist(), b.tolist())]
        p, e = (np.array(c) for c in zip(*[r[0] for r in rows]))
        s, f = (np.array(c) for c in zip(*[r[1] for r in rows]))
    elif backend == "compiled":
        compiled.library()
        nb = compiled_backend.SCALAR_NB

        @numba.njit(error_model="numpy")
        def loop(a, b, out):
            for i in range(a.shape[0]):
                out[0, i], out[1, i] = nb.two_prod(a[i], b[i])
                out[2, i], out[3, i] = doubleword.two_sum(a[i], b[i])

        out = np.empty((4, a.size))
        loop(a, b, out)
        p, e, s, f = out
    else:
        be = BACKEND32 if single else BACKEND
        with jax.enable_x64(not single):
            fn = jax.jit(lambda a, b: be.two_prod(a, b) + doubleword.two_sum(a, b))
            p, e, s, f = (np.asarray(v) for v in fn(jnp.asarray(a), jnp.asarray(b)))
    limit = bound.two_product_error(fmt)
    # where the error word is normal (below, a flushing backend loses it: the bound's absolute term)
    keep = np.abs(a.astype(float) * b.astype(float)) >= float(np.finfo(a.dtype).tiny) * 2.0 ** (2 * fmt.digits + 2)
    assert keep.sum() > 3000
    for i in np.flatnonzero(keep):
        x, y = Fraction(float(a[i])), Fraction(float(b[i]))
        assert abs(Fraction(float(p[i])) + Fraction(float(e[i])) - x * y) <= limit * abs(x * y), (backend, a[i], b[i])
        assert Fraction(float(s[i])) + Fraction(float(f[i])) == x + y, (backend, a[i], b[i])


@pytest.mark.parametrize("backend", ["numpy", "jax"])
def test_the_scalings_give_numpys_bits(backend):
    """rescale and normalise on the same hard rows (the compiled one has its arity, 5 values)."""
    rng = np.random.default_rng(31)
    rows = rng.choice(F64[np.isfinite(F64)], size=(400, 5))
    args = tuple(rows[:, i] for i in range(5))
    want_r, want_down = NUMPY.rescale(*args)
    want_n = NUMPY.normalise(*args)
    if backend == "numpy":
        got_r, got_down = want_r, want_down
        got_n = want_n
        scalar = [SCALAR.normalise(*r) for r in rows.tolist()]
        assert all(np.array_equal(np.array(s), np.array(w)) for s, w in zip(scalar, np.array(want_n).T))
        scalar_r = [SCALAR.rescale(*r)[0] for r in rows.tolist()]
        assert all(np.array_equal(np.array(s), np.array(w)) for s, w in zip(scalar_r, np.array(want_r).T))
    else:
        got_r, got_down = jax.jit(lambda *a: BACKEND.rescale(*a))(*args)
        got_n = jax.jit(lambda *a: BACKEND.normalise(*a))(*args)
    assert np.array_equal(np.asarray(got_down), want_down)
    for g, w in list(zip(got_r, want_r)) + list(zip(got_n, want_n)):
        g = np.asarray(g)
        # exact, or (JAX) a subnormal result flushed to the zero of its sign
        assert np.all((g.view(np.int64) == w.view(np.int64)) | ((backend == "jax") & (g == flushed(w, np.float64)))), (g, w)


def test_searchsorted_orders_subnormals_exactly():
    keys = np.array([-1.0, -5e-324, 0.0, 5e-324, 1e-310, 2.2250738585072014e-308, 1.0])
    v = np.array([-2.0, -1e-320, -0.0, 4e-324, 5e-324, 6e-324, 1e-309, 3.0])
    want = np.searchsorted(keys, v, side="left")
    assert np.array_equal(NUMPY.searchsorted(keys, v), want)
    assert np.array_equal(np.asarray(jax.jit(BACKEND.searchsorted)(keys, v)), want)


@pytest.mark.parametrize("be", [NUMPY, BACKEND], ids=["numpy", "jax"])
def test_host_fix_replaces_only_the_undecided(be):
    encoded = np.array([0.25, -1.5, 1.0, -1.0])
    y = np.array([1.0, 2.0, 3.0, 4.0])

    def fix(y, t):
        return y / 10 + 0 * t

    got = np.asarray(be.host_fix(jnp.asarray(encoded) if be is BACKEND else encoded, fix, (y,)))
    assert np.array_equal(got, [0.25, 0.2, 1.0, 0.4])
    assert SCALAR.host_fix(-1.5, fix, (2.0,)) == 0.2 and SCALAR.host_fix(0.5, fix, (2.0,)) == 0.5


@pytest.mark.parametrize("backend", list(RUNNERS))
def test_split_gives_halves_whose_products_are_exact(backend):
    """``split``: v = hi + lo exactly, and every product of two halves is exact (what the
    double-word forms of :mod:`pchip._core.doubleword` rely on), except lo * lo of float64 JAX's
    26 + 27-bit masked halves, whose rounding :func:`pchip._core.bound.two_product_error` counts."""
    run, dtype, _ = RUNNERS[backend]
    rng = np.random.default_rng(32)
    tiny = np.finfo(dtype).tiny
    emax = 60 if dtype == np.float32 else 400
    v = np.concatenate([random_doubles(rng, 3000, emax), [1.0, -1.0, 3.0, 0.1, 1 - 2.0 ** -20]]).astype(dtype)
    w = np.concatenate([random_doubles(rng, 3000, emax), [3.0, 1.5, -0.7, 0.3, 1 + 2.0 ** -20]]).astype(dtype)
    if backend == "jax-float32":
        with jax.enable_x64(False):
            (vh, vl), (wh, wl) = run("split", (v,)), run("split", (w,))
    elif backend == "compiled":
        compiled.library()
        nb = compiled_backend.SCALAR_NB

        @numba.njit(error_model="numpy")
        def halves(a, out):
            for i in range(a.shape[0]):
                out[0, i], out[1, i] = nb.split(a[i])

        out_v, out_w = np.empty((2, v.size)), np.empty((2, w.size))
        halves(v, out_v)
        halves(w, out_w)
        (vh, vl), (wh, wl) = out_v, out_w
    else:
        (vh, vl), (wh, wl) = run("split", (v,)), run("split", (w,))
    vh, vl, wh, wl = (np.asarray(a, dtype=dtype) for a in (vh, vl, wh, wl))
    assert all(Fraction(float(h)) + Fraction(float(lo)) == Fraction(float(x)) for h, lo, x in zip(vh, vl, v))
    pairs = ((vh, wh), (vh, wl), (vl, wh)) + (() if backend == "jax" else ((vl, wl),))   # float64 JAX: 26 + 27 bits
    with np.errstate(all="ignore"):
        for a, b in pairs:
            prod = (a * b).astype(dtype)
            keep = np.abs(prod) >= tiny
            assert all(Fraction(float(p)) == Fraction(float(x)) * Fraction(float(y))
                       for p, x, y in zip(prod[keep], a[keep], b[keep])), backend


def _iterated_certificate(be, n0, n1, n2, n3, ny):
    """The float64 certificate applied nine times from t = 1/2 (Newton in double-double), in one program."""
    from pchip._core import certificate, tangents
    m1, m2 = tangents.dd_pchip(be, n0, n1, n2, n3)
    t0 = 0.5 + 0.0 * ny
    for _ in range(8):
        t0, _ = certificate.certify(be, t0, n1, n2, m1, m2, ny)
    return certificate.certify(be, t0, n1, n2, m1, m2, ny)


def _normalised_segments(n, seed):
    rng = np.random.default_rng(seed)
    k = np.sort(rng.uniform(-1, 1, (n, 4)) * np.exp2(rng.integers(-30, 1, (n, 4))), axis=1)
    k = k / np.max(np.abs(k[:, 1:3]), axis=1, keepdims=True) * 0.75
    return (*(k[:, i] for i in range(4)), k[:, 1] + rng.random(n) * (k[:, 2] - k[:, 1]))


def test_the_float64_certificate_compiled_alone_decides_only_nearest_roots():
    """The float64 JAX kernel's audit, part 1: certify compiled on its own (as in the shipped kernel,
    one fused loop) decides only correctly rounded roots, and the same elements as NumPy."""
    import pchip
    from pchip._core import certificate, tangents
    args = _normalised_segments(20000, 33)
    exact = np.asarray(pchip.inverse(*args))
    t0 = np.asarray(pchip.inverse(*args, method="fast"))

    def once(be, n0, n1, n2, n3, ny, t0):
        m1, m2 = tangents.dd_pchip(be, n0, n1, n2, n3)
        return certificate.certify(be, t0, n1, n2, m1, m2, ny)

    with np.errstate(all="ignore"):
        t1, decided = once(NUMPY, *args, t0)
    jt1, jdecided = (np.asarray(v) for v in jax.jit(lambda *a: once(BACKEND, *a))(*args, t0))
    assert decided.sum() > 19000 and np.array_equal(jdecided, decided)
    assert np.array_equal(jt1[jdecided], exact[jdecided]) and np.array_equal(t1[decided], exact[decided])


def test_the_float64_certificate_iterated_in_one_program_decides_only_nearest_roots():
    """The float64 JAX kernel's audit, part 2, a regression: iterated nine times in one jitted
    program, the certificate with Dekker's TwoProduct decided 7,235 of these 20,000 segments one
    ulp off on a CPU with FMA (none without: XLA_FLAGS=--xla_cpu_max_isa=AVX), while NumPy's decided
    none wrong.  With the JAX backend's fusion-proof TwoProduct it decides them all right."""
    import pchip
    args = _normalised_segments(20000, 33)
    exact = np.asarray(pchip.inverse(*args))
    with np.errstate(all="ignore"):
        t1, decided = _iterated_certificate(NUMPY, *args)
    assert np.array_equal(t1[decided], exact[decided])
    jt1, jdecided = (np.asarray(v) for v in jax.jit(lambda *a: _iterated_certificate(BACKEND, *a))(*args))
    assert np.array_equal(jt1[jdecided], exact[jdecided])



@pytest.mark.parametrize("single", [False, True], ids=["float64", "float32"])
def test_a_double_double_times_double_keeps_its_low_word_under_xla(single):
    """The float64 defect at its smallest, a regression: ``dd_mul_d(x, 3.0)`` (the 3 d1 of the
    certificate's coefficient B) with Dekker's TwoProduct, jitted alone, is split by XLA into three
    fused loops, each computing the rounded product x * 3 again and contracting it into a different
    multiply-add, so the FastTwoSum of the product and its error sees two products: 2^-53, where
    NumPy's is 2^-105 (an optimization barrier on the product did not help).  The JAX backends'
    :func:`pchip._core.doubleword.two_prod_of` takes the product through a select, which no
    contraction enters (without it: 2^-53 in float64, 2^-24 in float32)."""
    from pchip._core import bound
    rng = np.random.default_rng(34)
    dtype, be, fmt = (np.float32, BACKEND32, bound.SINGLE) if single else (np.float64, BACKEND, bound.DOUBLE_XLA)
    with jax.enable_x64(not single):
        hi, lo = (np.asarray(v) for v in jax.jit(doubleword.two_sum)(
            rng.uniform(0.1, 1.5, 2000).astype(dtype), (rng.uniform(-1, 1, 2000) * 2.0 ** -(fmt.digits + 1)).astype(dtype)))
        three = dtype(3.0)
        jh, jl = (np.asarray(v) for v in jax.jit(lambda high, low: doubleword.dw_mul_word(be, (high, low), three))(hi, lo))
    worst = max(abs(Fraction(float(jh[i])) + Fraction(float(jl[i])) - 3 * (Fraction(float(hi[i])) + Fraction(float(lo[i]))))
                / (3 * Fraction(float(hi[i]))) for i in range(hi.size))
    assert worst <= bound.mul_double_error(fmt), float(worst)
