"""The random inputs of the paper's experiments (Section III).

The paper does not say how it drew its "randomized values".  These two
distributions reproduce its root-selection percentages (see
:func:`pchip.study.experiments.root_selection` and ``results/REPORT.md``):

* ``"unordered"``: x0..x3 independent U(0, 1), t0 ~ U(0, 1).
  Gives t1 / t2 / t3 = 3.9 / 96.0 / 0.07 % (paper: 4 / 96 / ~0.1).
* ``"increasing"``: x_k the partial sums of four independent U(0, 1) steps,
  so x0 < x1 < x2 < x3, t0 ~ U(0, 1).
  Gives 44.1 / 55.5 / 0.42 % (paper: 44 / 56 / ~0.4).
* ``"sorted"``: four U(0, 1) sorted, the other natural way to draw increasing
  keys; reported beside the others in results/REPORT.md (it is further from
  the paper's numbers).

:func:`adversarial` gives the hard families on which the project's solver is
checked beyond random data.
"""
from __future__ import annotations

import numpy as np

__all__ = ["DISTRIBUTIONS", "SAMPLERS", "sample", "sample_rand15", "sample_rand15_open", "adversarial",
           "whole_range"]

DISTRIBUTIONS = ("unordered", "increasing", "sorted")


def _draw(distribution, n, uniform):
    if distribution == "unordered":
        x = uniform((4, n))
    elif distribution == "increasing":
        x = np.cumsum(uniform((4, n)), axis=0)
    elif distribution == "sorted":
        x = np.sort(uniform((4, n)), axis=0)
    else:
        raise ValueError(f"distribution must be one of {DISTRIBUTIONS}, got {distribution!r}")
    return x, uniform(n)


def sample(distribution, n, rng):
    """(x, t0): x of shape (4, n) and t0 of shape (n,), drawn from ``rng``."""
    return _draw(distribution, n, rng.random)


#: RAND_MAX of the Microsoft C runtime (15-bit rand()), for the
#: "rand()/RAND_MAX" hypothesis of results/REPORT.md.
RAND_MAX_15 = 32767


def sample_rand15(distribution, n, rng):
    """As :func:`sample`, but every uniform is rand()/RAND_MAX with 15-bit rand()."""
    def uniform(shape):
        return rng.integers(0, RAND_MAX_15 + 1, size=shape) / RAND_MAX_15

    return _draw(distribution, n, uniform)


def sample_rand15_open(distribution, n, rng):
    """As :func:`sample_rand15` with rand()/(RAND_MAX + 1): uniforms in [0, 1)."""
    def uniform(shape):
        return rng.integers(0, RAND_MAX_15 + 1, size=shape) / (RAND_MAX_15 + 1.0)

    return _draw(distribution, n, uniform)


SAMPLERS = {"uniform": sample, "rand15": sample_rand15, "rand15_open": sample_rand15_open}


def adversarial(rounds=40, seed=9):
    """(x0, x1, x2, x3, y) rows, as a (5, n) array, of the families where the paper's solvers fail.

    Per round (keys four sorted U(0, 1)): y at, next to and 3 ulps from each
    key; flat end tangents (the neighbours reversed, so m1 = m2 = 0) with y
    1, 2, 5 and 40 ulps from either end; a tiny span far from zero (relative
    width 1e-13 at 1e3..1e12); very unequal neighbouring steps (1e-12..1e-3
    beside 1e3..1e12); a decreasing segment; and the keys scaled to
    subnormal (2^-1070, 1e-310) and huge (1e300, 2^1020) magnitudes.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(rounds):
        x = np.sort(rng.random(4))
        x1, x2 = x[1], x[2]
        for y in (x1, x2, np.nextafter(x1, 2), np.nextafter(x2, -1),
                  x1 + 3 * np.spacing(x1), x2 - 3 * np.spacing(x2)):
            rows.append((x[0], x1, x2, x[3], y))
        for k in (1, 2, 5, 40):
            rows.append((x2, x1, x2, x1, x1 + k * np.spacing(x1)))
            rows.append((x2, x1, x2, x1, x2 - k * np.spacing(x2)))
        base = 10.0 ** rng.uniform(3, 12)
        span = base * 1e-13
        rows.append((base - span, base, base + span, base + 3 * span, base + rng.random() * span))
        s0, s2 = 10.0 ** rng.uniform(-12, -3), 10.0 ** rng.uniform(3, 12)
        rows.append((0.5 - s0, 0.5, 1.5, 1.5 + s2, 0.5 + rng.random()))
        rows.append((0.5 - s2, 0.5, 1.5, 1.5 + s0, 0.5 + rng.random()))
        rows.append((x[3], x[2], x[1], x[0], x[1] + rng.random() * (x[2] - x[1])))
        for scale in (2.0 ** -1070, 1e-310, 1e300, 2.0 ** 1020):
            rows.append(tuple(v * scale for v in (x[0], x[1], x[2], x[3], x[1] + 0.3 * (x[2] - x[1]))))
    return np.array(rows).T


# Magnitude exponents of the doubles: the binades 2^e, e in [-1074, 1023]
# (below -1022 the subnormal "binades", one significant bit fewer each).
_E_LO, _E_HI = -1074, 1023
_LOG_FRACTION_BITS = 1100


def _log_uniform_doubles(shape, rng):
    """|v| log-uniform over the whole double range: a binade 2^e, e uniform in
    [-1074, 1023], then a uniform 53-bit mantissa in it (exact in the normal
    range; ldexp rounds to the subnormal grid below 2^-1022)."""
    e = rng.integers(_E_LO, _E_HI + 1, size=shape)
    mantissa = rng.integers(2**52, 2**53, size=shape).astype(np.float64)
    return np.ldexp(mantissa, e - 52)


def _step_ulps(x, k, up):
    """x moved k (0..4) doubles towards +inf where ``up``, -inf elsewhere."""
    target = np.where(up, np.inf, -np.inf)
    for i in range(int(k.max(initial=0))):
        x = np.where(k > i, np.nextafter(x, target), x)
    return x


def _toward(a, b, f):
    """a + f (b - a), 0 <= f <= 1, without overflow: halved where b - a overflows."""
    d = b - a
    direct = a + f * d
    halved = 2.0 * (0.5 * a + f * (0.5 * b - 0.5 * a))   # exact halves: |a|, |b| huge
    return np.where(np.isfinite(d), direct, halved)


def whole_range(n, rng):
    """(x0, x1, x2, x3, y) rows, as a (5, n) float64 array, over the whole double range.

    Deterministic given the generator's seed and ``n`` alone: every quantity
    is drawn for all n rows in one vectorised call, in a fixed order, and the
    rows then pick among them.

    Keys (random signs, log-uniform magnitudes 2^-1074 .. 2^1024 built as
    ldexp(integer mantissa, integer exponent), subnormals included), by row
    kind, each a quarter of the rows:

    0. four independent keys;
    1. the same keys sorted, increasing or decreasing (half each);
    2. clustered keys: four mantissas at one random binade 2^E, E uniform
       over the whole range (subnormal and huge segments), sorted, either
       direction;
    3. moderate keys x1 < x2 < x3 (or all negated: decreasing), steps of
       magnitude 2^-30..2^30 from a base of magnitude 2^-30..2^30, and one
       far neighbour (x0 or x3, half each): a whole-range log-uniform value
       of random sign; mostly huge, so the tangent there is near its limit
       2 d1 (or 0 where the sign disagrees), sometimes tiny (about 0).

    y, by an independent draw: 20 % at a log-uniform fraction f = 2^-U(0, 1100)
    of the span from x1 or from x2 (half each; f below about 2^-1075 gives
    y = the key); 20 % likewise with f = 2^-U(0, L), L = log2(span / ulp(key))
    + 1 clipped to [1, 1100], the depth below which y would round to the key
    (so these y are nearly all strictly inside, at log-uniform distances in
    ulps); 30 % at a uniform fraction U(0, 1) of the span; 30 % within 0..4
    ulps of x1 or x2 (either direction, so on either side of the key).
    y = a + f (b - a) is formed without overflow (halved where b - a
    overflows); a y that still rounds to infinity is replaced by its key.
    Every value is finite.
    """
    n = int(n)
    shape = (4, n)
    # --- every draw, in a fixed order -------------------------------------
    signs = np.where(rng.integers(0, 2, size=shape) == 1, -1.0, 1.0)
    magnitudes = _log_uniform_doubles(shape, rng)
    kind = rng.integers(0, 4, size=n)
    decreasing = rng.integers(0, 2, size=n) == 1
    cluster_e = rng.integers(_E_LO, _E_HI + 1, size=n)
    cluster_m = rng.integers(2**52, 2**53, size=shape).astype(np.float64)
    cluster_sign = np.where(rng.integers(0, 2, size=n) == 1, -1.0, 1.0)
    moderate_base = rng.uniform(-30.0, 30.0, size=n)
    moderate_steps = rng.uniform(-30.0, 30.0, size=(3, n))
    base_sign = np.where(rng.integers(0, 2, size=n) == 1, -1.0, 1.0)
    far_at_x0 = rng.integers(0, 2, size=n) == 1
    y_mode = rng.random(size=n)
    from_x2 = rng.integers(0, 2, size=n) == 1
    log_u = rng.random(size=n)
    uniform_f = rng.random(size=n)
    ulp_k = rng.integers(0, 5, size=n)
    ulp_up = rng.integers(0, 2, size=n) == 1

    with np.errstate(all="ignore"):
        independent = signs * magnitudes
        ordered = np.sort(independent, axis=0)
        ordered = np.where(decreasing, ordered[::-1], ordered)

        clustered = np.sort(np.ldexp(cluster_m, cluster_e - 52), axis=0) * cluster_sign
        clustered = np.where(decreasing, clustered[::-1], clustered)

        base = base_sign * np.exp2(moderate_base)
        steps = np.exp2(moderate_steps)
        x1m = base
        x2m = x1m + steps[0]
        x3m = x2m + steps[1]
        near0 = x1m - steps[2]
        far = independent[0]
        moderate = np.stack([np.where(far_at_x0, far, near0), x1m, x2m,
                             np.where(far_at_x0, x3m, far)])
        moderate = np.where(decreasing, -moderate, moderate)   # x1 > x2 > x3

        x = np.select([kind[None, :] == 0, kind[None, :] == 1, kind[None, :] == 2],
                      [independent, ordered, clustered], moderate)
        x1, x2 = x[1], x[2]

        a = np.where(from_x2, x2, x1)
        b = np.where(from_x2, x1, x2)
        # the useful depth: below a fraction 2^-L of the span, y rounds to a
        half_span = np.abs(0.5 * b - 0.5 * a)
        useful = (np.log2(half_span) + 1.0) - np.log2(np.abs(np.spacing(a))) + 1.0
        useful = np.clip(np.nan_to_num(useful, nan=1.0, neginf=1.0), 1.0, _LOG_FRACTION_BITS)
        depth = log_u * np.where(y_mode < 0.2, _LOG_FRACTION_BITS, useful)
        y_log = _toward(a, b, np.exp2(-depth))
        y_uniform = _toward(x1, x2, uniform_f)
        y_ulps = _step_ulps(a, ulp_k, ulp_up)
        y = np.where(y_mode < 0.4, y_log, np.where(y_mode < 0.7, y_uniform, y_ulps))
        y = np.where(np.isfinite(y), y, a)
    return np.vstack([x, y[None, :]])
