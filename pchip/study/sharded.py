"""Billion-sample runs of Section III, sharded over every local JAX device.

The NumPy experiments (:mod:`pchip.study.experiments`) run in chunks on one CPU.
Here the same computations (the paper mirror traced with ``jax.numpy``) run
under ``jax.shard_map`` on a one-dimensional mesh of all local devices: each
device draws its own inputs from ``jax.random`` (its key folded with the
device index and the batch number), loops over batches with ``fori_loop``
(bounded memory), and the per-device counts are summed with ``psum``.  The
same code uses one CPU, several GPUs, or (for tests) several CPU devices
made with ``XLA_FLAGS=--xla_force_host_platform_device_count=N`` set before
JAX is imported.

The draws differ from NumPy's generator, so counts agree with
:mod:`pchip.study.experiments` statistically, not bit for bit.
"""
from __future__ import annotations

import functools

import numpy as np

import jax
import jax.numpy as jnp
from jax.sharding import Mesh, PartitionSpec as P

from .. import jax as pj
from .. import paper
from .experiments import THRESHOLDS
from .jax_scope import in_x64
from .paper_jax import paper_newton, paper_poly3, paper_poly3_code

__all__ = ["counts"]

_CODES = (paper.ROOT_NONE, paper.ROOT_POLY2, paper.ROOT_T1, paper.ROOT_T2, paper.ROOT_T3)


def _draw(key, distribution, n):
    kx, kt = jax.random.split(key)
    u = jax.random.uniform(kx, (4, n), dtype=jnp.float64)
    if distribution == "increasing":
        u = jnp.cumsum(u, axis=0)
    elif distribution != "unordered":
        raise ValueError(f"distribution must be 'unordered' or 'increasing', got {distribution!r}")
    return u, jax.random.uniform(kt, (n,), dtype=jnp.float64)


def _batch_counts(key, distribution, batch):
    """Root codes and robustness counts (int64 vector) for one batch."""
    x, t0 = _draw(key, distribution, batch)
    y = paper.pchip.kernel(pj.BACKEND, x[0], x[1], x[2], x[3], t0)
    code = paper_poly3_code(x[0], x[1], x[2], x[3], y)
    roots = jnp.stack([jnp.sum(code == c) for c in _CODES])
    limits = jnp.asarray([float(t) for t in THRESHOLDS])
    rows = []
    for solver in (paper_poly3, jax.vmap(paper_newton),
                   lambda *a: pj.inverse_unjitted(*a, "fast")):
        eps = jnp.abs(solver(x[0], x[1], x[2], x[3], y) - t0)
        rows.append(jnp.sum(eps[:, None] > limits[None, :], axis=0))
    return jnp.concatenate([roots] + rows).astype(jnp.int64)


def _varying(x, axis):
    if hasattr(jax.lax, "pcast"):
        return jax.lax.pcast(x, axis, to="varying")
    return jax.lax.pvary(x, axis)


@in_x64
def counts(distribution, samples, seed=0, batch=1 << 18, devices=None):
    """Root-selection and robustness counts over ``samples`` cases on all devices.

    ``samples`` is rounded up to a whole number of batches per device.
    Returns a dict like :func:`pchip.study.experiments.root_selection` (percentages)
    plus the robustness counts of the analytic, Newton and fast methods.
    """
    devices = list(jax.local_devices()) if devices is None else list(devices)
    n_dev = len(devices)
    per_device = -(-samples // (n_dev * batch))
    mesh = Mesh(np.array(devices), ("d",))
    keys = jax.random.split(jax.random.PRNGKey(seed), n_dev)

    @functools.partial(jax.shard_map, mesh=mesh, in_specs=P("d"), out_specs=P())
    def run(key):
        key = key[0]

        def body(i, acc):
            return acc + _batch_counts(jax.random.fold_in(key, i), distribution, batch)

        width = len(_CODES) + 3 * len(THRESHOLDS)
        # The carry varies over the mesh axis, like the per-device keys.
        zeros = _varying(jnp.zeros(width, dtype=jnp.int64), "d")
        total = jax.lax.fori_loop(0, per_device, body, zeros)
        return jax.lax.psum(total, "d")

    total = np.asarray(jax.jit(run)(keys))
    n = int(per_device * n_dev * batch)
    k = dict(zip(_CODES, (int(v) for v in total[:len(_CODES)])))
    solved = k[paper.ROOT_T1] + k[paper.ROOT_T2] + k[paper.ROOT_T3]
    pair = k[paper.ROOT_T1] + k[paper.ROOT_T2]
    out = {
        "samples": n, "devices": n_dev, "distribution": distribution,
        "t1": 100.0 * k[paper.ROOT_T1] / solved, "t2": 100.0 * k[paper.ROOT_T2] / solved,
        "t3": 100.0 * k[paper.ROOT_T3] / solved,
        "t1_of_t1_t2": 100.0 * k[paper.ROOT_T1] / pair, "t2_of_t1_t2": 100.0 * k[paper.ROOT_T2] / pair,
        "poly2": 100.0 * k[paper.ROOT_POLY2] / n, "none": 100.0 * k[paper.ROOT_NONE] / n,
    }
    rest = total[len(_CODES):].reshape(3, len(THRESHOLDS))
    for name, row in zip(("analytic", "newton", "fast"), rest):
        out[name] = dict(zip(THRESHOLDS, (int(v) for v in row)))
    return out
