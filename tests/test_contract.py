"""The input contract (pchip.validation.CONTRACT, docs/contract.md) as a matrix:
every public entry point x every kind of input, each cell checked against the
table -- the documented result (type, dtype, shape, and the value of the same
call on plain floats: nothing lost) or the documented exception, with a
message naming the argument, and never a RuntimeWarning."""
from __future__ import annotations

import re
import warnings
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import pchip
from pchip.validation import CONTRACT, NotRealError

ROOT = Path(__file__).resolve().parents[1]


# --- the kinds of input: (contract row, make(base) -> input or None where it cannot denote base, outcome)
# outcome: "scalar" (a Python float), "array" (float64 array; shape from the input), or an exception class.

def _integral(base):
    return float(base).is_integer()


#: What a maker returns where its kind cannot denote the base value (the cell does not apply).
NA = object()


def _when(test, make):
    return lambda b: make(b) if test(b) else NA


FLOAT32_ROW = "float32 arrays or scalars, alone or with Python numbers (NumPy's promotion gives float32)"

KINDS = {
    "float": ("Python float, int, bool", float, "scalar"),
    "int": ("Python float, int, bool", _when(_integral, int), "scalar"),
    "bool": ("Python float, int, bool", _when(lambda b: b in (0.0, 1.0), bool), "scalar"),
    "Fraction": ("Fraction, Decimal", Fraction, "scalar"),
    "Decimal": ("Fraction, Decimal", lambda b: Decimal(repr(b)), "scalar"),
    "float16": ("NumPy float16, float64 scalar or 0-d array", np.float16, "scalar"),
    "float32": (FLOAT32_ROW, np.float32, "scalar32"),
    "float64": ("NumPy float16, float64 scalar or 0-d array", np.float64, "scalar"),
    "0-d array": ("NumPy float16, float64 scalar or 0-d array", np.array, "scalar"),
    "int64": ("NumPy integer or bool scalar", _when(_integral, np.int64), "scalar"),
    "uint8": ("NumPy integer or bool scalar", _when(lambda b: _integral(b) and 0 <= b < 256, np.uint8), "scalar"),
    "bool_": ("NumPy integer or bool scalar", _when(lambda b: b in (0.0, 1.0), np.bool_), "scalar"),
    "list": ("list, tuple (nested)", lambda b: [b], "array"),
    "tuple": ("list, tuple (nested)", lambda b: (b,), "array"),
    "nested list": ("list, tuple (nested)", lambda b: [[b], [b]], "array"),
    "list of Fractions": ("list, tuple (nested)", lambda b: [Fraction(b)], "array"),
    "float32 array": (FLOAT32_ROW, lambda b: np.array([b], np.float32), "array32"),
    "float32 beside float64": ("float32 beside a float64 argument (array, NumPy scalar, or a curve's float64 keys)",
                               lambda b: np.float32(b), "scalar"),
    "int array": ("NumPy array of bool, integers, float16/64", _when(_integral, lambda b: np.array([b], int)),
                  "array"),
    "bool array": ("NumPy array of bool, integers, float16/64",
                   _when(lambda b: b in (0.0, 1.0), lambda b: np.array([b], bool)), "array"),
    "object array": ("object array of real numbers (Fraction, Decimal, int)",
                     lambda b: np.array([Fraction(b), Decimal(repr(b))], dtype=object), "array"),
    "zero-size": ("zero-size array", lambda b: np.empty(0), "array"),
    "exact longdouble": ("longdouble that float64 holds exactly", np.longdouble, "scalar"),
    "exact longdouble array": ("longdouble that float64 holds exactly",
                               lambda b: np.array([b], np.longdouble), "array"),
    "inexact longdouble": ("longdouble that float64 cannot hold",
                           lambda b: (np.longdouble(b) + np.longdouble(1) / 3
                                      if np.finfo(np.longdouble).nmant > 52 else NA), ValueError),
    "huge int": ("a number beyond the double range (int, Fraction, Decimal; alone or in a list)", lambda b: 10 ** 400, ValueError),
    "huge int in a list": ("a number beyond the double range (int, Fraction, Decimal; alone or in a list)", lambda b: [b, 10 ** 400],
                           ValueError),
    "huge Fraction": ("a number beyond the double range (int, Fraction, Decimal; alone or in a list)", lambda b: Fraction(10 ** 400, 3), ValueError),
    "huge Decimal in a list": ("a number beyond the double range (int, Fraction, Decimal; alone or in a list)", lambda b: [b, Decimal("1e400")], ValueError),
    "longdouble beyond the double range": ("longdouble that float64 cannot hold",
                                           lambda b: (np.longdouble("1e400") if np.finfo(np.longdouble).maxexp > 1024
                                                      else NA), ValueError),
    "masked arrays in a list": ("masked array with masked elements",
                                lambda b: [np.ma.masked_array([b], mask=[True])], ValueError),
    "np.ma.masked in a tuple": ("masked array with masked elements", lambda b: (b, np.ma.masked), ValueError),
    "timedelta64 in a list": ("datetime64, timedelta64", lambda b: [np.timedelta64(1, "ns"), b], NotRealError),
    "masked, none masked": ("masked array without masked elements",
                            lambda b: np.ma.masked_array([b], mask=[False]), "array"),
    "masked": ("masked array with masked elements", lambda b: np.ma.masked_array([b, b], mask=[False, True]),
               ValueError),
    "complex": ("complex (scalar, array, or complex128 with zero imaginary part)", complex, NotRealError),
    "complex array": ("complex (scalar, array, or complex128 with zero imaginary part)",
                      lambda b: np.array([b], complex), NotRealError),
    "None": ("None, str, bytes, object", lambda b: None, NotRealError),
    "str": ("None, str, bytes, object", repr, NotRealError),
    "bytes": ("None, str, bytes, object", lambda b: repr(b).encode(), NotRealError),
    "object": ("None, str, bytes, object", lambda b: object(), NotRealError),
    "datetime64": ("datetime64, timedelta64", lambda b: np.datetime64("2026-01-01"), NotRealError),
    "timedelta64": ("datetime64, timedelta64", lambda b: np.timedelta64(1, "s"), NotRealError),
    "timedelta64 array": ("datetime64, timedelta64", lambda b: np.array([1, 2], "m8[s]"), NotRealError),
    "ragged list": ("ragged list", lambda b: [[b], [b, b]], NotRealError),
}


def _as_floats(value):
    """What the contract says ``value`` denotes, for the reference call (plain floats)."""
    if isinstance(value, np.ma.MaskedArray):
        value = value.data
    if isinstance(value, (list, tuple, np.ndarray)):
        return np.array([_as_floats(v) for v in np.asarray(value, dtype=object).reshape(-1)]
                        ).reshape(np.shape(np.asarray(value, dtype=object)))
    return float(value)


# --- the entry points: (name, {argument: base value}, call(**arguments))

def _spline(**kw):
    return pchip.Spline(np.array([0.0, 1.0, 3.0, 10.0]), **kw)


ENTRY_POINTS = {
    "inverse": (dict(x0=0.0, x1=1.0, x2=2.0, x3=3.0, y=1.5), lambda a: pchip.inverse(**a)),
    "inverse fast": (dict(x0=0.0, x1=1.0, x2=2.0, x3=3.0, y=1.5), lambda a: pchip.inverse(**a, method="fast")),
    "inverse_hermite": (dict(x1=1.0, x2=2.0, m1=1.0, m2=0.0, y=1.5), lambda a: pchip.inverse_hermite(**a)),
    "Spline.__call__": (dict(u=1.5), lambda a: _spline()(a["u"])),
    "Spline.inverse": (dict(y=2.0), lambda a: _spline().inverse(a["y"])),
    "Spline(knots=).inverse": (dict(y=2.0), lambda a: _spline(knots=[0.0, 1.0, 2.0, 4.0]).inverse(a["y"])),
    "Spline.locate": (dict(y=2.0), lambda a: _spline().locate(a["y"])[1]),
    "CubicBezier": (dict(p1x=0.25, p1y=0.125, p2x=0.25, p2y=1.0),
                    lambda a: pchip.CubicBezier(**a).parameter(0.5)),
    "CubicBezier.parameter": (dict(x=0.5), lambda a: pchip.CubicBezier(0.25, 0.125, 0.25, 1.0).parameter(a["x"])),
    "CubicBezier.__call__": (dict(x=0.5), lambda a: pchip.CubicBezier(0.25, 0.125, 0.25, 1.0)(a["x"])),
}

# The curves' key arrays: the array kinds apply (a scalar is refused for its shape).
ARRAY_ENTRY_POINTS = {
    "Spline(values)": ("values", [0.0, 1.0, 3.0, 10.0], lambda v: pchip.Spline(v).inverse(2.0)),
    "Spline(knots)": ("knots", [0.0, 1.0, 2.0, 4.0],
                      lambda k: pchip.Spline([0.0, 1.0, 3.0, 10.0], knots=k).inverse(2.0)),
}


#: The entry points whose other inputs are Python floats, so that one float32 argument
#: promotes to float32 (NumPy 2: Python numbers are weak).  The curves' own keys are float64
#: in the others (Spline([...]), CubicBezier(0.25, ...)): float32 there promotes to float64.
FLOAT32_ENTRIES = {"inverse", "inverse fast", "inverse_hermite", "CubicBezier"}


def _cells():
    """Every (entry point, argument, kind) where the kind can denote the argument's value."""
    for entry, (bases, _) in ENTRY_POINTS.items():
        for name in bases:
            for kind, (_, make, _) in KINDS.items():
                if kind == "float32 beside float64" and entry in FLOAT32_ENTRIES:
                    continue                    # no float64 argument beside it there
                if make(bases[name]) is not NA:
                    yield pytest.param(entry, name, kind, id=f"{entry}-{name}-{kind}")


def _check_refusal(outcome, name, call):
    with pytest.raises(outcome) as info:
        call()
    assert re.search(rf"\b{re.escape(name)}\b", str(info.value)), (name, str(info.value))
    return True


@pytest.mark.parametrize("entry, name, kind", list(_cells()))
def test_contract_cell(entry, name, kind):
    bases, call = ENTRY_POINTS[entry]
    row, make, outcome = KINDS[kind]
    assert row in CONTRACT
    value = make(bases[name])
    arguments = dict(bases, **{name: value})
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        if not isinstance(outcome, str):
            _check_refusal(outcome, name, lambda: call(arguments))
            return
        result = call(arguments)
        reference = call(dict(bases, **{name: _as_floats(value)}))
    if outcome in ("scalar32", "array32"):
        if entry in FLOAT32_ENTRIES:
            want = np.float32 if outcome == "scalar32" else np.ndarray
            assert type(result) is want and np.asarray(result).dtype == np.float32, type(result)
            # these inputs are exact in float32 and their roots not near a float32 midpoint
            assert np.array_equal(result, np.asarray(reference).astype(np.float32), equal_nan=True)
            return
        outcome = outcome[:-2]          # a float64 curve: float64, as NumPy promotes
    if outcome == "scalar":
        assert type(result) is float, type(result)
        assert result == reference or (np.isnan(result) and np.isnan(reference))
    else:
        assert isinstance(result, np.ndarray) and result.dtype == np.float64, type(result)
        assert result.shape == np.shape(_as_floats(value)), result.shape
        assert np.array_equal(result, reference, equal_nan=True)


@pytest.mark.parametrize("entry", list(ARRAY_ENTRY_POINTS))
@pytest.mark.parametrize("kind", ["list", "tuple", "float32 array", "int array", "object array of keys",
                                  "masked, none masked", "exact longdouble array", "inexact longdouble",
                                  "huge int in a list", "masked", "complex array", "None", "str",
                                  "timedelta64 array", "ragged list"])
def test_contract_cell_for_key_arrays(entry, kind):
    name, base, call = ARRAY_ENTRY_POINTS[entry]
    makers = {
        "list": (list, "ok"), "tuple": (tuple, "ok"),
        "float32 array": (lambda b: np.array(b, np.float32), "ok"),
        "int array": (lambda b: np.array(b, int), "ok"),
        "object array of keys": (lambda b: np.array([Fraction(v) for v in b], dtype=object), "ok"),
        "masked, none masked": (lambda b: np.ma.masked_array(b), "ok"),
        "exact longdouble array": (lambda b: np.array(b, np.longdouble), "ok"),
        "inexact longdouble": (lambda b: (np.array(b, np.longdouble) + np.longdouble(1) / 3
                                          if np.finfo(np.longdouble).nmant > 52 else NA), ValueError),
        "huge int in a list": (lambda b: b[:-1] + [10 ** 400], ValueError),
        "masked": (lambda b: np.ma.masked_array(b, mask=[0, 0, 1, 0]), ValueError),
        "complex array": (lambda b: np.array(b, complex), NotRealError),
        "None": (lambda b: None, NotRealError), "str": (lambda b: "0 1 3 10", NotRealError),
        "timedelta64 array": (lambda b: np.array(b, int).astype("m8[s]"), NotRealError),
        "ragged list": (lambda b: [b, b[:2]], NotRealError),
    }
    make, outcome = makers[kind]
    if entry == "Spline(knots)" and kind == "None":
        outcome = "ok"                                   # knots=None is the uniform curve, documented
    value = make(base)
    if value is NA:
        pytest.skip("longdouble is float64 here")
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        if outcome != "ok":
            _check_refusal(outcome, name, lambda: call(value))
            return
        want = pchip.Spline([0.0, 1.0, 3.0, 10.0]).inverse(2.0) if value is None else call(np.array(base))
        assert call(value) == want


@pytest.mark.parametrize("entry", list(ENTRY_POINTS))
def test_arguments_that_do_not_broadcast_are_named(entry):
    bases, call = ENTRY_POINTS[entry]
    if len(bases) < 2:
        pytest.skip("one array argument")
    first, second = list(bases)[:2]
    arguments = dict(bases, **{first: [bases[first]] * 2, second: [bases[second]] * 3})
    with pytest.raises(ValueError, match=rf"{first}.*{second}.*broadcast"):
        call(arguments)


def test_the_matrix_covers_every_row_of_the_contract(record_property):
    rows = {row for row, _, _ in KINDS.values()} | {"arguments that do not broadcast",
                                                    "a Python float beyond float32's range beside float32 arguments"}
    assert rows == set(CONTRACT)
    # its size goes to pytest's report (--junitxml), not among the dots
    record_property("contract_matrix", f"{len(ENTRY_POINTS)} entry points x their arguments x {len(KINDS)} kinds = "
                                       f"{len(list(_cells()))} cells (where the kind can denote the value), "
                                       f"{len(ARRAY_ENTRY_POINTS)} key arrays x 15 kinds, 4 JAX entry points x 15 kinds")


@pytest.mark.parametrize("entry", sorted(FLOAT32_ENTRIES))
def test_a_python_float_beyond_float32_beside_float32_arguments_is_refused_by_name(entry):
    bases, call = ENTRY_POINTS[entry]
    names = list(bases)
    arguments = {n: np.float32(v) for n, v in bases.items()}
    arguments[names[-1]] = 1e300
    _check_refusal(ValueError, names[-1], lambda: call(arguments))


def test_the_docs_table_is_the_contract():
    text = (ROOT / "docs" / "contract.md").read_text()
    first = text.split("| input | gives |", 1)[1].split("\n\n", 1)[0]        # the contract's own table
    table = dict(re.findall(r"^\| (.+?) \| (.+?) \|$", first, flags=re.M)[1:])
    assert table == CONTRACT


def test_scalar_in_scalar_out_and_the_same_for_sequences():
    s = pchip.Spline([0.0, 1.0, 3.0, 10.0])
    k, t = s.locate(2.0)
    assert type(k) is int and type(t) is float
    ks, ts = s.locate([2.0])
    assert ks.dtype == np.int64 and ks.tolist() == [k] and ts.tolist() == [t]
    assert pchip.inverse(0, 1, 2, 3, Fraction(3, 2)) == pchip.inverse(0, 1, 2, 3, [Fraction(3, 2)])[0]


def test_curves_that_cannot_be_inverted_say_why_in_words_the_user_can_act_on():
    from scipy.interpolate import CubicHermiteSpline
    wavy = pchip.Spline.from_scipy(CubicHermiteSpline([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], [1.0, 0.0, -1.0]))
    with pytest.raises(ValueError, match="monotone curve") as info:
        wavy.inverse(0.5)
    assert "tangents=" not in str(info.value)
    with pytest.raises(ValueError, match="tangents='monotone'.*'harmonic'"):
        pchip.Spline([0.0, 1.0, 3.0], tangents="harmonic").inverse(1.0)


def test_values_whose_differences_overflow_are_refused_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="differences .* overflow"):
            pchip.Spline([-1.7e308, 1.7e308])


def test_curves_between_huge_values_warn_never_and_refuse_what_overflows():
    big = np.finfo(float).max
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="knots .* overflow"):
            pchip.Spline([0.0, 1.0], knots=[-1e308, 1e308])
        assert pchip.Spline([0.0, big, big, 0.0], tangents="regular")(1.5) == np.inf   # the true value overflows
        with pytest.raises(ValueError, match="ends"):
            pchip.Spline([0.0, 1.0, 2.0], ends=np.array(["flat"]))
        with pytest.raises(ValueError, match="method"):
            pchip.inverse(0.0, 1.0, 2.0, 3.0, 1.5, method=np.array(["fast", "fast"]))


def test_from_scipy_takes_power_form_real_curves_only_and_warns_never():
    from scipy.interpolate import BPoly, CubicHermiteSpline, PchipInterpolator
    with pytest.raises(TypeError, match="PPoly.*BPoly"):
        pchip.Spline.from_scipy(BPoly.from_derivatives([0.0, 1.0], [[0.0, 1.0], [1.0, 1.0]]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(NotRealError, match="curve.c"):
            pchip.Spline.from_scipy(CubicHermiteSpline([0, 1, 3], [1j, 2 + 1j, 3 + 1j], [1, 1, 1]))
        wide = PchipInterpolator([0.0, 1e200], [0.0, 1.0])
        assert pchip.Spline.from_scipy(wide)(0.5e200) == 0.5        # (SciPy itself gives NaN there)


def test_an_array_valued_bezier_shows_its_values():
    assert repr(pchip.CubicBezier([0.25, 0.5], 0.1, 0.25, 1.0)).startswith("CubicBezier(array([0.25, 0.5 ])")


@pytest.mark.parametrize("kind", ["float", "Fraction", "Decimal", "float32", "list", "object array", "zero-size",
                                  "masked, none masked", "masked", "complex", "None", "str", "timedelta64",
                                  "ragged list", "huge int"])
@pytest.mark.parametrize("entry", ["inverse", "inverse_hermite", "bezier_parameter", "Spline.inverse(jax)"])
def test_jax_contract_cell(entry, kind):
    pj = pytest.importorskip("pchip.jax")
    calls = {
        "inverse": ("y", 1.5, lambda v: pj.inverse(0.0, 1.0, 2.0, 3.0, v)),
        "inverse_hermite": ("y", 1.5, lambda v: pj.inverse_hermite(1.0, 2.0, 1.0, 0.0, v)),
        "bezier_parameter": ("x", 0.5, lambda v: pj.bezier_parameter(0.25, 0.25, v)),
        "Spline.inverse(jax)": ("y", 2.0, lambda v: _spline().inverse(v, backend="jax")),
    }
    name, base, call = calls[entry]
    _, make, outcome = KINDS[kind]
    value = make(base)
    if value is NA:
        pytest.skip(f"{kind} cannot denote {base!r}")
    if not isinstance(outcome, str):
        _check_refusal(outcome, name, lambda: call(value))
        return
    result = np.asarray(call(value))
    if outcome in ("scalar32", "array32") and entry != "Spline.inverse(jax)":
        # float32 beside Python floats promotes to float32, as in NumPy: the float32 kernel
        assert result.dtype == np.float32 and result.shape == np.shape(_as_floats(value))
        assert np.array_equal(result, np.asarray(call(_as_floats(value))).astype(np.float32))
        return
    assert result.dtype == np.float64 and result.shape == np.shape(_as_floats(value))
    assert np.array_equal(result, np.asarray(call(_as_floats(value))))


def test_jax_arguments_that_do_not_broadcast_are_named():
    pj = pytest.importorskip("pchip.jax")
    with pytest.raises(ValueError, match="x0, x1, x2, x3, y do not broadcast.*x0 \\(2,\\)"):
        pj.inverse([0.0, 0.0], [1.0, 1.0, 1.0], 2.0, 3.0, 1.5)
    with pytest.raises(ValueError, match="p1x must be finite"):          # CubicBezier's words
        pj.bezier_parameter(np.nan, 0.5, 0.5)
    with pytest.raises(ValueError, match="p1x must be finite"):
        pchip.CubicBezier(np.nan, 0.0, 0.5, 1.0)
