"""The JAX backend: the project's inverse PCHIP, per segment, per spline and per CSS curve.

Two precisions, chosen by the arguments as NumPy chooses:

* **float32** (JAX's default mode, GPUs, TPUs): :func:`inverse`,
  :func:`inverse_hermite` and :func:`bezier_parameter` run the float32 kernel
  of :mod:`pchip._jax32` -- no float64 operation inside the traced kernel
  (float-float arithmetic where the certificate needs more), float32 out.
  ``accurate`` is the float32 nearest the exact root of the float32 inputs,
  the same bits as NumPy's float32 ``accurate``; ``fast`` is within 2 float32
  ulps.  In the default mode every call computes in float32 (Python numbers
  are float32 there); a float64 NumPy argument is refused with a
  ``RuntimeError`` naming it (JAX would narrow it silently).  With 64-bit
  mode on, float32 arguments (alone or with Python numbers) still compute in
  float32.  ``inverse32_unjitted``, ``inverse_hermite32_unjitted`` and
  ``bezier_parameter32_unjitted`` are the float32 kernels before ``jit``.
* **float64**: everything else, including :meth:`pchip.Spline.inverse` with
  ``backend="jax"``, needs JAX's 64-bit mode.  Importing this module changes
  no JAX setting (JAX's documentation leaves the flag to the program, set
  once at its start); a float64 function called while 64-bit mode is off
  raises a ``RuntimeError`` that says how to turn it on::

    import jax
    jax.config.update("jax_enable_x64", True)      # at the start of the program
    # or, for one block only:
    with jax.enable_x64(True):
        t = pchip.jax.inverse(x0, x1, x2, x3, y)

Why an error rather than a scoped switch inside each call: inside a user's
``jit``, ``grad`` or ``vmap`` the arrays are already traced in the user's
precision, and a library that turned 64-bit on for its own part would mix
float32 and float64 in one computation behind the user's back.

* :func:`inverse` -- the same solver as :func:`pchip.inverse` (one source,
  :func:`pchip.solver.inverse_on`, traced with ``jax.numpy``), jit-compiled,
  vmap-able, and differentiable: a ``custom_jvp`` applies the implicit
  function theorem to P(t; x0..x3) = y, so dt/dy = 1 / P'(t) and
  dt/dx_i = -(dP/dx_i) / P'(t).  Where y is clamped (outside the segment) or
  x1 == x2, the derivatives are 0.
* :func:`inverse_hermite` -- the per-segment inverse from end values and
  tangents, used by :meth:`pchip.Spline.inverse` with ``backend="jax"``.
* :func:`bezier_parameter` -- the same core under
  :meth:`pchip.CubicBezier.parameter` (and, with the segment search,
  :meth:`pchip.Spline.inverse` with ``backend="jax"``).
* :func:`inverse_unjitted`, :func:`inverse_hermite_unjitted`,
  :func:`bezier_parameter_unjitted` -- the same computations before ``jit``,
  for a caller's own ``jit``, ``vmap`` or loop; :data:`BACKEND` is the backend
  object they run on (:mod:`pchip.backend`), and :data:`COMPILER_OPTIONS` the
  XLA options the jitted ones compile with.

(The paper's own two solvers traced in JAX, for the study's timing, are
:mod:`pchip.study.paper_jax`; they are built on :data:`BACKEND`.)

Speed and numerics on XLA:CPU:

* The solver compiles to one fused loop (see :class:`pchip._core.backends.jax.JaxBackend` for
  the division forms that allow it), and :func:`inverse`, :func:`inverse_hermite`
  and the spline inverse compile with ``COMPILER_OPTIONS`` (8-wide
  vectors) when they are the outermost jit; inside a user's jit, grad or vmap
  they trace plainly and run with XLA's defaults (``benchmarks/run.py``
  times both).
* XLA contracts ``a * b + c`` into fused multiply-adds, so ``fast`` results
  (and anything else traced on :data:`BACKEND`) may differ from NumPy's in
  the last few bits; ``accurate`` results are the correctly rounded doubles
  either way, the same as NumPy's bit for bit (``tests/test_whole_range.py``).
* ``accurate``'s undecided inversions (rare: near-ties and extreme
  magnitudes, see :mod:`pchip.solver`) are settled on the host by
  :mod:`pchip.exact_roots` through ``jax.pure_callback``, inside a ``lax.cond``
  taken only when the solver's loop flagged one.

The flush-to-zero limits.  XLA:CPU reads subnormal operands and results as
zero (JAX's documented behaviour).  ``accurate`` has no limit from it: its
certificate works on values rescaled exactly (subnormal inputs are rebuilt
from their mantissas), and whatever it cannot decide is settled exactly on
the host, subnormal roots included.  ``fast`` has two, tested at their
boundary in ``tests/test_jax.py`` and ``tests/test_whole_range.py``:

* a root below 2^-1022 (a subnormal t) is returned as 0;
* in a segment with max(|x1|, |x2|) >= 2^-960 (below it the solver rescales
  by 2^128, exactly), a subnormal input, or a subnormal difference y - x1 or
  x2 - y, reads as 0: with y - x1 below 2^-1022, t comes out 0 (the root of
  the linear segment -1, 0, 1, 2 at y = 2^-1023 is 2^-1023; ``fast`` in JAX
  gives 0).
"""

from __future__ import annotations

try:
    import jax  # noqa: F401 -- the one import that says which extra is missing
except ModuleNotFoundError as exc:
    raise ModuleNotFoundError(f"pchip.jax needs JAX (module {exc.name} is missing): pip install \".[jax]\" in "
                              "the clone, or make", name=exc.name) from None

from ._jax import (BACKEND, COMPILER_OPTIONS, X64_HELP, bezier_parameter, bezier_parameter32_unjitted,
                   bezier_parameter_unjitted, inverse, inverse32_unjitted, inverse_hermite, inverse_hermite32_unjitted,
                   inverse_hermite_unjitted, inverse_unjitted, require_x64)

__all__ = ["X64_HELP", "require_x64", "inverse", "inverse_hermite", "bezier_parameter", "inverse_unjitted",
           "inverse_hermite_unjitted", "bezier_parameter_unjitted", "inverse32_unjitted", "inverse_hermite32_unjitted",
           "bezier_parameter32_unjitted", "BACKEND", "COMPILER_OPTIONS"]
