"""The exhaustive float32 check: every float32 y of committed PCHIP segments, as correct-rounding libraries check.

``python -m pchip exhaustive`` (and ``make exhaustive``) checks, for each of
the committed float32 PCHIP segments (``data/exhaustive_segments.json``: four
keys each, families ordinary, flat end tangents, tangent ratios near 2, tiny
and huge magnitudes, subnormal keys, decreasing, far-apart neighbours), every
float32 y strictly between x1 and x2 (or the first N from x1 with
``--values-per-segment``):

* ``pchip.inverse(..., method="accurate")`` on the float32 inputs must be the
  float32 nearest the exact root.  The decision is the exact residual's sign
  at the two float32 midpoints around the answer (the root lies between them
  exactly when the answer is nearest; on one of them, the even answer wins).
  It is read first by a filter in double precision with a rigorous bound
  (:func:`_filter`, below), and where the filter cannot decide, by
  ``fractions.Fraction`` arithmetic; a sample of the filter's decisions in
  every shard is checked against ``fractions`` too.  The filter shares no code
  with the solver (it evaluates the power form, not the solver's ratios, in
  plain doubles, not double-double).
* ``method="fast"``: its distance to the correctly rounded answer, in float32 ulps.
* The double-rounding count: how often the float64 root of the same
  (widened) inputs, rounded to float32, is not the correctly rounded float32.

The filter's bound.  In the orientation x2 > x1 every tangent is >= 0.  With
u = 2^-53, the differences d0, d1, d2 of float32 keys err by u (relative),
each harmonic tangent 2 d d1 / (d + d1) by at most 6 u, the coefficients
A = m1 + m2 - 2 d1 and B = 3 d1 - 2 m1 - m2 by gamma_9 of their absolute sums,
D = x1 - y by u, and Horner's three steps add gamma_6 of the sum of the
absolute terms M = |D| + t (m1 + t ((3 d1 + 2 m1 + m2) + t (m1 + m2 + 2 d1))):
the computed residual is within gamma_16 M of the exact one (Higham, 3.1 and
5.1).  Float32 inputs keep every quantity between 2^-700 and 2^140, far from
double underflow and overflow.  The filter decides a sign only beyond
E = 2^-47 M + 2^-1000 (64 u M: a factor 4 over gamma_16).

It runs on Dask distributed: the segments' values are split into shards of
``SHARD_VALUES`` values, one Dask task each; without ``--scheduler`` a
``LocalCluster`` with one single-threaded worker per core.  A finished shard's
counts are kept in ``OUT/exhaustive_shards/`` and not recomputed when the run is
started again.  The result is ``OUT/exhaustive.json``.
"""
from __future__ import annotations

import json
import math
import os
import time
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .publish import write_text

__all__ = ["SHARD_VALUES", "Shard", "segments", "value_count", "values", "plan", "check_shard", "run",
           "summarise", "FILTER_BOUND"]

#: Values per shard (a Dask task): about 10 s of one core here.
SHARD_VALUES = 1 << 22
#: The filter's relative bound, 64 u (see the module docstring).
FILTER_BOUND = 2.0 ** -47
_FILTER_ABSOLUTE = 2.0 ** -1000
#: Values per shard whose filter decisions are checked against ``fractions`` as well.
CROSS_CHECKS = 16


class Shard(NamedTuple):
    """Values [start, stop) of segment ``segment`` (counted from x1 towards x2)."""

    segment: int
    start: int
    stop: int

    @property
    def name(self):
        return f"s{self.segment:03d}-{self.start:010d}"


def segments():
    """The committed segments: a list of {"family": str, "keys": [x0, x1, x2, x3]} (float32 values)."""
    text = resources.files("pchip.study").joinpath("data/exhaustive_segments.json").read_text()
    return json.loads(text)["segments"]


def _key(v):
    """float32 -> an int64 with the float32 order (-0 == +0)."""
    i = np.asarray(v, dtype=np.float32).view(np.int32).astype(np.int64)
    return np.where(i < 0, -(i & 0x7FFFFFFF), i)


def _from_key(k):
    k = np.asarray(k, dtype=np.int64)
    bits = np.where(k < 0, (-k) | 0x80000000, k)
    return bits.astype(np.uint32).view(np.float32)


def value_count(keys):
    """How many float32 numbers lie strictly between x1 and x2."""
    k1, k2 = int(_key(keys[1])), int(_key(keys[2]))
    return max(abs(k2 - k1) - 1, 0)


def values(keys, start, stop):
    """The float32 y with indices [start, stop) strictly between x1 and x2, from x1 on."""
    k1, k2 = int(_key(keys[1])), int(_key(keys[2]))
    step = 1 if k2 > k1 else -1
    return _from_key(k1 + step * (np.arange(start, stop, dtype=np.int64) + 1))


def plan(n_segments=None, values_per_segment=None, shard_values=SHARD_VALUES):
    """The shards of a run: the first ``n_segments`` segments, each its first ``values_per_segment`` values."""
    listed = segments()
    chosen = listed if n_segments is None else listed[:n_segments]
    shards = []
    for index, segment in enumerate(chosen):
        count = value_count(segment["keys"])
        if values_per_segment is not None:
            count = min(count, values_per_segment)
        shards += [Shard(index, start, min(start + shard_values, count)) for start in range(0, count, shard_values)]
    return shards


# --- the decision -------------------------------------------------------------

def _tangent(d, d1, infinite_sign):
    """The oriented harmonic tangent in double precision (d1 > 0); an infinite neighbour gives its limit."""
    if infinite_sign:
        return 2.0 * d1 if infinite_sign > 0 else 0.0
    return 2.0 * d * d1 / (d + d1) if d > 0 else 0.0


def _filter(keys, y, a):
    """Per value: 0 the float32 answer ``a`` is proven nearest, 1 proven not, 2 undecided (NumPy, doubles)."""
    x0, x1, x2, x3 = (float(k) for k in keys)
    s = 1.0 if x2 > x1 else -1.0
    X1, X2 = s * x1, s * x2
    d1 = X2 - X1
    m1 = _tangent(X1 - s * x0 if math.isfinite(x0) else 0.0, d1, 0 if math.isfinite(x0) else (1 if s * x0 < 0 else -1))
    m2 = _tangent(s * x3 - X2 if math.isfinite(x3) else 0.0, d1, 0 if math.isfinite(x3) else (1 if s * x3 > 0 else -1))
    A, B = m1 + m2 - 2.0 * d1, 3.0 * d1 - 2.0 * m1 - m2
    abs_A, abs_B = m1 + m2 + 2.0 * d1, 3.0 * d1 + 2.0 * m1 + m2
    a = np.asarray(a, dtype=np.float32)
    t = a.astype(np.float64)
    D = X1 - s * y.astype(np.float64)
    status = np.zeros(a.shape, dtype=np.int8)
    with np.errstate(all="ignore"):
        for below in (True, False):
            other = np.nextafter(a, np.float32(-1.0 if below else 2.0)).astype(np.float64)
            tm = 0.5 * (t + other)                      # exact: 25 bits
            r = D + tm * (m1 + tm * (B + tm * A))
            bound = FILTER_BOUND * (np.abs(D) + tm * (m1 + tm * (abs_B + tm * abs_A))) + _FILTER_ABSOLUTE
            end = (t == 0.0) if below else (t == 1.0)   # no float32 on that side in [0, 1]
            # below the answer the exact residual must be <= 0, above it >= 0
            wrong = (r > bound) if below else (r < -bound)
            proven = (r < -bound) if below else (r > bound)
            status = np.where(~end & wrong, np.int8(1), status)
            status = np.where((status == 0) & ~end & ~proven, np.int8(2), status)
    status[~((t >= 0.0) & (t <= 1.0))] = 1
    return status


def _exact_tangent(d, d1, infinite_sign):
    if infinite_sign:
        return 2 * d1 if infinite_sign > 0 else Fraction(0)
    return 2 * d * d1 / (d + d1) if d > 0 else Fraction(0)


def _exact_residual(keys, y):
    """t -> sign of the exact oriented residual P(t) - y (increasing in t), in Fractions."""
    x0, x1, x2, x3 = keys
    s = 1 if x2 > x1 else -1
    X1, X2, Y = (s * Fraction(v) for v in (x1, x2, y))
    d1 = X2 - X1
    inf0 = 0 if math.isfinite(x0) else (1 if s * x0 < 0 else -1)
    inf3 = 0 if math.isfinite(x3) else (1 if s * x3 > 0 else -1)
    m1 = _exact_tangent(0 if inf0 else X1 - s * Fraction(x0), d1, inf0)
    m2 = _exact_tangent(0 if inf3 else s * Fraction(x3) - X2, d1, inf3)
    A, B, C, D = m1 + m2 - 2 * d1, 3 * d1 - 2 * m1 - m2, m1, X1 - Y

    def sign(t):
        v = D + t * (C + t * (B + t * A))
        return (v > 0) - (v < 0)
    return sign


def _neighbour(t, up):
    return float(np.nextafter(np.float32(t), np.float32(2.0 if up else -1.0)))


def exact_status(keys, y, a):
    """0 when the float32 ``a`` is the nearest float32 to the exact root for ``y``, else 1 (Fractions)."""
    if not (0.0 <= a <= 1.0):
        return 1
    sign = _exact_residual(keys, y)
    even = int(np.float32(a).view(np.int32)) % 2 == 0
    if a > 0.0:
        s = sign((Fraction(a) + Fraction(_neighbour(a, False))) / 2)
        if s > 0 or (s == 0 and not even):
            return 1
    if a < 1.0:
        s = sign((Fraction(a) + Fraction(_neighbour(a, True))) / 2)
        if s < 0 or (s == 0 and not even):
            return 1
    return 0


def _nearest(keys, y, a, limit=64):
    """The correctly rounded float32 near a wrong answer ``a`` (walking at most ``limit`` ulps; Fractions)."""
    t = a if 0.0 <= a <= 1.0 else 0.5
    for _ in range(limit):
        if exact_status(keys, y, t) == 0:
            return t
        sign = _exact_residual(keys, y)(Fraction(t))
        t = _neighbour(t, sign < 0)
    return None


# --- one shard ----------------------------------------------------------------

def check_shard(shard, keys, corrupt=None):
    """Check one shard; a dict of its counts.  ``corrupt`` (a value index of this segment, or None):
    move that value's accurate answer by one ulp first (the check of the check)."""
    import numba

    import pchip
    numba.set_num_threads(1)              # Dask runs one shard per worker thread: one core each
    began = time.perf_counter()
    keys32 = [np.float32(k) for k in keys]
    y = values(keys, shard.start, shard.stop)
    a = pchip.inverse(*keys32, y)
    fast = pchip.inverse(*keys32, y, method="fast")
    t64 = pchip.inverse(*(float(k) for k in keys), y.astype(np.float64))
    if corrupt is not None and shard.start <= corrupt < shard.stop:
        i = corrupt - shard.start
        a[i] = np.nextafter(a[i], np.float32(2.0)) if a[i] < 1 else np.nextafter(a[i], np.float32(0.0))
    status = _filter(keys, y, a)
    undecided = np.flatnonzero(status == 2)
    for i in undecided:
        status[i] = exact_status(keys, float(y[i]), float(a[i]))
    rng = np.random.default_rng([shard.segment, shard.start])
    sample = rng.choice(y.size, size=min(CROSS_CHECKS, y.size), replace=False) if y.size else []
    disagreements = sum(exact_status(keys, float(y[i]), float(a[i])) != status[i] for i in sample)
    wrong = np.flatnonzero(status == 1)
    fast_ulps = np.abs(_key(fast) - _key(a))
    first = None
    if wrong.size:
        i = int(wrong[0])
        first = {"index": shard.start + i, "y": float(y[i]), "accurate": float(a[i]),
                 "nearest": _nearest(keys, float(y[i]), float(a[i]))}
    return {"segment": shard.segment, "start": shard.start, "stop": shard.stop, "keys": [float(k) for k in keys],
            "values": int(y.size), "not_correctly_rounded": int(wrong.size), "first_bad": first,
            "fast_max_ulps": int(fast_ulps.max()) if y.size else 0,
            "fast_not_correctly_rounded": int(np.count_nonzero(fast_ulps)),
            "double_rounding": int(np.count_nonzero(t64.astype(np.float32) != a)),
            "undecided_by_filter": int(undecided.size), "cross_checked": int(len(sample)),
            "cross_check_disagreements": int(disagreements), "seconds": time.perf_counter() - began}


# --- the run ------------------------------------------------------------------

def _shard_file(folder, shard):
    return folder / f"{shard.name}.json"


def _kept(folder, shard, keys):
    """A finished shard's stored counts, or None (missing, unreadable, or of other keys or bounds)."""
    path = _shard_file(folder, shard)
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if record.get("keys") != [float(k) for k in keys] or (record.get("start"), record.get("stop")) != shard[1:]:
        return None
    return record


def _client(scheduler, workers):
    """(dask client, cluster or None, engine description)."""
    from dask.distributed import Client, LocalCluster
    if scheduler is not None:
        client = Client(scheduler, timeout="30s")
        n = len(client.scheduler_info()["workers"])
        return client, None, f"dask.distributed scheduler {scheduler}, {n} workers"
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    return Client(cluster), cluster, f"dask.distributed LocalCluster, {n} workers"


def run(out, n_segments=None, values_per_segment=None, scheduler=None, workers=None, progress=True,
        corrupt=None, shard_values=SHARD_VALUES):
    """Run (or resume) the check into ``out``; the summary written to ``out/exhaustive.json``.

    ``corrupt=(segment, index)`` moves one accurate answer by an ulp before it
    is checked (the test that a wrong answer is found and reported).
    """
    out = Path(out)
    folder = out / "exhaustive_shards"
    listed = segments()
    if n_segments is not None and n_segments > len(listed):
        raise ValueError(f"--segments {n_segments}: there are {len(listed)} committed segments")
    shards = plan(n_segments, values_per_segment, shard_values)
    keys_of = {s.segment: listed[s.segment]["keys"] for s in shards}
    todo = [s for s in shards if _kept(folder, s, keys_of[s.segment]) is None]
    began = time.perf_counter()
    engine = None
    if todo:
        client, cluster, engine = _client(scheduler, workers)
        folder.mkdir(parents=True, exist_ok=True)        # once a cluster is there to fill it
        try:
            from dask.distributed import as_completed
            from tqdm import tqdm
            futures = {client.submit(check_shard, s, keys_of[s.segment],
                                     None if corrupt is None or corrupt[0] != s.segment else corrupt[1],
                                     key=f"pchip-exhaustive-{s.name}-{s.stop}", pure=False): s for s in todo}
            bar = tqdm(total=sum(s.stop - s.start for s in todo), unit="value", unit_scale=True,
                       desc="exhaustive", disable=not progress)
            for future in as_completed(futures):
                shard = futures[future]
                try:
                    record = future.result()
                except Exception as exc:
                    raise ValueError(f"shard {shard.name} (segment {shard.segment}, values "
                                     f"{shard.start}..{shard.stop}) failed: {exc}") from None
                write_text(_shard_file(folder, shard), json.dumps(record))
                bar.update(record["values"])
            bar.close()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    wall = time.perf_counter() - began
    records = [_kept(folder, s, keys_of[s.segment]) for s in shards]
    chosen = listed if n_segments is None else listed[:n_segments]
    summary = summarise(records, chosen, values_per_segment, engine, wall, sum(s.stop - s.start for s in todo),
                        shard_values)
    write_text(out / "exhaustive.json", json.dumps(summary, indent=1) + "\n")
    return summary


def summarise(records, chosen, values_per_segment, engine, wall, computed, shard_values=SHARD_VALUES):
    """exhaustive.json's fields from the shards' records."""
    failures = [dict(r["first_bad"], segment=r["segment"], shard=Shard(r["segment"], r["start"], r["stop"]).name)
                for r in records if r["first_bad"] is not None]
    total = sum(r["values"] for r in records)
    worker_seconds = sum(r["seconds"] for r in records)
    per_segment = [sum(r["values"] for r in records if r["segment"] == i) for i in range(len(chosen))]
    return {
        "segments": len(chosen),
        "segment_inputs": [s["keys"] for s in chosen],
        "segment_families": [s["family"] for s in chosen],
        "values_per_segment": per_segment,
        "values_per_segment_limit": values_per_segment,
        "values": total,
        "not_correctly_rounded": sum(r["not_correctly_rounded"] for r in records),
        "first_failures": failures[:10],
        "fast_max_ulps": max((r["fast_max_ulps"] for r in records), default=0),
        "fast_not_correctly_rounded": sum(r["fast_not_correctly_rounded"] for r in records),
        "double_rounding_ties": sum(r["double_rounding"] for r in records),
        "undecided_by_filter": sum(r["undecided_by_filter"] for r in records),
        "cross_checked": sum(r["cross_checked"] for r in records),
        "cross_check_disagreements": sum(r["cross_check_disagreements"] for r in records),
        "shards": len(records),
        "shard_values": shard_values,
        "engine": engine if engine is not None else "resumed: every shard was kept from an earlier run",
        "wall_seconds_this_run": round(wall, 1),
        "values_this_run": computed,
        "cases_per_second": round(computed / wall) if computed and wall > 0 else None,
        "worker_seconds": round(worker_seconds, 1),
        "cases_per_second_per_worker": round(total / worker_seconds) if worker_seconds > 0 else None,
    }
