"""The paper's two inverses traced in JAX, for Section III's JAX timings and sharded counts.

:func:`paper_poly3` (Fig. 11, InvPCHIP_Poly3) and :func:`paper_newton`
(Eqs. 10-11, a ``while_loop`` per call, as a scalar call in C) run the
mirror's own code (:mod:`pchip.paper`) on the library's JAX backend
(:data:`pchip.jax.BACKEND`), so the study times and counts the same
arithmetic in JAX as in NumPy, up to XLA's fused multiply-adds.  They are
the study's, not the library's: only the timing
(:mod:`pchip.study.timing`) and the sharded counts
(:mod:`pchip.study.sharded`) call them.  Like :mod:`pchip.jax`, they need
JAX's 64-bit mode on (:func:`pchip.study.jax_scope.in_x64`).
"""
from __future__ import annotations

import jax.numpy as jnp
from jax import lax

from .. import paper
from ..jax import BACKEND, require_x64

__all__ = ["paper_poly3", "paper_poly3_code", "paper_newton"]


def paper_poly3(x0, x1, x2, x3, y):
    """Fig. 11 (InvPCHIP_Poly3) traced in JAX, from the mirror's own code."""
    require_x64()
    return paper.inv_pchip_poly3.kernel(BACKEND, x0, x1, x2, x3, y)


def paper_poly3_code(x0, x1, x2, x3, y):
    """Poly3's branch code (see :func:`pchip.paper.poly3`) traced in JAX."""
    return paper.inv_pchip_poly3.kernel(BACKEND, x0, x1, x2, x3, y, return_root=True)[1]


def paper_newton(x0, x1, x2, x3, y, delta=1e-9, max_iter=paper.NEWTON_MAX_ITER):
    """Eqs. (10)-(11) for one segment, as a ``while_loop`` (a scalar call in C)."""
    require_x64()
    m1, m2 = paper.tangents.kernel(BACKEND, x0, x1, x2, x3)

    def cond(state):
        _, n, done = state
        return (~done) & (n < max_iter)

    def body(state):
        t, n, _ = state
        t_new, flat = paper.newton_step.kernel(BACKEND, x1, x2, m1, m2, y, t)
        done = flat | (jnp.abs(t_new - t) < delta) | jnp.isnan(t_new)
        return t_new, n + 1, done

    # The initial state derives from y so that it carries y's sharding type
    # (under shard_map a constant would not match the loop's output).
    y = jnp.asarray(y, dtype=jnp.float64)
    t0 = jnp.full_like(y, 0.5)
    t, _, _ = lax.while_loop(cond, body, (t0, 0, jnp.zeros_like(y, dtype=bool)))
    return jnp.clip(t, 0.0, 1.0)
