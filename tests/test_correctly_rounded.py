"""pchip.study.correctly_rounded against MPFR, and the same bits with NumPy's SIMD code switched off."""
import math
import os
import subprocess
import sys
from fractions import Fraction

import gmpy2
import mpmath
import numpy as np
import pytest

from pchip import paper
from pchip.study import correctly_rounded as cr
from pchip.study.sampling import sample

CONTEXT = gmpy2.ieee(64)


def mpfr(function, *args):
    with gmpy2.context(CONTEXT):
        return np.array([float(function(*map(gmpy2.mpfr, v))) for v in zip(*(np.ravel(a).tolist() for a in args))])


def inputs(rng, n=20_000):
    """Moderate, huge, tiny and subnormal magnitudes of both signs, and the special values."""
    mag = 10.0 ** rng.uniform(-320, 300, n) * rng.choice([-1.0, 1.0], n)
    near = rng.uniform(-4, 4, n)
    special = np.array([0.0, -0.0, 5e-324, -5e-324, 1.0, -1.0, math.pi, np.inf, -np.inf, np.nan, 1e308, -1e308])
    return np.concatenate([mag, near, special])


@pytest.fixture(params=["long double first", "MPFR only"])
def mode(request, monkeypatch):
    if request.param == "MPFR only":
        monkeypatch.setattr(cr, "_USEFUL", False)
    return request.param


def same(a, b):
    return np.array_equal(np.asarray(a).view(np.int64), np.asarray(b).view(np.int64)) or \
        bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def test_cos_sin_atan2_are_mpfr(mode):
    rng = np.random.default_rng(1)
    x, y = inputs(rng), inputs(rng)[::-1]
    assert same(cr.cos(x), mpfr(gmpy2.cos, x))
    assert same(cr.sin(x), mpfr(gmpy2.sin, x))
    assert same(cr.arctan2(y, x), mpfr(gmpy2.atan2, y, x))


def test_power_is_mpfr(mode):
    rng = np.random.default_rng(2)
    x = np.abs(inputs(rng))
    e = np.concatenate([np.full(x.size // 2, 1.0 / 3.0), rng.uniform(-3, 3, x.size - x.size // 2)])
    assert same(cr.power(x, e), mpfr(lambda a, b: a ** b, x, e))


def test_shapes_broadcast():
    out = cr.power(np.array([[1.0], [8.0]]), np.array([1.0 / 3.0, 0.5]))
    assert out.shape == (2, 2) and out[1, 0] == 2.0 and out[0, 1] == 1.0


def test_the_constants_of_poly3_are_correctly_rounded():
    # Fig. 10's 2^(1/3) and 3^(1/2) are Python floats computed by the C library's pow.
    with gmpy2.context(CONTEXT):
        assert 2.0 ** (1.0 / 3.0) == float(gmpy2.mpfr(2.0) ** gmpy2.mpfr(1.0 / 3.0))
        assert 3.0 ** 0.5 == float(gmpy2.sqrt(3.0))


_SCRIPT = """
import numpy as np, sys
from pchip import paper
from pchip.study import correctly_rounded as cr
from pchip.study.sampling import sample
x, t0 = sample("unordered", 200_000, np.random.default_rng(0))
y = paper.pchip(*x, t0)
with np.errstate(all="ignore"):
    t = paper.inv_pchip_poly3.kernel(cr.BACKEND, *x, y)
np.save(sys.argv[1], t)
"""


def test_the_portable_analytic_method_has_the_same_bits_without_simd(tmp_path):
    # NPY_DISABLE_CPU_FEATURES makes an AVX-512 machine compute as one without
    # (a no-op elsewhere): NumPy's own functions may change, the correctly
    # rounded ones may not.
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"}
    out = tmp_path / "t.npy"
    subprocess.run([sys.executable, "-c", _SCRIPT, str(out)], check=True, env=env, capture_output=True)
    x, t0 = sample("unordered", 200_000, np.random.default_rng(0))
    y = paper.pchip(*x, t0)
    with np.errstate(all="ignore"):
        here = paper.inv_pchip_poly3.kernel(cr.BACKEND, *x, y)
    assert same(np.load(out), here)


# --------------------------------------------------------------------------
# The scalar libm of the Blender port (SCALAR_LIBM).

def nearest_double(exact):
    """The double nearest an mpmath value computed far beyond double precision."""
    exact = mpmath.mpf(exact)
    man, exp = exact.man_exp                         # |exact| = man * 2^exp
    exact = (-1 if exact < 0 else 1) * Fraction(int(man)) * Fraction(2) ** int(exp)
    guess = float(exact)
    return min((math.nextafter(guess, -math.inf), guess, math.nextafter(guess, math.inf)),
               key=lambda d: abs(Fraction(d) - exact))


def test_the_scalar_libm_is_correctly_rounded():
    CR = cr.SCALAR_LIBM
    assert (CR.exp(0.0), CR.log(1.0), CR.cos(0.0), CR.acos(1.0), CR.sqrt(4.0)) == (1.0, 0.0, 1.0, 0.0, 2.0)
    assert (CR.exp(0.0), CR.log(1.0)) == (math.exp(0.0), math.log(1.0))
    assert CR.exp(1.0) == math.e and CR.acos(-1.0) == math.pi
    assert CR.cos(1e22) == 0.523214785395139         # cos(10^22) = 0.52321478539513894549...
    with mpmath.workprec(300):
        for name, v in [("exp", 0.1), ("exp", -3.7), ("log", 3.7), ("log", 1e-300), ("acos", 0.3),
                        ("cos", 10.0), ("cos", 1e22), ("sqrt", 2.0)]:
            assert getattr(CR, name)(v) == nearest_double(getattr(mpmath, name)(mpmath.mpf(v))), (name, v)
    assert math.isnan(CR.acos(2.0)) and math.isnan(CR.log(-1.0)) and math.isnan(CR.sqrt(-1.0))
    assert CR.log(0.0) == -math.inf and CR.exp(1000.0) == math.inf
    assert CR.exp(-745.0) == 5e-324                   # subnormal, as IEEE double
