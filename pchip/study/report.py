"""results/REPORT.md, results/machine.md and README's summary: the paper's Section III beside ours.

Rendered from the numbers of one ``reproduce`` run: every number comes from
``section3.json`` (portable), ``machine.json`` or ``timing.json`` (this
machine), every paper value from :data:`pchip.study.experiments.PAPER`, and
every verdict from the rules below, which the report states.
"""
from __future__ import annotations

import os

from . import count_test, timing
from .experiments import PAPER, THRESHOLDS

__all__ = ["ROOT_TOLERANCE", "T3_TOLERANCE", "TIMING_TOLERANCE", "ENRICHMENT", "count_verdict", "roots_agree",
           "timing_agrees", "hypothesis_verdict", "ranked_hypotheses", "fig4_answer", "render", "render_machine",
           "readme_summary", "replace_block", "solver_table", "failing_solvers"]

#: Root-selection percentages agree within the rounding of the paper's
#: printed values: t1 and t2 are integers (4 / 96, 44 / 56), t3 has one
#: decimal (~0.1, ~0.4).
ROOT_TOLERANCE = 0.5
T3_TOLERANCE = 0.05
#: The timing ratio agrees within this much of the paper's.
TIMING_TOLERANCE = timing.TIMING_TOLERANCE


#: The thresholds of each method's counts that the paper reports.
COUNTS = {"analytic": ("1e-16", "1e-15", "1e-14"), "newton": ("1e-9", "1e-8", "1e-7"),
          "newton_delta_1e-8": ("1e-9",)}
_RULE = (f"a count is compared with the paper's (out of {count_test.PAPER_SAMPLES:,} cases) by the exact "
         "conditional test of two Poisson counts at the sample sizes they were drawn at (two-sided, "
         f"level {count_test.ALPHA:g}); where the paper's rate predicts fewer than {count_test.MIN_EXPECTED} "
         f"cases in our sample, only a difference at p < {count_test.STRONG:g} is called one, and otherwise "
         "the verdict is 'too few cases to decide'")


def count_verdict(ours, n_ours, paper):
    """:class:`pchip.study.count_test.Comparison` of our count (out of ``n_ours``) with the paper's."""
    return count_test.compare(ours, n_ours, paper)


def _group_status(comparisons):
    """'explained' (none differs, one agrees at least), 'not explained', or too few to decide."""
    verdicts = [c.verdict for c in comparisons]
    if "differs" in verdicts:
        return "not explained"
    return "explained" if "agrees" in verdicts else count_test.TOO_FEW


def roots_agree(ours, paper):
    """Root selection agrees: t1, t2 (the paper's normalisation) within 0.5 points,
    t3 within 0.05 (the rounding of the paper's printed values)."""
    return (abs(ours["t1_of_t1_t2"] - paper["t1"]) <= ROOT_TOLERANCE
            and abs(ours["t2_of_t1_t2"] - paper["t2"]) <= ROOT_TOLERANCE
            and abs(ours["t3"] - paper["t3"]) <= T3_TOLERANCE)


def timing_agrees(ratio, paper=PAPER["analytic_over_newton"]):
    """The analytic / Newton time ratio agrees within 0.3 of the paper's (:func:`pchip.study.timing.ratio_agrees`)."""
    return timing.ratio_agrees(ratio, paper)


def hypothesis_verdict(h, paper=PAPER["robustness"]):
    """The status of each count group under hypothesis ``h`` ('explained', 'not explained' or too few
    to decide): (analytic, Newton, Newton with delta 1e-8, Newton stopped on the residual)."""
    n = h["samples"]

    def group(counts, method, paper_method=None):
        return _group_status([count_verdict(counts[t], n, paper[paper_method or method][t]) for t in COUNTS[method]])

    return (group(h["analytic"], "analytic"), group(h["newton"], "newton"),
            group(h["newton_delta_1e-8"], "newton_delta_1e-8"),
            group(h["newton_residual_stop"], "newton", "newton"))


def ranked_hypotheses(hyps, method, paper=PAPER["robustness"]):
    """Hypotheses from best to worst: the Poisson log-likelihood of the paper's counts of ``method``
    ("analytic", or "newton" with its delta 1e-8 count) under the rates each one measured."""
    def score(h):
        pairs = [(h[method][t], paper[method][t]) for t in COUNTS[method]]
        if method == "newton":
            pairs.append((h["newton_delta_1e-8"]["1e-9"], paper["newton_delta_1e-8"]["1e-9"]))
        return count_test.log_likelihood(pairs, h["samples"])
    return sorted(((score(h), h["hypothesis"]) for h in hyps), reverse=True)


def fig4_answer(zoom, paper=PAPER["fig4_base"]):
    """(hits, closest): the readings of Fig. 4's threshold that give the paper's base, and the nearest one."""
    hits = [r for r in zoom if r[3] is not None and abs(r[3] - paper) < 5e-4]
    closest = min((r for r in zoom if r[3] is not None and r[3] == r[3]), key=lambda r: abs(r[3] - paper))
    return hits, closest


def _triple(values, fmt="g"):
    return " / ".join(format(v, fmt) for v in values)


def _fmt(v, digits=2):
    if v is None:
        return "--"
    if isinstance(v, float):
        if v != v:
            return "nan"
        if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e6):
            return f"{v:.{digits}e}"
        return f"{v:.{digits}f}"
    return str(v)


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(c) if not isinstance(c, str) else c for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _paper_roots(d):
    r = PAPER["root_selection"][d]
    return f"{r['t1']:g} / {r['t2']:g} / ~{r['t3']:g}"


def _paper_counts(method, thresholds):
    return " / ".join(str(PAPER["robustness"][method][t]) for t in thresholds)


def _root_rows(rs, distributions=("unordered", "increasing")):
    rows, verdicts = [], []
    for d in distributions:
        ours = rs[d]
        ok = roots_agree(ours, PAPER["root_selection"][d])
        verdicts.append(ok)
        rows.append([d, _paper_roots(d),
                     f"{ours['t1_of_t1_t2']:.2f} / {ours['t2_of_t1_t2']:.2f} / {ours['t3']:.3f}",
                     f"{ours['t1']:.2f} / {ours['t2']:.2f} / {ours['t3']:.3f}",
                     _fmt(ours["poly2"], 4), _fmt(ours["none"], 4), str(ours["samples"]),
                     "reproduces" if ok else "differs"])
    return rows, all(verdicts)


_ROOT_HEADER = ["inputs", "paper t1 / t2 / t3 (%)", "ours, paper's normalisation", "ours, t1 + t2 + t3 = 100",
                "Poly2 (%)", "none (%)", "samples", "verdict"]


def _root_section(rs):
    rows, ok = _root_rows(rs)
    text = [
        "## 1. Root selection (Section III, last paragraph)",
        "",
        "Eq. (26) with random inputs; which of Poly3's roots answers, as a percentage of the cases "
        "that Poly3 solved itself (Poly2 and 'none' as percentages of all cases). Distributions "
        "(`pchip.study.sampling`): *unordered* = x0..x3 i.i.d. U(0, 1); *increasing* = partial sums of "
        "four U(0, 1) steps; t0 ~ U(0, 1). Poly3's pow, atan2, cos and sin are correctly rounded "
        "(`pchip.study.correctly_rounded`), so these numbers are the same on every machine.",
        "",
        "Normalisation: the paper's t1 and t2 add up to exactly 100 % "
        f"({_paper_roots('unordered').split(' / ~')[0].replace(' / ', ' + ')}, "
        f"{_paper_roots('increasing').split(' / ~')[0].replace(' / ', ' + ')}) while t3 is "
        "'also selected', so we read its t1 and t2 as shares of the cases answered by t1 or t2, and t3 as "
        "a share of all cases Poly3 solved. Both normalisations are shown. Verdict rule: within the rounding "
        f"of the paper's printed values, t1 and t2 (paper's normalisation) within {ROOT_TOLERANCE:g} and t3 "
        f"within {T3_TOLERANCE:g} percentage points.",
        "",
        _table(_ROOT_HEADER, rows),
        "",
        "The other natural way to draw increasing keys, sorting four uniforms (`sorted`), gives "
        f"{rs['sorted']['t1_of_t1_t2']:.2f} / {rs['sorted']['t2_of_t1_t2']:.2f} / {rs['sorted']['t3']:.3f} % "
        f"({rs['sorted']['samples']} cases), "
        + ("also within the rule" if roots_agree(rs["sorted"], PAPER["root_selection"]["increasing"]) else
           f"further from the paper's {_paper_roots('increasing')}") + "; we keep the partial sums.",
    ]
    return "\n".join(text), ok


def _count_cell(ours, n, paper):
    c = count_verdict(ours, n, paper)
    return f"{ours} (paper {paper}: {c.verdict}, p = {c.p_value:.2g})"


def _count_rows(rob, methods, distribution_rob=None):
    rows = []
    for method in methods:
        ours = rob[method]
        cells = [method]
        for th in THRESHOLDS:
            p = PAPER["robustness"].get(method, {}).get(th)
            o = ours[th]
            cells.append(f"{o}" if p is None else _count_cell(o, rob["samples"], p))
        rows.append(cells)
    return rows


def _robustness_section(rob):
    rows = _count_rows(rob, ("analytic", "newton", "newton_delta_1e-8", "newton_delta_1e-10", "fast", "accurate"))
    inc = rob["by_distribution"]["increasing"]
    rows_inc = [[m] + [str(inc[m][th]) for th in THRESHOLDS]
                for m in ("analytic", "newton", "newton_delta_1e-8", "fast", "accurate")]
    acc = rob["accurate"]
    attainable = all(acc[t] <= PAPER["robustness"]["analytic"][t]
                     or count_verdict(acc[t], rob["samples"], PAPER["robustness"]["analytic"][t]).verdict != "differs"
                     for t in ("1e-16", "1e-15", "1e-14"))
    text = [
        "## 2. Robustness (Eq. 26)",
        "",
        f"{rob['samples']} random cases ({rob['distribution']} inputs), t0 ~ U(0, 1); counts of "
        f"eps = |t - t0| above each threshold. Verdict rule: {_RULE}.",
        "",
        _table(["method"] + [f"> {t}" for t in THRESHOLDS], rows),
        "",
        "The same on *increasing* inputs:",
        "",
        _table(["method"] + [f"> {t}" for t in THRESHOLDS], rows_inc),
        "",
        "**Reading.** The `accurate` row is the exact inverse of the double y = PCHIP(t0), rounded: "
        f"even it has eps > 1e-16 in {acc['1e-16']} cases and eps > 1e-14 in {acc['1e-14']}. "
        "Those eps are the forward rounding of y, which no solver can undo (section 4 splits eps "
        "into its two parts). "
        + (f"The paper's analytic counts ({_paper_counts('analytic', ('1e-16', '1e-15', '1e-14'))} above "
           "1e-16 / 1e-15 / 1e-14) are therefore not attainable in double precision with inputs of this kind; "
           "section 3 tests what could explain them." if not attainable else
           "The exact inverse stays within the paper's analytic counts here."),
    ]
    return "\n".join(text), attainable


def _hypothesis_rows(hyps):
    rows, verdicts = [], []
    for h in hyps:
        a, n, n8, res = h["analytic"], h["newton"], h["newton_delta_1e-8"], h["newton_residual_stop"]
        ana, newt, n8_status, res_status = hypothesis_verdict(h)
        rows.append([h["hypothesis"], str(h["flat_segments"]),
                     f"{a['1e-16']} / {a['1e-15']} / {a['1e-14']}",
                     f"{n['1e-9']} / {n['1e-8']} / {n['1e-7']}",
                     str(n8["1e-9"]),
                     f"{res['1e-9']} / {res['1e-8']} / {res['1e-7']}",
                     f"analytic: {ana}; Newton: {newt} (delta 1e-8: {n8_status})"
                     + (f"; residual stop: {res_status}" if res_status == "explained" else "")])
        verdicts.append((h["hypothesis"], ana == "explained", newt == "explained", n8_status == "explained",
                         ana == count_test.TOO_FEW, newt == count_test.TOO_FEW))
    return rows, verdicts


_HYP_HEADER = ["hypothesis", "x1 == x2", "analytic", "Newton", "Newton delta 1e-8", "residual stop",
               "agrees with paper"]


def _hypothesis_intro(samples):
    return (f"Each row reruns Eq. (26) for the paper's two methods under one hypothesis ({samples} cases, "
            "same seed, unordered inputs). Columns: cases with x1 == x2 (excluded, as in the paper); analytic "
            f"counts above 1e-16 / 1e-15 / 1e-14 (paper {_paper_counts('analytic', ('1e-16', '1e-15', '1e-14'))}); "
            f"Newton (delta 1e-9) above 1e-9 / 1e-8 / 1e-7 (paper {_paper_counts('newton', ('1e-9', '1e-8', '1e-7'))}); "
            f"Newton with delta 1e-8 above 1e-9 (paper {PAPER['robustness']['newton_delta_1e-8']['1e-9']}); "
            "Newton stopped on the residual |f| < delta instead of the step. A group is 'explained' when none "
            "of its counts differs and at least one agrees, by the rule of section 2 (p-values there).")


def _tail_line(hyps):
    return ("- Where Newton's eps > 1e-9 cases live, per hypothesis (cases; of them with t0 exactly 0 or 1; "
            "of those with a flat tangent at that end, where y is a double root of the cubic and Newton "
            "converges only linearly): " + "; ".join(
                f"{h['hypothesis']}: {h['newton_tail']['cases']} / {h['newton_tail']['t0_at_end']} / "
                f"{h['newton_tail']['flat_tangent_at_t0']}" for h in hyps) + ".")


def _hypotheses_section(hyps):
    rows, verdicts = _hypothesis_rows(hyps)
    explains_newton = [v[0] for v in verdicts if v[2] and v[3]]
    explains_analytic = [v[0] for v in verdicts if v[1]]
    # (analytic, Newton): every hypothesis too few to decide
    too_few = (all(v[4] for v in verdicts), all(v[5] for v in verdicts))
    ranking = ranked_hypotheses(hyps, "newton")
    text = [
        "## 3. Why the counts differ: hypotheses and verdicts",
        "",
        _hypothesis_intro(hyps[0]["samples"]),
        " The rows in float32 and in x87 long double measure the platform (its float32 functions, its x87 "
        "unit and library) and are in [machine.md](machine.md).",
        "",
        _table(_HYP_HEADER, rows),
        "",
        "**Verdicts.**",
        "",
        "- Newton's counts (and the delta 1e-8 count) are explained by: "
        + (", ".join(explains_newton) if explains_newton else
           f"{count_test.TOO_FEW} (n = {hyps[0]['samples']})" if too_few[1] else "no hypothesis tested") + ".",
        "- The analytic counts are explained by: " + (", ".join(explains_analytic) if explains_analytic else
                                                     f"{count_test.TOO_FEW} (n = {hyps[0]['samples']})" if too_few[0]
                                                     else "no hypothesis tested (listed as unexplained below)") + ".",
        "- Ranked by the Poisson log-likelihood of the paper's Newton counts under each hypothesis' rates "
        "(higher is closer): " + "; ".join(f"{name} ({score:.1f})" for score, name in ranking) + ".",
        _tail_line(hyps),
    ]
    return "\n".join(text), explains_newton, explains_analytic, too_few


def _split_section(splits, rel):
    out = ["## 4. Beyond the paper: eps split into forward rounding and solver error", "",
           "t* is the exact inverse (mpmath, `pchip.reference`) of the double y = PCHIP(t0). "
           "|t* - t0| is the forward rounding of y, the same for every solver; |t - t*| in ulps of t* is "
           "each solver's own error, exact (not rounded to whole ulps); 'correctly rounded' = at most 0.5 ulp "
           "from t*, i.e. t is a double nearest t*.", ""]
    for d, s in splits.items():
        f = s["forward_abs"]
        out += [f"**{d} inputs, {s['samples']} cases.** Forward part |t* - t0|: median {_fmt(f['q50'])}, "
                f"99th percentile {_fmt(f['q99'])}, max {_fmt(f['max'])}.", ""]
        rows = []
        for m, r in s["methods"].items():
            u, w = r["ulps"], r["worst_1pct"]
            where = (f"{w['flat_end_tangent']:.0f} / {w['near_quadratic']:.0f} / {w['t_near_end']:.0f}"
                     if u["q99"] > 1.0 else "n/a (99 % within 1 ulp)")
            rows.append([m, _fmt(u["q50"], 1), _fmt(u["q90"], 1), _fmt(u["q99"], 1), _fmt(u["q99.9"], 1),
                         _fmt(u["max"], 1), _fmt(u["within_1_ulp"], 2), _fmt(u["correctly_rounded"], 2), where])
        p = s["population"]
        out += [_table(["method", "median ulps", "q90", "q99", "q99.9", "max", "within 1 ulp (%)", "correctly rounded (%)",
                        "worst 1%: flat end / near-quadratic / t near end (%)"], rows), "",
                f"(In the whole sample: flat end tangent {p['flat_end_tangent']:.1f} %, near-quadratic "
                f"{p['near_quadratic']:.2f} %, t* within 0.01 of an end {p['t_near_end']:.1f} %.)", ""]
    out += [f"![ulp distribution]({rel('study_ulp_histogram.png')})", "",
            f"![error against conditioning]({rel('study_error_vs_conditioning.png')})", "",
            _where_they_fail(splits),
            "The project's `accurate` method returns the correctly rounded root, proven on every call "
            "(see the README, 'Beyond the paper')."]
    return "\n".join(out)


#: A trait is over-represented in the worst 1 % when its share there is at
#: least this many times its share in the whole sample.
ENRICHMENT = 2.0

_TRAITS = (("flat_end_tangent", "a flat end tangent"), ("near_quadratic", "a near-quadratic cubic"),
           ("t_near_end", "t* within 0.01 of an end"))


def _where_they_fail(splits):
    """Which traits the paper's solvers' worst 1 % over-represents, by the rule above."""
    parts = []
    for d, s in splits.items():
        pop = s["population"]
        for m in ("analytic", "newton"):
            worst = s["methods"][m]["worst_1pct"]
            over = [f"{label} ({worst[key]:.0f} % of them, {pop[key]:.1f} % of all cases)"
                    for key, label in _TRAITS
                    if worst[key] >= ENRICHMENT * pop[key] and worst[key] > 0]
            parts.append(f"{m} on {d} inputs: " + ("; ".join(over) if over else "no trait over-represented"))
    return ("Where the paper's solvers fail: the traits their worst 1 % has at least "
            f"{ENRICHMENT:g} times as often as the whole sample -- " + ". ".join(parts) + ".")


def _timing_section(t):
    rows = [["paper's C++ listing, compiled (" + t["compiler"] + ")", _fmt(t["newton_ns_per_call"], 1),
             _fmt(t["analytic_ns_per_call"], 1), _fmt(t["analytic_over_newton"], 2),
             f"{PAPER['analytic_over_newton']:g}"]]
    js = t["jax_scalar_ns_per_call"]
    rows.append([f"JAX jit scalar loop ({t['jax_scalar_calls']} calls)", _fmt(js["newton"], 1),
                 _fmt(js["analytic"], 1), _fmt(t["jax_scalar_analytic_over_newton"], 2),
                 f"{PAPER['analytic_over_newton']:g}"])
    b_rows = []
    for name in ("newton", "analytic", "fast", "accurate"):
        b_rows.append([name, _fmt(t["numpy_batched_ns_per_call"][name], 1),
                       _fmt(t["jax_batched_ns_per_call"][name], 1), _fmt(js[name], 1)])
    ratio, paper = t["analytic_over_newton"], PAPER["analytic_over_newton"]
    verdict = ("reproduces" if timing_agrees(ratio) else
               f"does not reproduce: the compiled analytic method is {ratio:.2f}x the time of Newton here, "
               f"not {paper:g}x")
    rule = f"{paper:g} ± {TIMING_TOLERANCE:g}"

    def names(items):
        items = [f"`{c['name']}`" for c in items]
        return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]

    configurations = t.get("configurations")
    if configurations is None:
        config_text = ("The listing was not timed under other compiler configurations in this run "
                       "(its `timing.json` has no `configurations`).")
    else:
        c_rows = []
        for c in configurations:
            if "missing" in c:
                c_rows.append([c["name"], f"`{c['flags']}`", c["missing"], "--", "--", "--", "--", "--"])
                continue
            d = c["eval_max_abs_diff"]
            c_rows.append([c["name"], f"`{c['flags']}`", c["floating_point"]["unit"],
                           _fmt(c["newton_ns_per_call"], 1), _fmt(c["analytic_ns_per_call"], 1),
                           _fmt(c["analytic_over_newton"], 2),
                           "yes" if timing_agrees(c["analytic_over_newton"]) else "no",
                           f"{d['newton']:.1e} / {d['analytic']:.1e}"])
        built = [c for c in configurations if "missing" not in c]
        hits = [c for c in built if timing_agrees(c["analytic_over_newton"])]
        missing = [c for c in configurations if "missing" in c]
        if not built:
            c_verdict = f"no configuration could be built here, so none is known to give {rule}"
        elif hits:
            c_verdict = (f"{names(hits)} {'gives' if len(hits) == 1 else 'give'} the paper's {rule}; "
                         + (f"{names([c for c in built if c not in hits])} "
                            f"{'does' if len(built) - len(hits) == 1 else 'do'} not"
                            if len(hits) < len(built) else "every configuration built does"))
        else:
            c_verdict = f"none of the {len(built)} configurations built gives {rule}"
        c_verdict += (f" ({names(missing)} could not be built here: see the table)" if missing else "")
        calls = t.get("configuration_calls", t["calls"])
        config_text = "\n".join([
            f"The same listing built under other compiler configurations ({calls} calls per method each, every "
            "build also `-std=c++11`; arithmetic: the unit the listing's own double arithmetic compiles to, "
            "from its assembly; the last column is the largest absolute difference of its answers from the `-O2` "
            "build's on the timed parameter sets, Newton / analytic). The `-O2` row is a second run of the "
            "headline build, so its difference from the headline is the run-to-run noise.",
            "",
            _table(["configuration", "flags", "arithmetic", "Newton (ns/call)", "analytic (ns/call)",
                    "analytic / Newton", f"within {rule}?", "answers vs -O2 (Newton / analytic)"], c_rows),
            "",
            f"Verdict on the configurations (same rule): {c_verdict}.",
        ])
    return "\n".join([
        "## Timing",
        "",
        f"{t['calls']} calls per method cycling over {t['parameter_sets']} random parameter sets, one scalar "
        f"call at a time, on this machine ({t['cpu_count']} cores; one used). Newton with delta = 1e-9.",
        "",
        _table(["set-up", "Newton (ns/call)", "analytic (ns/call)", "analytic / Newton", "paper"], rows),
        "",
        f"Verdict (rule: ratio within {TIMING_TOLERANCE:g} of {paper:g}): {verdict}. "
        + ("Both methods run well under a microsecond, as the paper says. "
           if max(t["newton_ns_per_call"], t["analytic_ns_per_call"]) < 1000 else "")
        + ("Why the paper measured its ratio is not tested here beyond the compiler configurations below; "
           if configurations is not None else "Why the paper measured its ratio is not tested here; ")
        + "plausible causes are the relative "
        "cost of the C library's pow, atan2, cos and sin against Newton's divisions on the paper's 2014 "
        "compiler, library and CPU, and its unpublished Newton loop. The JAX scalar loop is dominated by "
        "XLA's per-operation overhead on CPU and is shown for completeness only.",
        "",
        config_text,
        "",
        f"Vectorised throughput (ns per inversion, batch of {t['batch_size']}):",
        "",
        _table(["method", "NumPy batch", "JAX jit+vmap batch", "JAX scalar loop"], b_rows),
    ])


_SOLVER_HEADER = ["solver", "median (ulps)", "99th pct (ulps)", "max (ulps)", "correctly rounded",
                  "within 1 ulp", "failures: no root or NaN / outside [0, 1]"]


def _ulps(v):
    """An error in ulps for reading: two decimals below 100, three significant digits above."""
    if v is None:
        return "--"
    return f"{v:.2f}" if v < 100 else f"{v:.3g}".replace("e+", "e")


def _solver_rows(rows):
    return [[name, _ulps(r["median_ulps"]), _ulps(r["q99_ulps"]), _ulps(r["max_ulps"]),
             f"{r['correctly_rounded_pct']:.2f} %", f"{r['within_1_ulp_pct']:.2f} %",
             f"{r['no_root_or_nan']} / {r['outside_unit_interval']} ({r['failures_pct']:.2f} %)"]
            for name, r in rows.items()]


def solver_table(rows, first_column="solver"):
    """One set's solvers-in-use rows ({solver: row}) as a Markdown table (``first_column``: the
    heading of the column of the rows' names)."""
    return _table([first_column] + _SOLVER_HEADER[1:], _solver_rows(rows))


def _floor_line(floor, rows, by_keys):
    parts = []
    for s in rows:
        split = by_keys.get(s, {}) if by_keys else {}
        normal, sub = split.get("normal keys"), split.get("subnormal keys")
        text = f"{s}: median / max {_ulps(rows[s][floor]['median_ulps'])} / {_ulps(rows[s][floor]['max_ulps'])} ulps"
        if normal is not None and sub is not None:
            text += (f" (max {_ulps(normal['max_ulps'])} over the {normal['cases']} cases with normal keys, "
                     f"{_ulps(sub['max_ulps'])} over the {sub['cases']} with a subnormal key)")
        parts.append(text)
    return ("- The floor row (the exact root of the cubic with the tangents rounded to doubles): " + "; ".join(parts) + ". This counts the rounding of the root itself; beyond it, "
            "rounding the tangents costs little where the keys are normal doubles, and much where a key is "
            "subnormal (a subnormal tangent keeps few significant bits): a solver fed those doubles cannot be "
            "correctly rounded there however exact it is, while `accurate` takes the keys.")


def _solver_findings(rows, by_keys=None):
    """Sentences read off the rows (no number in them is typed in)."""
    sets = list(rows)
    names = [n for n in rows[sets[0]] if not n.startswith("floor")]
    floor = next(n for n in rows[sets[0]] if n.startswith("floor"))
    total = sum(rows[s][names[0]]["cases"] for s in sets)
    always = [n for n in names if all(rows[s][n]["correctly_rounded_pct"] == 100.0 for s in sets)]
    within = [n for n in names if n not in always
              and all(rows[s][n]["within_1_ulp_pct"] == 100.0 for s in sets)]
    failing = [f"`{n}`: " + ", ".join(f"{rows[s][n][k]} {what} in {s}" for s in sets
                                      for k, what in (("no_root_or_nan", "no root or NaN"),
                                                      ("outside_unit_interval", "outside [0, 1]"))
                                      if rows[s][n][k])
               for n in names if any(rows[s][n]["failures_pct"] for s in sets)]
    browsers = [n for n in names if "eps 1e-7" in n]
    lines = [
        f"- Correctly rounded in all {total} cases: " + (", ".join(f"`{n}`" for n in always) if always else "no solver") + ".",
        "- Within 1 ulp in every case without being always correctly rounded: "
        + (", ".join(f"`{n}`" for n in within) if within else "no other solver") + ".",
        "- An error of `inf` ulps is one beyond the double range: t* = 0, whose spacing is 2^-1074, and t "
        f"above 2^-50; an error near 1 / 2^-53 = {2.0 ** 53:.1e} ulps is a t about 1 away from a t* near 1 "
        "(the wrong end of [0, 1]). Error statistics leave out each solver's failures.",
        "- At the browsers' default tolerance (eps 1e-7) the median error on random inputs is "
        + ", ".join(f"{_ulps(rows['random'][n]['median_ulps'])} ulps (`{n}`)" for n in browsers)
        + f": their test |x(t) - x| < eps is on the residual, which leaves t up to about eps / x'(t) from the "
        f"root: with x'(t) near 1 and t near 1, up to 1e-7 / 2^-53 = {1e-7 / 2.0 ** -53:.1e} ulps; at eps 1e-12 the classic "
        f"solver's median is {_ulps(rows['random']['WebKit/Chromium classic, eps 1e-12']['median_ulps'])} ulps.",
        "- Failures (no root, NaN, or t outside [0, 1]): " + ("; ".join(failing) if failing else "none") + ".",
        _floor_line(floor, rows, by_keys),
    ]
    return "\n".join(lines)


def _solvers_section(study, rel):
    rows = study["portable"]
    tables = [f"**{s} inputs** ({next(iter(r.values()))['cases']} cases):\n\n" + solver_table(r)
              for s, r in rows.items()]
    return "\n\n".join([
        "## 8. How the inverse solvers in use today fare",
        "The paper's problem, t with P(t) = y on a cubic segment, is solved every frame by browsers (CSS "
        "`cubic-bezier()` easing), Blender (F-curves) and SciPy. `pchip.study.solvers` runs our ports of them "
        "(`pchip.study.ported_solvers`, written from the upstream sources and each checked against "
        "hand-worked cases of its algorithm in `tests/test_ported_solvers.py`) and the paper's and this "
        f"project's solvers on {study['cases_per_set']} PCHIP segments per set (seed {study['seed']}): random "
        "keys, increasing keys, and the adversarial families (flat end tangents with y a few ulps from that "
        "end, y within ulps of a key, tiny spans far from zero, very unequal neighbour steps, decreasing, "
        "subnormal and huge keys). The reference is the exact root t* of the exact PCHIP (mpmath, 60 digits), "
        "the error |t - t*| in ulps of t*; error statistics are over each solver's non-failed cases.",
        "How each gets the segment: this project's solvers and the paper's take the keys; Blender, SciPy and "
        "numpy.roots take the Hermite segment with the exact tangents rounded to doubles (Blender through its "
        "Bezier control values); the browsers take the CSS timing function the segment is, normalised to "
        "[0, 1] (p1x = m1 / 3 d, p2x = 1 - m2 / 3 d, target (y - x1) / d, each rounded), which is the same "
        "parameter t, so their error is read against the same t*. Blender's transcendental functions and the "
        "paper's Cardano run correctly rounded (MPFR), so every row here is the same on every machine; "
        "numpy.roots and SciPy call LAPACK, whose kernels depend on the CPU: their rows, and the times per "
        "inversion, are in [machine.md](machine.md).",
        "\n\n".join(tables),
        f"![The solvers in use]({rel('study_solvers.png')})",
        "**Reading.**\n\n" + _solver_findings(rows, study.get("floor_by_keys")),
    ])


def failing_solvers(rows):
    """[(solver, "x % of set, ..."), ...]: every solver that fails (no root, NaN, t outside [0, 1])
    in some set, with its failure shares; ``rows``: {set: {solver: row}}."""
    sets = list(rows)
    names = [n for n in rows[sets[0]] if not n.startswith("floor")]
    return [(n, ", ".join(f"{rows[s][n]['failures_pct']:.2f} % of {s}" for s in sets if rows[s][n]["failures_pct"]))
            for n in names if any(rows[s][n]["failures_pct"] for s in sets)]


def _solvers_machine_section(entry):
    if entry is None:
        return "## The solvers in use\n\nNot measured in this run."
    tables = [f"**{s} inputs** ({next(iter(r.values()))['cases']} cases):\n\n" + solver_table(r)
              for s, r in entry["rows"].items()]
    failing = failing_solvers(entry["rows"])
    tables.insert(0, "Failing on this machine (no root, NaN or t outside [0, 1]): "
                  + ("; ".join(f"`{n}` ({shares})" for n, shares in failing) if failing else "none") + ".")
    t = entry["timing"]
    time_rows = [[name, _fmt(v["ns"], 1), v["how"]] for name, v in t["solvers"].items()]
    return "\n\n".join([
        "## The solvers in use: the rows that call LAPACK, and the times",
        "REPORT section 8 has the portable rows; these two call LAPACK (through numpy.roots' companion "
        "matrix and SciPy's root finder), whose kernels OpenBLAS picks by CPU.",
        "\n\n".join(tables),
        f"Time per inversion on {t['cases']} random cases (median of 3 runs): batched over NumPy arrays, or "
        "one Python call per inversion for the ports and the libraries (so those times are Python's, not "
        "the C originals').",
        _table(["solver", "ns per inversion", "how"], time_rows),
    ])


def _zoom_section(zoom):
    rows = [[tn, ends, crit, _fmt(b, 3) if b is not None else "> 12"] for tn, ends, crit, b in zoom]
    hits, closest = fig4_answer(zoom)
    base = PAPER["fig4_base"]
    answer = ("Yes: " + "; ".join(f"{a}, {b} ends, {c}" for a, b, c, _ in hits)) if hits else (
        f"No natural definition we tried gives {base:g}. The closest is {closest[3]:.3f} "
        f"({closest[0]} tangents, {closest[1]} ends, criterion '{closest[2]}').")
    return "\n".join([
        "## 6. Fig. 4: where does the base come from?",
        "",
        f"The paper says {base:g} was the largest base with three decimals for which the regular cubic Hermite "
        "through six breakpoints b^x did not cause a singularity. We computed, by bisection on b in steps "
        "of 0.001 (`pchip.study.figures.zoom_thresholds`), the largest safe base under each combination of a "
        "tangent rule, an end condition and a meaning of 'singularity':",
        "",
        _table(["tangents", "end condition", "singularity means", "largest safe base"], rows),
        "",
        f"**Answer.** {answer}" + ("" if hits else " We list it as unexplained."),
    ])


def render(data, zoom, figures_dir, results_dir):
    """REPORT.md (portable: nothing in it depends on the machine) as Markdown."""
    def rel(name):
        return os.path.relpath(os.path.join(figures_dir, name), results_dir)

    roots_text, roots_ok = _root_section(data["root_selection"])
    rob_text, attainable = _robustness_section(data["robustness"])
    hyp_text, explains_newton, explains_analytic, too_few = _hypotheses_section(data["hypotheses"])
    hits, _ = fig4_answer(zoom)
    undecided = f"{count_test.TOO_FEW} (n = {data['robustness']['samples']}; the full scale decides)"
    unexplained = []
    if not explains_analytic and not too_few[0]:
        unexplained.append("the analytic robustness counts "
                           f"({_paper_counts('analytic', ('1e-16', '1e-15', '1e-14'))} above 1e-16 / 1e-15 / 1e-14)")
    if not explains_newton and not too_few[1]:
        unexplained.append("Newton's robustness counts")
    if not hits:
        unexplained.append(f"the base {PAPER['fig4_base']:g} of Fig. 4 (section 6)")
    figs = "\n".join(f"| Fig. {k} | ![fig{k}]({rel(f'fig{k}.png')}) |" for k in range(1, 7))
    return "\n\n".join([
        "# Reproduction report: Fridenfalk (2014), Section III and Figures 1-6",
        f"Generated by `python -m pchip reproduce` ({data['scale']} scale, seed {data['seed']}). "
        "Every number below comes from `results/section3.json` of that run and is the same on every machine "
        "(the paper's transcendental functions correctly rounded, inputs fixed by the seed); the verdict "
        "rules are stated in each section. The rows that measure a machine (its own libm and SIMD, x87, "
        "float32) and the timing are in [machine.md](machine.md).",
        "## Summary\n\n" + "\n".join([
            f"- Root selection: {'reproduces' if roots_ok else 'differs'} (section 1).",
            "- Robustness, Newton: " + ("explained by " + ", ".join(explains_newton) if explains_newton
                                         else undecided if too_few[1] else "not reproduced") + " (sections 2-3).",
            "- Robustness, analytic: " + ("explained by " + ", ".join(explains_analytic) if explains_analytic
                                           else undecided if too_few[0] else
                                           "not reproduced" + ("; not attainable in double precision "
                                                               "with inputs of this kind"
                                                               if not attainable else "")) + " (sections 2-3).",
            "- Timing ratio: measured per machine ([machine.md](machine.md)).",
            "- The solvers in use (section 8): correctly rounded in every case: "
            + (", ".join(n for n in data["solvers_in_use"]["portable"]["random"]
                         if not n.startswith("floor") and all(
                             r[n]["correctly_rounded_pct"] == 100.0 for r in data["solvers_in_use"]["portable"].values()))
               or "none") + "; returning no root or a root outside [0, 1]: "
            + ("; ".join(f"{n} ({shares} cases)" for n, shares in failing_solvers(data["solvers_in_use"]["portable"]))
               or "none") + "; the LAPACK rows (machine rows) in [machine.md](machine.md)."
            if "solvers_in_use" in data else "- The solvers in use: not measured in this run.",
            "- Figures 1-6: reconstructed from the captions; each caption's claim is tested on the plotted data "
            "(`tests/test_figures.py`).",
            "- Unexplained: " + ("; ".join(unexplained) if unexplained else "nothing") + ".",
        ]),
        roots_text,
        rob_text,
        hyp_text,
        _split_section(data["error_split"], rel),
        "## 5. Timing\n\nTimes are a property of the machine that runs them: the compiled listing's "
        "and JAX's timings, with the verdict on the paper's ratio, are in [machine.md](machine.md), and so is "
        "the listing timed under other compiler configurations (-O0 to -O3, -ffast-math, 32-bit x87 and "
        "SSE2 builds) with the verdict on which of them, if any, gives the paper's 2.0 +- 0.3.",
        _zoom_section(zoom),
        "## 7. The figures\n\n| | |\n|---|---|\n" + figs,
        _solvers_section(data["solvers_in_use"], rel) if "solvers_in_use" in data else
        "## 8. How the inverse solvers in use today fare\n\nNot measured in this run.",
    ]) + "\n"


def _platform_table(p):
    rows = [[k, "--" if v is None else str(v)] for k, v in p.items()]
    return _table(["", "this machine"], rows)


def render_machine(machine, times, portable):
    """machine.md: this machine's rows beside the portable ones, and its timing."""
    pl = machine["platform_libm"]
    rows, _ = _root_rows(pl["root_selection"])
    cr_rows, _ = _root_rows(portable["root_selection"])
    diff = []
    for d in ("unordered", "increasing"):
        a, b = pl["root_selection"][d]["counts"], portable["root_selection"][d]["counts"]
        moved = sum(abs(a[k] - b[k]) for k in a) // 2
        ra, rb = pl["robustness"][d]["analytic"], portable["robustness"]["by_distribution"][d]["analytic"]
        diff.append([d, str(moved), _triple([ra[t] for t in ("1e-16", "1e-15", "1e-14")]),
                     _triple([rb[t] for t in ("1e-16", "1e-15", "1e-14")])])
    hyp_rows, verdicts = _hypothesis_rows(machine["hypotheses"])
    explains = [v[0] for v in verdicts if v[1] or (v[2] and v[3])]
    return "\n\n".join([
        "# This machine's numbers",
        f"Generated by `python -m pchip reproduce` ({machine['scale']} scale, seed {machine['seed']}) from "
        "`results/machine.json` and `results/timing.json`. These rows measure the platform, so they differ "
        "from machine to machine; the portable numbers are in [REPORT.md](REPORT.md).",
        "## The platform\n\n" + _platform_table(machine["platform"]),
        "## The analytic method with this machine's libm and SIMD\n\n"
        "The portable report evaluates Poly3's pow, atan2, cos and sin correctly rounded. NumPy's own "
        "functions, chosen by the CPU at run time (`numpy_simd` above), differ from the correctly rounded "
        "ones in the last bit for some arguments, and the analytic method turns those bits into different "
        "errors" + (" (the shares of its root branches do not move)" if all(r[1] == "0" for r in diff) else
                    " and different root branches") + ":\n\n"
        + _table(_ROOT_HEADER, rows) + "\n\n"
        + _table(["inputs", "net change of the branch counts", "analytic > 1e-16 / 1e-15 / 1e-14 (this libm)",
                  "correctly rounded (REPORT)"], diff),
        "## Hypotheses that measure the platform\n\n" + _hypothesis_intro(machine["hypotheses"][0]["samples"])
        + "\n\n" + _table(_HYP_HEADER, hyp_rows) + "\n\n"
        + "- Explained by these rows: " + (", ".join(explains) if explains else "nothing") + ".\n"
        + _tail_line(machine["hypotheses"]) + "\n"
        "- x87 long double results depend on the CPU and its C library, not just on the code and the seed: "
        "NumPy's long double pow, atan2, cos and sin run on the C library's x87 routines, and float32 on "
        "NumPy's own float32 code, both chosen per platform.",
        _timing_section(times),
        _solvers_machine_section(times.get("solvers_in_use")),
    ]) + "\n"


def _pct_pair(u):
    """'W % (C %)': within 1 ulp and correctly rounded, from an ulp summary."""
    return f"{u['within_1_ulp']:.1f} % ({u['correctly_rounded']:.1f} %)"


def readme_summary(data):
    """The short results list for the README (between its results markers), portable numbers only."""
    rs, rob = data["root_selection"], data["robustness"]
    hyps = {h["hypothesis"]: h for h in data["hypotheses"]}
    q = hyps.get("15-bit rand()/(RAND_MAX+1) inputs")
    split = data["error_split"]["unordered"]["methods"]
    roots_ok = all(roots_agree(rs[d], PAPER["root_selection"][d]) for d in ("unordered", "increasing"))
    n = rob["samples"]
    newton_status = _group_status([count_verdict(rob["newton"][t], n, PAPER["robustness"]["newton"][t])
                                   for t in COUNTS["newton"]])
    analytic_status = _group_status([count_verdict(rob["analytic"][t], n, PAPER["robustness"]["analytic"][t])
                                     for t in COUNTS["analytic"]])
    verdicts = {h["hypothesis"]: hypothesis_verdict(h) for h in data["hypotheses"]}
    explains_analytic = [name for name, v in verdicts.items() if v[0] == "explained"]
    explains_newton = [name for name, v in verdicts.items() if v[1] == "explained" and v[2] == "explained"]
    best = ranked_hypotheses(data["hypotheses"], "newton")[0][1]
    hits, closest = fig4_answer(data["fig4_base"])
    tail = q["newton_tail"] if q else None
    lines = [
        f"* **Root selection {'reproduces' if roots_ok else 'differs'}** ({rs['unordered']['samples']} cases each): "
        f"t1 / t2 / t3 = {rs['unordered']['t1_of_t1_t2']:.2f} / {rs['unordered']['t2_of_t1_t2']:.2f} / "
        f"{rs['unordered']['t3']:.3f} % on unordered inputs (paper {_paper_roots('unordered')}) and "
        f"{rs['increasing']['t1_of_t1_t2']:.2f} / {rs['increasing']['t2_of_t1_t2']:.2f} / {rs['increasing']['t3']:.3f} % "
        f"on increasing inputs (paper {_paper_roots('increasing')}).",
        "* **Newton's robustness counts: "
        + {"explained": "they agree with NumPy's uniforms", "not explained": "they differ with NumPy's uniforms"}.get(
            newton_status, f"{count_test.TOO_FEW} (n = {n})")
        + ("" if newton_status == "explained" or not explains_newton else
           f"; {_and(f'`{h}`' for h in explains_newton)} {'explains' if len(explains_newton) == 1 else 'explain'} "
           "them") + f"** ({n} cases; exact test of two Poisson counts, REPORT section 2): "
        f"with NumPy's uniforms, {rob['newton']['1e-9']} / {rob['newton']['1e-8']} / {rob['newton']['1e-7']} "
        f"cases above 1e-9 / 1e-8 / 1e-7 (paper {_paper_counts('newton', ('1e-9', '1e-8', '1e-7'))})."
        + (f" With 15-bit `rand()/(RAND_MAX+1)` inputs: {q['newton']['1e-9']} / {q['newton']['1e-8']} / "
           f"{q['newton']['1e-7']}, and {q['newton_delta_1e-8']['1e-9']} with delta = 1e-8 "
           f"(paper {PAPER['robustness']['newton_delta_1e-8']['1e-9']}). "
           + (f"All {tail['cases']} of those cases have" if tail["flat_tangent_at_t0"] == tail["cases"] else
              f"{tail['flat_tangent_at_t0']} of those {tail['cases']} cases have")
           + " t0 exactly at an end (inputs on a 1/32768 grid) with a flat tangent there: a double root, where "
           "Newton converges only linearly." if q else "")
        + f" Of the hypotheses tested, the closest to the paper's counts (Poisson likelihood) is `{best}`.",
        "* **The analytic method's counts "
        + {"explained": "agree", "not explained": "do not reproduce"}.get(analytic_status,
                                                                          f"-- {count_test.TOO_FEW} (n = {n})")
        + "**: "
        f"{rob['analytic']['1e-16']} / {rob['analytic']['1e-15']} / {rob['analytic']['1e-14']} cases above "
        f"1e-16 / 1e-15 / 1e-14 with a correctly rounded libm "
        f"(paper {_paper_counts('analytic', ('1e-16', '1e-15', '1e-14'))}). Even the exact inverse of the rounded y "
        f"exceeds 1e-16 in {rob['accurate']['1e-16']} cases"
        + (", so the paper's counts are not attainable in double precision" if rob['accurate']['1e-16'] >
           PAPER["robustness"]["analytic"]["1e-16"] else "")
        + ("; " + _and(f"`{h}`" for h in explains_analytic)
           + (" explains them." if len(explains_analytic) == 1 else " explain them.") if explains_analytic else
           "; no float64 hypothesis tested explains them (the x87 and float32 rows are in results/machine.md)."),
        f"* **Accuracy, beyond the paper** ({data['error_split']['unordered']['samples']} cases against mpmath): "
        "within 1 ulp of the exact inverse (% correctly rounded, i.e. within 0.5 ulp, in brackets) in "
        f"{_pct_pair(split['analytic']['ulps'])} of cases for the analytic method (worst "
        f"{split['analytic']['ulps']['max']:.3g} ulps), {_pct_pair(split['newton']['ulps'])} for Newton "
        f"(worst {split['newton']['ulps']['max']:.3g}), {_pct_pair(split['fast']['ulps'])} for this "
        f"project's `fast` (worst {split['fast']['ulps']['max']:.3g}) and "
        f"{_pct_pair(split['accurate']['ulps'])} for `accurate` (worst {split['accurate']['ulps']['max']:.3g}).",
        (f"* **Fig. 4's base {PAPER['fig4_base']:g}** is "
         + (f"explained by {len(hits)} of {len(data['fig4_base'])} readings" if hits else
            f"not explained by any of {len(data['fig4_base'])} natural readings (closest {closest[3]:.3f})")
         + " (report, section 6)."),
        "* **Timing** is a property of the machine: the verdict on the paper's ratio, for the machine that "
        "made these results, is in `results/machine.md`.",
    ]
    if "solvers_in_use" in data:
        lines.append(_solvers_readme_line(data["solvers_in_use"]))
    return "\n".join(lines)


def _and(items):
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _solvers_readme_line(study):
    rows = study["portable"]
    sets = list(rows)
    names = [n for n in rows[sets[0]] if not n.startswith("floor")]
    exact = [n for n in names if all(rows[s][n]["correctly_rounded_pct"] == 100.0 for s in sets)]
    failing = failing_solvers(rows)
    browser = rows["random"]["Chromium gfx::CubicBezier, eps 1e-7"]
    return (f"* **The solvers in use** ({study['cases_per_set']} cases in each of {len(sets)} sets, report section 8): "
            "correctly rounded in every case: " + (", ".join(f"`{n}`" for n in exact) or "none") + "; Chromium's "
            f"`gfx::CubicBezier` at its default tolerance has a median error of {_ulps(browser['median_ulps'])} "
            "ulps on random inputs. Returning no root or a root outside [0, 1]: "
            + ("; ".join(f"`{n}` ({shares} cases)" for n, shares in failing) if failing else "no solver")
            + ". The two rows that call LAPACK (`numpy.roots`, SciPy's `CubicHermiteSpline.solve`) depend on the "
            "machine: their failures are listed in `results/machine.md` (solvers in use).")


def replace_block(text, name, body, source="the text"):
    """Replace the text between <!-- name:start --> and <!-- name:end --> markers;
    ValueError naming ``source`` when they are missing."""
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    if start not in text or end not in text or text.index(start) > text.index(end):
        raise ValueError(f"{source} has no generated block: add the lines {start} and {end}")
    a, b = text.index(start) + len(start), text.index(end)
    return text[:a] + "\n" + body.strip("\n") + "\n" + text[b:]
