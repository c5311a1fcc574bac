"""pchip.study.sharded on two forced CPU devices (a subprocess: the flag precedes JAX)."""
import json
import os
import subprocess
import sys


SCRIPT = """
import json
from pchip.study import sharded
print(json.dumps(sharded.counts("increasing", 400_000, seed=2, batch=1 << 16)))
"""


def test_two_device_run_matches_the_paper_percentages():
    env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=2")
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["devices"] == 2 and r["samples"] >= 400_000
    assert abs(r["t1_of_t1_t2"] - 44.0) < 1.0 and abs(r["t2_of_t1_t2"] - 56.0) < 1.0
    assert 0.2 < r["t3"] < 0.7
    counts = [r["newton"][t] for t in ("1e-16", "1e-15", "1e-14", "1e-9", "1e-8", "1e-7")]
    assert counts == sorted(counts, reverse=True)


def test_single_device_default():
    from pchip.study import sharded
    r = sharded.counts("unordered", 50_000, seed=3, batch=1 << 14)
    assert r["devices"] >= 1 and abs(r["t2_of_t1_t2"] - 96.0) < 1.5
