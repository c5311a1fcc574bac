"""The public API's documentation: numpydoc sections, and its examples run as doctests."""
import doctest
import inspect

import pytest

import pchip
import pchip.jax as pj
from pchip import _jax, bezier, solver, spline

PUBLIC = [pchip.inverse, pchip.inverse_hermite, pchip.Spline, pchip.Spline.inverse, pchip.Spline.from_scipy, pj.inverse,
          pchip.CubicBezier, pchip.CubicBezier.parameter, pj.bezier_parameter]


@pytest.mark.parametrize("function", PUBLIC, ids=lambda f: f.__qualname__)
def test_numpydoc_sections(function):
    doc = inspect.getdoc(function)
    wanted = ("Parameters", "Raises", "Examples") if function in (pchip.Spline, pchip.CubicBezier) else (
        "Parameters", "Returns", "Raises", "Examples")
    for section in wanted:
        assert f"{section}\n{'-' * len(section)}" in doc, f"{function.__qualname__} lacks {section}"


@pytest.mark.parametrize("module", [solver, spline, bezier, _jax], ids=lambda m: m.__name__)   # pchip.jax's are _jax's
def test_examples_run(module):
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0


def test_the_package_is_typed():
    from importlib import resources
    assert (resources.files("pchip") / "py.typed").is_file()
    hints = inspect.get_annotations(pchip.inverse, eval_str=False)
    assert {"x0", "y", "method", "return"} <= set(hints)
