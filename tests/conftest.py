import os

import jax
import pytest
from hypothesis import HealthCheck, Phase, settings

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
# `make mutation` runs a few thousand mutants: the same examples for each
# (derandomized), so that a mutant's verdict does not depend on its draw, and
# no shrinking (a mutant needs a failure, not the smallest one).
settings.register_profile(
    "mutation", max_examples=50, deadline=None, derandomize=True, database=None,
    phases=(Phase.explicit, Phase.reuse, Phase.generate), report_multiple_bugs=False,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# `make mutation` forks a child per mutant from a process that ran the tests:
# XLA's thread pools do not survive a fork (a child that calls JAX waits on a
# lock forever), so the run names a JAX platform that does not exist.  JAX then
# never starts, and a test reaching for it is skipped there, after the NumPy
# and Python-float checks it made before (those can still kill a mutant).
JAX_OFF = "mutation-without-jax"

if os.environ.get("JAX_PLATFORMS") == JAX_OFF:
    @pytest.hookimpl(wrapper=True)
    def pytest_pyfunc_call(pyfuncitem):
        try:
            return (yield)
        except RuntimeError as error:
            if f"'{JAX_OFF}'" in str(error):
                pytest.skip("JAX is off in the mutation run")
            raise

    def pytest_collection_modifyitems(items):
        """Quickest tests first, by mutmut's own timings, so that a mutant's first failure comes soon
        (mutmut runs each mutant with -x; the order changes no verdict)."""
        import json
        stats = os.path.join(os.getcwd(), "mutmut-stats.json")
        if os.path.isfile(stats):
            with open(stats, encoding="utf-8") as handle:
                duration = json.load(handle).get("duration_by_test", {})
            items.sort(key=lambda item: duration.get(item.nodeid, 0.0))
