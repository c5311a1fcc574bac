import os

import jax
from hypothesis import HealthCheck, settings

# The tests are a program that uses pchip.jax: 64-bit mode on, once, at the
# start (pchip.jax itself changes no JAX setting; tests/test_jax.py checks it
# in a fresh interpreter).
jax.config.update("jax_enable_x64", True)

# Not derandomized: every run explores new examples (a failure prints the
# example and a reproduction blob).  The solver's own properties raise their
# budget with @settings(max_examples=...); the whole-range seeded sample in
# tests/test_whole_range.py is the fixed, deterministic part.
settings.register_profile(
    "ci", max_examples=200, deadline=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
