"""Anyone's inverse solver, measured as the solvers-in-use study measures its own.

:func:`evaluate` runs a solver on the cases of :mod:`pchip.study.solvers`
(the ``random``, ``increasing`` and ``adversarial`` PCHIP segments) and
returns the row of REPORT section 8 for it, per set and over all of them,
with its time per inversion.  The solver is any callable; it gets each
segment in the form of its ``kind``, as the study's solvers do:

* ``"hermite"``: ``(x1, x2, m1, m2, y) -> t``, the Hermite segment with the
  exact harmonic-mean tangents rounded once to doubles
  (:func:`pchip.study.solvers.rounded_tangents`), as Blender and SciPy get it;
* ``"bezier"``: ``(p1x, p2x, x) -> t``, the CSS timing function the segment
  is, normalised to [0, 1] (:func:`pchip.study.segment_forms.css_control_points`
  and :func:`~pchip.study.segment_forms.css_target`), as the browsers get it;
* ``"pchip"``: ``(x0, x1, x2, x3, y) -> t``, the keys, as this project's and
  the paper's solvers get them.

The reference, as in section 8, is the exact root t* of the exact PCHIP
(tangents unrounded, :func:`pchip.study.ground_truth.inverse_exact_array`), errors
in ulps of t*; "correctly rounded" means equal to the double nearest t*
(:func:`pchip.exact_roots.pchip_root`).  A ``hermite`` or ``bezier`` solver is
given rounded doubles, so even an exact solver of those doubles is not
always correctly rounded against t*.  Hence the *floor* row, reported
beside the solver's: the correctly rounded root of the very doubles the
solver was given (:func:`pchip.exact_roots.hermite_root`, section 8's floor row,
or :func:`pchip.exact_roots.bezier_root`; for ``pchip``, the correctly rounded
t* itself) against t*, and in each row ``matches_floor``, the share of
cases where the solver returned exactly the floor's double: 1.0 is a
solver correctly rounded for its input (``pchip.inverse_hermite(...,
method="accurate")`` on the ``hermite`` form, for instance).

The statistics are :func:`pchip.study.solvers.statistics`' (one place);
here they are only renamed (``q99_ulps`` -> ``p99_ulps``) and the shares
given as fractions.  Only the solver is timed, on the inputs already in its
form (NumPy arrays if it is vectorised, Python floats otherwise), with
:func:`pchip.study.clock.median_seconds`.
"""
from __future__ import annotations

import math
import numbers
import threading
from dataclasses import dataclass, field

import numpy as np

from .. import exact_roots
from . import ground_truth
from . import segment_forms
from . import report
from . import solvers as study
from .clock import median_seconds

__all__ = ["KINDS", "DEFAULT_N", "DEFAULT_SEED", "DEFAULT_TIME_LIMIT", "TIMING_REPEATS", "SolverError",
           "Evaluation", "evaluate", "solver_name", "comparison_rows", "comparison_figure"]

#: The forms a solver can take, and its signature in each.
KINDS = {"hermite": "(x1, x2, m1, m2, y) -> t", "bezier": "(p1x, p2x, x) -> t",
         "pchip": "(x0, x1, x2, x3, y) -> t"}
#: Cases per set (section 8 uses 8000) and the study's seed (``pchip.study.reproduce.SEED``).
DEFAULT_N = 1000
DEFAULT_SEED = 20140513
#: Seconds one pass of the solver over one set may take.
DEFAULT_TIME_LIMIT = 60.0
#: Timed passes per set (after one warm-up pass), as in the study's timings.
TIMING_REPEATS = 3

OVERALL = "overall"


class SolverError(ValueError):
    """The solver under evaluation raised, returned something other than one t per case, or did
    not finish a pass within the time limit.  The message names the solver and the set."""


@dataclass(frozen=True)
class Evaluation:
    """What :func:`evaluate` returns.

    ``rows[s]`` for each set ``s`` and ``rows["overall"]`` (the union of the
    sets' cases): ``cases``, ``median_ulps``, ``p99_ulps``, ``max_ulps``
    (errors in ulps of t*, over the non-failed cases; None if every case
    failed), ``correctly_rounded`` and ``within_1_ulp`` (fractions of all
    cases), ``failures`` (count: NaN or no root, or t outside [0, 1]),
    ``matches_floor`` (fraction equal to the floor's t) and
    ``ns_per_inversion``.  ``floor`` holds the floor's rows (the same fields
    less the last two); ``statistics`` the rows of
    :func:`pchip.study.solvers.statistics` they come from
    ({set: {"solver": row, "floor": row}}), as the study's figure and tables
    take them.  ``evaluation["overall"]`` is ``evaluation.rows["overall"]``.
    """
    solver: str
    kind: str
    cases_per_set: int
    seed: int
    vectorized: bool
    rows: dict = field(repr=False)
    floor: dict = field(repr=False)
    statistics: dict = field(repr=False)

    def __getitem__(self, key):
        return self.rows[key]

    def table(self):
        """The rows as section 8's Markdown table, the floor's beside each set's."""
        rows = {}
        for s, pair in self.statistics.items():
            rows[s] = pair["solver"]
            rows[f"{s}: floor"] = pair["floor"]
        times = ", ".join(f"{s} {self.rows[s]['ns_per_inversion']:.4g}" for s in self.rows)
        head = (f"{self.solver}: {self.kind} form {KINDS[self.kind]}, {self.cases_per_set} cases per set, "
                f"seed {self.seed}, {'vectorised (NumPy arrays)' if self.vectorized else 'scalar (Python floats)'}; "
                "errors against the exact PCHIP root t*; floor: the correctly rounded root of the doubles "
                "the solver was given")
        return (head + "\n\n" + report.solver_table(rows, first_column="set")
                + f"\n\nns per inversion: {times}")


def solver_name(solver):
    """``module.qualname`` of a function (its repr for other callables)."""
    qualname = getattr(solver, "__qualname__", None)
    if qualname is None:
        return repr(solver)
    module = getattr(solver, "__module__", None)
    return f"{module}.{qualname}" if module and module != "__main__" else qualname


def _check_arguments(kind, n, seed, sets, time_limit, vectorized):
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(map(repr, KINDS))}, got {kind!r}")
    for name, value, low in (("n", n, 1), ("seed", seed, 0)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
            raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    if isinstance(sets, str):
        sets = (sets,)
    sets = tuple(sets)
    unknown = [s for s in sets if s not in study.SETS]
    if not sets or unknown or len(set(sets)) != len(sets):
        raise ValueError(f"sets must be distinct names among {', '.join(map(repr, study.SETS))}, got {sets!r}")
    if isinstance(time_limit, bool) or not isinstance(time_limit, numbers.Real) \
            or not (math.isfinite(time_limit) and time_limit > 0):
        raise ValueError(f"time_limit must be a positive finite number of seconds, got {time_limit!r}")
    if vectorized not in (None, True, False):
        raise ValueError(f"vectorized must be None (detect), True or False, got {vectorized!r}")
    return sets


def _inputs(kind, rows):
    """The solver's arguments for ``rows`` (5, n): a tuple of float arrays."""
    x0, x1, x2, x3, y = (np.asarray(r, dtype=np.float64) for r in rows)
    if kind == "pchip":
        return x0, x1, x2, x3, y
    tangents = [study.rounded_tangents(*row) for row in zip(x0.tolist(), x1.tolist(), x2.tolist(), x3.tolist())]
    m1 = np.array([m[0] for m in tangents])
    m2 = np.array([m[1] for m in tangents])
    if kind == "hermite":
        return x1, x2, m1, m2, y
    control = [segment_forms.css_control_points(*a) for a in zip(x1.tolist(), x2.tolist(), m1.tolist(), m2.tolist())]
    return (np.array([c[0] for c in control]), np.array([c[1] for c in control]),
            np.array([segment_forms.css_target(*a) for a in zip(x1.tolist(), x2.tolist(), y.tolist())]))


#: The floor of each form: the correctly rounded root of the doubles the solver is given.
_FLOOR_ROOT = {"pchip": exact_roots.pchip_root, "hermite": exact_roots.hermite_root, "bezier": exact_roots.bezier_root}


def _floor(kind, args):
    return np.array([_FLOOR_ROOT[kind](*a) for a in zip(*(v.tolist() for v in args))], dtype=np.float64)


def _limited(call, limit, what):
    """``call()`` in a daemon thread: its value, or SolverError if it raises or outlives ``limit`` s.

    A thread cannot be stopped: a call past its limit runs on in the
    background until it returns or the interpreter exits.
    """
    box = {}

    def work():
        try:
            with np.errstate(all="ignore"):
                box["value"] = call()
        except BaseException as exc:          # noqa: BLE001 -- reported to the caller
            box["error"] = exc

    worker = threading.Thread(target=work, name=f"evaluate {what}", daemon=True)
    worker.start()
    worker.join(limit)
    if worker.is_alive():
        raise SolverError(f"{what} did not finish within time_limit={limit:g} s")
    if "error" in box:
        exc = box["error"]
        if isinstance(exc, _AtCase):
            raise SolverError(f"{what} {exc}") from exc.__cause__
        raise SolverError(f"{what} raised {_describe_exception(exc)}") from exc
    return box["value"]


def _describe_exception(exc):
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


class _AtCase(Exception):
    """A scalar solver's failure on one case, already worded."""


class _WrongShape(Exception):
    pass


def _describe(value):
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    if isinstance(value, (list, tuple)):
        return f"a {type(value).__name__} of {len(value)} items"
    return f"{type(value).__name__} {value!r}"[:120]


def _as_array(value, n):
    """A vectorised solver's answer as a float array of shape (n,) (None -> NaN), or _WrongShape."""
    try:
        array = np.asarray(value)
        if array.shape == (n,) and array.dtype.kind == "O":
            array = np.array([np.nan if v is None else v for v in array])
    except Exception:                          # noqa: BLE001 -- any odd object is a wrong answer
        raise _WrongShape(_describe(value)) from None
    if array.shape != (n,) or array.dtype.kind not in "fiu":
        raise _WrongShape(_describe(value))
    return array.astype(np.float64)


def _as_float(value):
    """A scalar solver's answer as a float (None -> NaN), or _WrongShape."""
    if value is None:
        return math.nan
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in "fiu":
        return float(value)
    raise _WrongShape(_describe(value))


def _scalar_pass(solver, scalar_args):
    return [solver(*a) for a in scalar_args]


def _checked_scalar_pass(solver, scalar_args):
    out = []
    for i, a in enumerate(scalar_args):
        try:
            value = solver(*a)
        except Exception as exc:
            raise _AtCase(f"raised {_describe_exception(exc)} at case {i}, arguments {a}") from exc
        try:
            out.append(_as_float(value))
        except _WrongShape as exc:
            raise _AtCase(f"returned {exc} at case {i}, arguments {a}; expected one float t per call") from None
    return out


def _run(solver, name, args, set_name, vectorized, limit):
    """The solver's t on one set (float array), and whether it ran vectorised."""
    n = args[0].size
    what = f"solver {name}"
    where = f"the {set_name} set ({n} cases)"
    array_failure = None
    if vectorized in (None, True):
        try:
            value = _limited(lambda: solver(*args), limit, f"{what}, called with NumPy arrays of {where},")
            return _as_array(value, n), True
        except _WrongShape as exc:
            array_failure = SolverError(f"{what} returned {exc} for NumPy arrays of {where}; expected "
                                        f"one t per case: a float array of shape ({n},)")
        except SolverError as exc:
            if vectorized or "did not finish" in str(exc):
                raise
            array_failure = exc
        if vectorized:
            raise array_failure
    scalar_args = list(zip(*(a.tolist() for a in args)))
    try:
        values = _limited(lambda: _checked_scalar_pass(solver, scalar_args), limit,
                          f"{what}, called with floats on {where},")
    except SolverError as exc:
        if array_failure is None or "did not finish" in str(exc):
            raise
        prefix = f"{what}, called with floats on {where}, "
        raise SolverError(f"{array_failure}; called with floats instead, it {str(exc).removeprefix(prefix)}"
                          ) from exc.__cause__
    return np.array(values, dtype=np.float64), False


def _row(stats, floor_t=None, t=None, ns=None):
    """The task's fields from one row of :func:`pchip.study.solvers.statistics`."""
    row = {
        "cases": stats["cases"],
        "median_ulps": stats["median_ulps"],
        "p99_ulps": stats["q99_ulps"],
        "max_ulps": stats["max_ulps"],
        "correctly_rounded": stats["correctly_rounded_pct"] / 100.0,
        "within_1_ulp": stats["within_1_ulp_pct"] / 100.0,
        "failures": stats["no_root_or_nan"] + stats["outside_unit_interval"],
    }
    if t is not None:
        row["matches_floor"] = float(np.mean(t == floor_t)) if t.size else 0.0
        row["ns_per_inversion"] = ns
    return row


def evaluate(solver, *, kind="hermite", n=DEFAULT_N, seed=DEFAULT_SEED, sets=study.SETS,
             vectorized=None, time_limit=DEFAULT_TIME_LIMIT, name=None):
    """Measure an inverse solver as REPORT section 8 measures the solvers in use.

    Parameters
    ----------
    solver : callable
        ``(x1, x2, m1, m2, y) -> t`` for ``kind="hermite"``, ``(p1x, p2x, x)
        -> t`` for ``"bezier"``, ``(x0, x1, x2, x3, y) -> t`` for ``"pchip"``
        (see the module).  Vectorised (NumPy float arrays in, an array of the
        same shape out) or scalar (Python floats in, one float out).  NaN or
        None means "no root"; any exception is an error (return NaN instead).
    kind : {"hermite", "bezier", "pchip"}
        The form the solver takes the segment in.
    n : int
        Cases per set (default 1000; section 8 uses 8000).  The exact roots
        take about half a millisecond a case.
    seed : int
        The cases' seed (default: the study's, 20140513).
    sets : sequence of str
        Among ``"random"``, ``"increasing"``, ``"adversarial"`` (default all).
    vectorized : None, True or False
        None (default): call it with arrays, and, if that raises or returns
        another shape, with floats.  True or False: only that way.
    time_limit : float
        Seconds one pass over one set may take (default 60); the timing's
        warm-up and three timed passes of a set may take four times that.
        The solver runs in a thread, which cannot be stopped: a call past the
        limit runs on in the background until it returns.
    name : str, optional
        The solver's name in messages and tables (default ``module.qualname``).

    Returns
    -------
    Evaluation
        ``evaluation.rows``: {set or "overall": row}, each row with
        ``cases``, ``median_ulps``, ``p99_ulps``, ``max_ulps``,
        ``correctly_rounded``, ``within_1_ulp``, ``failures``,
        ``matches_floor``, ``ns_per_inversion``; ``evaluation.floor``: the
        floor's rows; ``evaluation.table()``: section 8's table.

    Raises
    ------
    ValueError
        A bad ``kind``, ``n``, ``seed``, ``sets``, ``vectorized`` or
        ``time_limit`` (the message names it).
    SolverError
        (a ValueError) The solver raised, returned other than one t per case,
        or did not finish a pass within ``time_limit``; the message names the
        solver and the set.
    TypeError
        ``solver`` is not callable.

    Examples
    --------
    >>> import pchip
    >>> from pchip.study import evaluate
    >>> result = evaluate(lambda *a: pchip.inverse(*a, method="accurate"), kind="pchip", n=20)
    >>> result["overall"]["correctly_rounded"], result["overall"]["failures"]
    (1.0, 0)
    """
    if not callable(solver):
        raise TypeError(f"solver must be callable, got {type(solver).__name__}")
    sets = _check_arguments(kind, n, seed, sets, time_limit, vectorized)
    name = solver_name(solver) if name is None else str(name)
    all_cases = study.cases(int(n), int(seed))
    pieces = {"t": [], "floor": [], "t*": [], "rounded": []}
    rows, floor_rows, statistics = {}, {}, {}
    total_seconds = 0.0
    for s in sets:
        cases = all_cases[s]
        args = _inputs(kind, cases)
        given = tuple(np.array(a, copy=True) for a in args)     # the solver's own copies: it may write into them
        t, vectorized = _run(solver, name, given, s, vectorized, float(time_limit))
        call_args = given if vectorized else list(zip(*(a.tolist() for a in args)))
        seconds = _limited(lambda: median_seconds(lambda: solver(*call_args) if vectorized
                                                  else _scalar_pass(solver, call_args), TIMING_REPEATS),
                           (TIMING_REPEATS + 1) * float(time_limit), f"solver {name}, timed on the {s} set,")
        total_seconds += seconds
        t_exact = ground_truth.inverse_exact_array(*(np.asarray(r, dtype=np.float64) for r in cases))
        t_rounded = _floor("pchip", cases)
        floor_t = t_rounded if kind == "pchip" else _floor(kind, args)
        for key, value in (("t", t), ("floor", floor_t), ("t*", t_exact), ("rounded", t_rounded)):
            pieces[key].append(value)
        statistics[s] = {"solver": study.statistics(t, t_exact, t_rounded),
                         "floor": study.statistics(floor_t, t_exact, t_rounded)}
        rows[s] = _row(statistics[s]["solver"], floor_t, t, 1e9 * seconds / t.size)
        floor_rows[s] = _row(statistics[s]["floor"])
    t, floor_t, t_exact, t_rounded = (np.concatenate(pieces[k]) for k in ("t", "floor", "t*", "rounded"))
    statistics[OVERALL] = {"solver": study.statistics(t, t_exact, t_rounded),
                           "floor": study.statistics(floor_t, t_exact, t_rounded)}
    rows[OVERALL] = _row(statistics[OVERALL]["solver"], floor_t, t, 1e9 * total_seconds / t.size)
    floor_rows[OVERALL] = _row(statistics[OVERALL]["floor"])
    return Evaluation(solver=name, kind=kind, cases_per_set=int(n), seed=int(seed), vectorized=bool(vectorized),
                      rows=rows, floor=floor_rows, statistics=statistics)


def comparison_rows(evaluation, progress=False):
    """The study's rows on the evaluation's cases ({set: {solver: statistics row}}), the evaluated
    solver's first: this project's, the paper's and the ported solvers, and section 8's floor."""
    all_cases = study.cases(evaluation.cases_per_set, evaluation.seed)
    out = {}
    for s in (k for k in evaluation.statistics if k != OVERALL):
        solved = study.solve_all(all_cases[s], progress=progress)
        out[s] = {evaluation.solver: evaluation.statistics[s]["solver"]}
        out[s].update({name: study.statistics(solved[name], solved["t*"], solved["correctly rounded"])
                       for name in study.PORTABLE_SOLVERS + (study.FLOOR,)})
    return out


def comparison_figure(evaluation, progress=False):
    """The study's error figure (:func:`pchip.study.figures.solvers_in_use`) with the evaluated
    solver on top of the study's solvers, on the same cases."""
    from . import figures
    return figures.solvers_in_use(comparison_rows(evaluation, progress=progress))
