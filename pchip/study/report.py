"""results/REPORT.md, results/machine.md and README's summary: the paper's Section III beside ours.

Prose only: every number comes from the stored artefacts of one ``reproduce``
run (:func:`pchip.study.artefacts.load_all`), every paper value from
:data:`pchip.study.experiments.PAPER`, and every verdict from
:mod:`pchip.study.verdicts` (computed once by the caller and passed in),
whose rules the report states.
"""
from __future__ import annotations

import os

from . import count_test
from .experiments import PAPER, THRESHOLDS
from .verdicts import COUNT_RULE, ENRICHMENT, ROOT_TOLERANCE, T3_TOLERANCE, TIMING_TOLERANCE, TRAITS

__all__ = ["render", "render_machine", "readme_summary", "replace_block", "solver_table"]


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


def _root_rows(rs, agree, distributions=("unordered", "increasing")):
    rows = []
    for d in distributions:
        ours = rs[d]
        ok = agree[d]
        rows.append([d, _paper_roots(d),
                     f"{ours['t1_of_t1_t2']:.2f} / {ours['t2_of_t1_t2']:.2f} / {ours['t3']:.3f}",
                     f"{ours['t1']:.2f} / {ours['t2']:.2f} / {ours['t3']:.3f}",
                     _fmt(ours["poly2"], 4), _fmt(ours["none"], 4), str(ours["samples"]),
                     "reproduces" if ok else "differs"])
    return rows


_ROOT_HEADER = ["inputs", "paper t1 / t2 / t3 (%)", "ours, paper's normalisation", "ours, t1 + t2 + t3 = 100",
                "Poly2 (%)", "none (%)", "samples", "verdict"]


def _root_section(rs, agree):
    rows = _root_rows(rs, agree)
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
        + ("also within the rule" if agree["sorted"] else
           f"further from the paper's {_paper_roots('increasing')}") + "; we keep the partial sums.",
    ]
    return "\n".join(text)


def _count_rows(rob, methods, counts):
    rows = []
    for method in methods:
        cells = [method]
        for th in THRESHOLDS:
            c = counts.get(method, {}).get(th)
            o = rob[method][th]
            cells.append(f"{o}" if c is None else
                         f"{o} (paper {PAPER['robustness'][method][th]}: {c['verdict']}, p = {c['p_value']:.2g})")
        rows.append(cells)
    return rows


def _robustness_section(rob, verdict):
    rows = _count_rows(rob, ("analytic", "newton", "newton_delta_1e-8", "newton_delta_1e-10", "fast", "accurate"),
                       verdict["counts"])
    inc = rob["by_distribution"]["increasing"]
    rows_inc = [[m] + [str(inc[m][th]) for th in THRESHOLDS]
                for m in ("analytic", "newton", "newton_delta_1e-8", "fast", "accurate")]
    acc = rob["accurate"]
    attainable = verdict["analytic_attainable"]
    text = [
        "## 2. Robustness (Eq. 26)",
        "",
        f"{rob['samples']} random cases ({rob['distribution']} inputs), t0 ~ U(0, 1); counts of "
        f"eps = |t - t0| above each threshold. Verdict rule: {COUNT_RULE}.",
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
    return "\n".join(text)


def _hypothesis_rows(hyps, statuses):
    rows = []
    for h in hyps:
        a, n, n8, res = h["analytic"], h["newton"], h["newton_delta_1e-8"], h["newton_residual_stop"]
        ana, newt, n8_status, res_status = statuses[h["hypothesis"]]
        rows.append([h["hypothesis"], str(h["flat_segments"]),
                     f"{a['1e-16']} / {a['1e-15']} / {a['1e-14']}",
                     f"{n['1e-9']} / {n['1e-8']} / {n['1e-7']}",
                     str(n8["1e-9"]),
                     f"{res['1e-9']} / {res['1e-8']} / {res['1e-7']}",
                     f"analytic: {ana}; Newton: {newt} (delta 1e-8: {n8_status})"
                     + (f"; residual stop: {res_status}" if res_status == "explained" else "")])
    return rows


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


def _hypotheses_section(hyps, verdict):
    rows = _hypothesis_rows(hyps, verdict["rows"])
    explains_newton, explains_analytic = verdict["explains_newton"], verdict["explains_analytic"]
    too_few = (verdict["too_few_analytic"], verdict["too_few_newton"])
    ranking = verdict["ranking_newton"]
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
        "- Newton's counts (and the delta 1e-8 count) " + _explained(explains_newton, too_few[1], hyps[0]["samples"],
                                                                     "no hypothesis tested") + ".",
        "- The analytic counts " + _explained(explains_analytic, too_few[0], hyps[0]["samples"],
                                              "no hypothesis tested (listed as unexplained below)") + ".",
        "- Ranked by the Poisson log-likelihood of the paper's Newton counts under each hypothesis' rates "
        "(higher is closer): " + "; ".join(f"{name} ({score:.1f})" for score, name in ranking) + ".",
        _tail_line(hyps),
    ]
    return "\n".join(text)


def _explained(explaining, too_few, samples, otherwise):
    """The verdict line's words: which hypotheses explain the counts, or that none could be told apart."""
    if explaining:
        return "are explained by: " + ", ".join(explaining)
    if too_few:
        return f"are not decided ({count_test.TOO_FEW}, n = {samples})"
    return "are explained by: " + otherwise


def _split_section(splits, over, beyond, rel):
    out = ["## 4. Beyond the paper: eps split into forward rounding and solver error", "",
           "t* is the exact inverse (mpmath, `pchip.study.ground_truth`) of the double y = PCHIP(t0). "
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
                     if beyond[d][m] else "none shown: its worst 1 % is within 1 ulp")
            rows.append([m, _fmt(u["q50"], 1), _fmt(u["q90"], 1), _fmt(u["q99"], 1), _fmt(u["q99.9"], 1),
                         _fmt(u["max"], 1), _fmt(u["within_1_ulp"], 2), _fmt(u["correctly_rounded"], 2), where])
        p = s["population"]
        out += [_table(["method", "median ulps", "q90", "q99", "q99.9", "max", "within 1 ulp (%)", "correctly rounded (%)",
                        "worst 1%: flat end / near-quadratic / t near end (%)"], rows), "",
                f"(In the whole sample: flat end tangent {p['flat_end_tangent']:.1f} %, near-quadratic "
                f"{p['near_quadratic']:.2f} %, t* within 0.01 of an end {p['t_near_end']:.1f} %.)", ""]
    out += [f"![ulp distribution]({rel('study_ulp_histogram.png')})", "",
            f"![error against conditioning]({rel('study_error_vs_conditioning.png')})", "",
            _where_they_fail(splits, over),
            "The project's `accurate` method returns the correctly rounded root, proven on every call "
            "(docs/solver.md)."]
    return "\n".join(out)


def _where_they_fail(splits, over):
    """Which traits the paper's solvers' worst 1 % over-represents (the verdicts' rule)."""
    labels = dict(TRAITS)
    parts = []
    for d, s in splits.items():
        pop = s["population"]
        for m in ("analytic", "newton"):
            worst = s["methods"][m]["worst_1pct"]
            traits = [f"{labels[key]} ({worst[key]:.0f} % of them, {pop[key]:.1f} % of all cases)" for key in over[d][m]]
            parts.append(f"{m} on {d} inputs: " + ("; ".join(traits) if traits else "no trait over-represented"))
    return ("Where the paper's solvers fail: the traits their worst 1 % has at least "
            f"{ENRICHMENT:g} times as often as the whole sample -- " + ". ".join(parts) + ".")


def _timing_section(t, verdict):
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
    agrees = verdict["configurations"] or {}
    under_a_microsecond = verdict["under_a_microsecond"]
    verdict = ("reproduces" if verdict["agrees"] else
               f"does not reproduce: the compiled analytic method is {ratio:.2f}x the time of Newton here, "
               f"not {paper:g}x")
    rule = f"{paper:g} ± {TIMING_TOLERANCE:g}"

    def names(items):
        return _and(f"`{c['name']}`" for c in items)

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
                           "yes" if agrees[c["name"]] else "no",
                           f"{d['newton']:.1e} / {d['analytic']:.1e}"])
        built = [c for c in configurations if "missing" not in c]
        hits = [c for c in built if agrees[c["name"]]]
        missing = [c for c in configurations if "missing" in c]
        if not built:
            c_verdict = f"no configuration could be built here, so none is known to give {rule}"
        elif hits:
            others = [c for c in built if c not in hits]
            c_verdict = (f"{names(hits)} {_verb(hits, 'gives', 'give')} the paper's {rule}; "
                         + (f"{names(others)} {_verb(others, 'does', 'do')} not" if others
                            else "every configuration built does"))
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
           if under_a_microsecond else "")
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


def _solver_findings(rows, verdict, by_keys=None):
    """Sentences read off the rows and their verdicts (no number in them is typed in)."""
    sets = list(rows)
    names = [n for n in rows[sets[0]] if not n.startswith("floor")]
    floor = next(n for n in rows[sets[0]] if n.startswith("floor"))
    total = sum(rows[s][names[0]]["cases"] for s in sets)
    always, within = verdict["correctly_rounded_always"], verdict["within_1_ulp_always"]
    failing = [f"`{n}`: " + ", ".join(f"{rows[s][n][k]} {what} in {s}" for s in sets
                                      for k, what in (("no_root_or_nan", "no root or NaN"),
                                                      ("outside_unit_interval", "outside [0, 1]"))
                                      if rows[s][n][k])
               for n, _ in verdict["failing"]]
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


def _solvers_section(study, verdict, rel):
    rows = study["portable"]
    tables = [f"**{s} inputs** ({next(iter(r.values()))['cases']} cases):\n\n" + solver_table(r)
              for s, r in rows.items()]
    return "\n\n".join([
        "## 8. How the inverse solvers in use today fare",
        "The paper's problem, t with P(t) = y on a cubic segment, is solved every frame by browsers (CSS "
        "`cubic-bezier()` easing), Blender (F-curves) and SciPy. `pchip.study.solvers` runs our ports of them "
        "(`pchip.study.ports`, written from the upstream sources and each checked against "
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
        "**Reading.**\n\n" + _solver_findings(rows, verdict, study.get("floor_by_keys")),
    ])


def _float32_solvers_section(f32, verdict):
    """Section 8's float32 rows (results/float32_solvers.json) and their ``verdict``
    (:func:`pchip.study.verdicts.float32_solvers`)."""
    header = ["solver", "median ulps", "max ulps", "correctly rounded", "within 1 ulp", "failures"]

    def cell(v, pct=False):
        return "--" if v is None else (f"{v:.2f} %" if pct else f"{v:g}")
    tables = []
    for name, rows in f32["rows"].items():
        body = [[s, cell(r["median_ulps"]), cell(r["max_ulps"]), cell(r["correctly_rounded_pct"], True),
                 cell(r["within_1_ulp_pct"], True), cell(r["failures_pct"], True)] for s, r in rows.items()]
        v = verdict[name]
        tables.append(f"**{name} inputs, rounded to float32** ({f32['cases_per_set'][name]} cases):\n\n"
                      + _table(header, body) + "\n\nVerdict (the rule of section 8): correctly rounded in every case: "
                      + (", ".join(f"`{n}`" for n in v["correctly_rounded_always"]) or "no solver")
                      + "; within 1 ulp in every case without being always correctly rounded: "
                      + (", ".join(f"`{n}`" for n in v["within_1_ulp_always"]) or "no other solver")
                      + "; returning no root or a root outside [0, 1]: "
                      + ("; ".join(f"`{n}` ({shares})" for n, shares in v["failing"]) or "no solver") + ".")
    return "\n\n".join([
        "### 8b. The solvers in float32",
        "The same cases rounded to float32 (the keys and y; cases whose x1 and x2 round to one float32 "
        "dropped), against the float32 nearest the exact root of those float32 inputs (`pchip.exact_roots` "
        "on the float32 grid), errors in float32 ulps. Blender's F-curves solve in float (`solve_cubic`, "
        "as ported: every operation a binary32 one); this project's float32 `accurate` (NumPy, and JAX in "
        "its float32 kernel) and NumPy's float32 `fast`. The browsers' solvers compute in double: there is "
        "no float32 row for them. JAX's float32 `fast` is not a row: XLA's multiply-adds make its last bit "
        "depend on the CPU (it is within 2 float32 ulps, `tests/test_jax32.py`).",
        "\n\n".join(tables),
    ])


def _solvers_machine_section(entry, verdict):
    tables = [f"**{s} inputs** ({next(iter(r.values()))['cases']} cases):\n\n" + solver_table(r)
              for s, r in entry["rows"].items()]
    failing = verdict["failing"]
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


def _zoom_section(zoom, verdict):
    rows = [[tn, ends, crit, _fmt(b, 3) if b is not None else "> 12"] for tn, ends, crit, b in zoom]
    hits, closest = verdict["hits"], verdict["closest"]
    base = PAPER["fig4_base"]
    answer = ("Yes: " + "; ".join(f"{a}, {b} ends, {c}" for a, b, c, _ in hits)) if hits else (
        f"No natural definition we tried gives {base:g}. The closest is {closest[3]:.3f} "
        f"({closest[0]} tangents, {closest[1]} ends, criterion '{closest[2]}').")
    return "\n".join([
        "## 6. Fig. 4: where does the base come from?",
        "",
        f"The paper says {base:g} was the largest base with three decimals for which the regular cubic Hermite "
        "through six breakpoints b^x did not cause a singularity. We computed, by bisection on b in steps "
        "of 0.001 (`pchip.study.fig4_readings`), the largest safe base under each combination of a "
        "tangent rule, an end condition and a meaning of 'singularity':",
        "",
        _table(["tangents", "end condition", "singularity means", "largest safe base"], rows),
        "",
        f"**Answer.** {answer}" + ("" if hits else " We list it as unexplained."),
    ])


#: The report's words for each unexplained finding of :func:`pchip.study.verdicts.portable`.
_UNEXPLAINED = {
    "analytic robustness counts": "the analytic robustness counts "
                                  f"({_paper_counts('analytic', ('1e-16', '1e-15', '1e-14'))} above 1e-16 / 1e-15 / 1e-14)",
    "Newton robustness counts": "Newton's robustness counts",
    "Fig. 4 base": f"the base {PAPER['fig4_base']:g} of Fig. 4 (section 6)",
}


def render(results, verdict, figures_dir, results_dir):
    """REPORT.md (portable: nothing in it depends on the machine) as Markdown, from the stored
    ``results`` and their portable ``verdict`` (:func:`pchip.study.verdicts.portable`)."""
    def rel(name):
        return os.path.relpath(os.path.join(figures_dir, name), results_dir)

    hyps = verdict["hypotheses"]
    explains_newton, explains_analytic = hyps["explains_newton"], hyps["explains_analytic"]
    too_few = (hyps["too_few_analytic"], hyps["too_few_newton"])
    attainable = verdict["robustness"]["analytic_attainable"]
    solvers = verdict["solvers_in_use"]
    undecided = f"{count_test.TOO_FEW} (n = {results['robustness']['samples']}; the full scale decides)"
    unexplained = [_UNEXPLAINED[u] for u in verdict["unexplained"]]
    figs = "\n".join(f"| Fig. {k} | ![fig{k}]({rel(f'fig{k}.png')}) |" for k in range(1, 7))
    return "\n\n".join([
        "# Reproduction report: Fridenfalk (2014), Section III and Figures 1-6",
        f"Generated by `python -m pchip reproduce` ({results['scale']} scale, seed {results['seed']}). "
        "Every number below comes from that run's portable results, one JSON file per artefact in `results/` "
        "(`root_selection`, `robustness`, `hypotheses`, `error_split`, `fig4_base`, `solvers_in_use`, "
        "`float32_solvers`, and the exhaustive check's `exhaustive.json`), and is "
        "the same on every machine (the paper's transcendental functions correctly rounded, inputs fixed by the "
        "seed); the verdict rules are stated in each section. The rows that measure a machine (its own libm and "
        "SIMD, x87, float32) and the timing are in [machine.md](machine.md).",
        "## Summary\n\n" + "\n".join([
            f"- Root selection: {'reproduces' if verdict['root_selection']['reproduces'] else 'differs'} (section 1).",
            "- Robustness, Newton: " + ("explained by " + ", ".join(explains_newton) if explains_newton
                                         else undecided if too_few[1] else "not reproduced") + " (sections 2-3).",
            "- Robustness, analytic: " + ("explained by " + ", ".join(explains_analytic) if explains_analytic
                                           else undecided if too_few[0] else
                                           "not reproduced" + ("; not attainable in double precision "
                                                               "with inputs of this kind"
                                                               if not attainable else "")) + " (sections 2-3).",
            "- Timing ratio: measured per machine ([machine.md](machine.md)).",
            "- The solvers in use (section 8): correctly rounded in every case: "
            + (", ".join(solvers["correctly_rounded_always"]) or "none") + "; returning no root or a root outside "
            "[0, 1]: " + ("; ".join(f"{n} ({shares} cases)" for n, shares in solvers["failing"]) or "none")
            + "; the LAPACK rows (machine rows) in [machine.md](machine.md).",
            "- Figures 1-6: reconstructed from the captions; each caption's claim is tested on the plotted data "
            "(`tests/test_figures.py`).",
            "- Unexplained: " + ("; ".join(unexplained) if unexplained else "nothing") + ".",
        ]),
        _root_section(results["root_selection"], verdict["root_selection"]),
        _robustness_section(results["robustness"], verdict["robustness"]),
        _hypotheses_section(results["hypotheses"], hyps),
        _split_section(results["error_split"], verdict["error_split"], verdict["error_split_beyond_1_ulp"], rel),
        "## 5. Timing\n\nTimes are a property of the machine that runs them: the compiled listing's "
        "and JAX's timings, with the verdict on the paper's ratio, are in [machine.md](machine.md), and so is "
        "the listing timed under other compiler configurations (-O0 to -O3, -ffast-math, 32-bit x87 and "
        "SSE2 builds) with the verdict on which of them, if any, gives the paper's 2.0 +- 0.3.",
        _zoom_section(results["fig4_base"], verdict["fig4_base"]),
        "## 7. The figures\n\n| | |\n|---|---|\n" + figs,
        _solvers_section(results["solvers_in_use"], solvers, rel),
        _float32_solvers_section(results["float32_solvers"], verdict["float32_solvers"]),
        _exhaustive_section(results.get("exhaustive"), verdict["exhaustive"]),
    ]) + "\n"


#: The exhaustive check's runs: (workload, backend) -> what answers, for the report's rows.
_EXHAUSTIVE_CALLS = {
    ("segments", "numpy"): "`pchip.inverse` (NumPy)",
    ("segments", "jax"): "`pchip.jax.inverse` (JAX float32 kernel)",
    ("ease", "numpy"): "`CubicBezier.parameter` (NumPy)",
    ("ease", "jax"): "`pchip.jax.bezier_parameter` (JAX float32 kernel)",
}


def _covered(r):
    """What a run of the exhaustive check covered, in words."""
    if r["workload"] == "segments":
        limit = r["values_per_segment_limit"]
        return (("every float32 y strictly between x1 and x2" if limit is None else f"the first {limit:,} y from x1")
                + f" of {r['segments']} segments")
    limit = r["values_per_binade_limit"]
    return (f"every float32 x from {r['x_range'][0]:g} to {r['x_range'][1]:g}" if limit is None else
            f"the first {limit:,} x of each of {r['binades']} ranges (+0 and the subnormals, then each binade)") \
        + f" of `ease`, {r['curve']}"


def _run_verdict(v):
    return (("correctly rounded on every value" if v["every_value"] else "correctly rounded on the values checked")
            if v["correctly_rounded"] else "**not correctly rounded**")


def _dash(v, fmt="{:,}"):
    return "--" if v is None else fmt.format(v)


def _exhaustive_section(ex, verdict):
    """Section 9: the float32 inverses and their exhaustive check (results/exhaustive.json, where present)."""
    head = "## 9. float32: the correctly rounded inverse, checked on every float32 value"
    if ex is None:
        return (head + "\n\nThe exhaustive check's result is not in this folder: `make exhaustive` writes "
                "`results/exhaustive.json` (its time: README, \"How long\"); `reproduce` does not run it.")
    runs = ex["runs"]
    intro = ("`pchip.inverse` keeps float32 inputs float32: `accurate` returns the float32 nearest the exact root "
             "of the float32 keys (the same exact PCHIP, tangents computed exactly from the keys), and `pchip.jax` "
             "returns the same bits in JAX's default mode with no float64 operation in its kernel; "
             "`CubicBezier.parameter` and `pchip.jax.bezier_parameter` do the same for a CSS timing function. "
             "`python -m pchip exhaustive` runs a workload through a backend and checks each answer against an "
             "exact decision: the sign of the exact residual at the two float32 midpoints around it, read by a "
             "double-precision filter with a rigorous bound and, where it cannot decide, by `fractions`. The "
             "workloads: `segments`, every float32 y of committed float32 PCHIP segments "
             "(`pchip/study/data/exhaustive_segments.json`), `accurate` and `fast`; `ease`, every float32 x in "
             "[0, 1] of CSS's `ease` (`pchip/study/exhaustive_bezier.py`), which has no `fast`. The backends: "
             "NumPy's float32 path (the float64 root rounded, with a tie fix) and JAX's float32 kernel in JAX's "
             "default mode, the code GPUs and TPUs run.")
    missing = verdict["missing"]
    run_rows = [[_EXHAUSTIVE_CALLS[(r["workload"], r["backend"])], _covered(r), f"{r['values']:,}",
                 str(r["not_correctly_rounded"]), _dash(r["fast_max_ulps"]), _run_verdict(verdict["runs"][n])]
                for n, r in runs.items()]
    run_rows += [[_EXHAUSTIVE_CALLS[tuple(n.split("-"))], "not in this exhaustive.json: `python -m pchip exhaustive "
                  f"--workload {n.split('-')[0]} --backend {n.split('-')[1]}` runs it", "--", "--", "--", "--"]
                 for n in missing]
    parts = [head, intro, _table(["answers", "inputs", "values checked", "`accurate` not the nearest float32",
                                  "`fast`: largest distance (float32 ulps)", "verdict"], run_rows)]
    failures = [(n, bad) for n, r in runs.items() for bad in r["first_failures"]]
    if failures:
        parts.append("The first wrong answers found (at most 10 per run):\n\n" + _table(
            ["run", "range", "shard", "input", "answer", "nearest float32"],
            [[n, str(b["segment"]), b["shard"], repr(b["y"]), repr(b["accurate"]), repr(b["nearest"])]
             for n, b in failures]))
    segment_runs = [r for r in runs.values() if r["workload"] == "segments"]
    if segment_runs:
        r = segment_runs[0]
        families = {}
        for family, count in zip(r["segment_families"], r["values_per_segment"]):
            n, v = families.get(family, (0, 0))
            families[family] = (n + 1, v + count)
        parts.append("The segments, by family:\n\n" + _table(
            ["family", "segments", "values"], [[family, str(n), f"{v:,}"] for family, (n, v) in families.items()]))
    parts.append("Each run's counts:\n\n" + _table([""] + list(runs), [
        ["values checked"] + [f"{r['values']:,}" for r in runs.values()],
        ["`accurate` not the nearest float32"] + [str(r["not_correctly_rounded"]) for r in runs.values()],
        ["`fast` not the nearest float32"] + [_dash(r["fast_not_correctly_rounded"]) for r in runs.values()],
        ["the float64 root rounded to float32 is not the nearest float32 (double rounding)"]
        + [_dash(r["double_rounding_ties"]) for r in runs.values()],
        ["decided by `fractions` where the filter could not"] + [f"{r['undecided_by_filter']:,}"
                                                                 for r in runs.values()],
        ["filter decisions cross-checked against `fractions`"] + [f"{r['cross_checked']:,}" for r in runs.values()],
        ["of those, disagreements"] + [str(r["cross_check_disagreements"]) for r in runs.values()],
    ]) + ("\n\n(--: not measured: the timing function has no `fast`, and double rounding is a property of the "
          "inputs, counted once, by the NumPy run of the segments.)"
          if any(r["fast_max_ulps"] is None or r["double_rounding_ties"] is None for r in runs.values()) else ""))
    parts.append(
        "Verdict rule: a run proves its backend correctly rounded on its workload when it covered every value "
        "of the workload, no answer was other than the nearest float32, and the filter never disagreed with "
        "`fractions`. Why the float32 root of float32 keys is not the float32 rounding of the float64 root: the "
        "float64 root RN64(t*) is rounded a second time, and where it lands exactly on a midpoint between two "
        "float32 numbers, ties-to-even may pick the wrong one (RN64 is monotone, so this is the only case). The "
        "library decides those ties by the exact sign on the float32 grid (`pchip._core.binary32`); the double "
        "rounding count is how often the plain rounding would have been wrong. The case found is committed in "
        "`tests/test_float32.py`. Each run's engine and throughput are in [machine.md](machine.md).")
    return "\n\n".join(parts)


#: The runs the exhaustive check can hold, in its order (pchip.study.exhaustive.RUNS; named here so that
#: the report needs no study computation).
def _exhaustive_machine_section(ex):
    if ex is None:
        return "## The exhaustive float32 check\n\nNot run in this folder (`make exhaustive`)."
    runs = ex["runs"]
    return "\n\n".join([
        "## The exhaustive float32 check",
        _table([""] + list(runs), [
            ["engine"] + [r["engine"] for r in runs.values()],
            ["values"] + [f"{r['values']:,}" for r in runs.values()],
            ["wall time of the run (s)"] + [f"{r['wall_seconds_this_run']:,}" for r in runs.values()],
            ["values per second, the whole run"] + [_dash(r["cases_per_second"]) for r in runs.values()],
            ["values per second per worker (shard times)"] + [_dash(r["cases_per_second_per_worker"])
                                                             for r in runs.values()],
            ["worker time, all shards (s)"] + [f"{r['worker_seconds']:,}" for r in runs.values()],
            ["shards (values each)"] + [f"{r['shards']} ({r['shard_values']:,})" for r in runs.values()],
        ]),
        "A cluster of N such workers would take a run's worker time divided by N (a projection from the "
        "measured shard throughput; the shards are the unit of parallelism).",
    ])


def _platform_table(p):
    rows = [[k, "--" if v is None else str(v)] for k, v in p.items()]
    return _table(["", "this machine"], rows)


def render_machine(results, verdict):
    """machine.md: this machine's rows beside the portable ones, and its timing, from the stored
    ``results`` and their machine ``verdict`` (:func:`pchip.study.verdicts.machine`)."""
    machine, times, portable = results["machine"], results["timing"], results
    pl = machine["platform_libm"]
    rows = _root_rows(pl["root_selection"], verdict["root_selection"])
    branches = verdict["platform_branches"]
    diff = []
    for d in ("unordered", "increasing"):
        moved = branches["moved"][d]
        ra, rb = pl["robustness"][d]["analytic"], portable["robustness"]["by_distribution"][d]["analytic"]
        diff.append([d, str(moved), _triple([ra[t] for t in ("1e-16", "1e-15", "1e-14")]),
                     _triple([rb[t] for t in ("1e-16", "1e-15", "1e-14")])])
    hyp_rows = _hypothesis_rows(machine["hypotheses"], verdict["hypotheses"]["rows"])
    explains = verdict["hypotheses"]["explains_either"]
    return "\n\n".join([
        "# This machine's numbers",
        f"Generated by `python -m pchip reproduce` ({results['scale']} scale, seed {results['seed']}) from "
        "`results/machine.json`, `results/timing.json` and `results/solvers_in_use_machine.json`. "
        "These rows measure the platform, so they differ "
        "from machine to machine; the portable numbers are in [REPORT.md](REPORT.md).",
        "## The platform\n\n" + _platform_table(machine["platform"]),
        "## The analytic method with this machine's libm and SIMD\n\n"
        "The portable report evaluates Poly3's pow, atan2, cos and sin correctly rounded. NumPy's own "
        "functions, chosen by the CPU at run time (`numpy_simd` above), differ from the correctly rounded "
        "ones in the last bit for some arguments, and the analytic method turns those bits into different "
        "errors" + (" (the shares of its root branches do not move)" if branches["unchanged"] else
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
        _timing_section(times, verdict["timing"]),
        _solvers_machine_section(results["solvers_in_use_machine"], verdict["solvers_in_use"]),
        _exhaustive_machine_section(results.get("exhaustive")),
    ]) + "\n"


def _pct_pair(u):
    """'W % (C %)': within 1 ulp and correctly rounded, from an ulp summary."""
    return f"{u['within_1_ulp']:.1f} % ({u['correctly_rounded']:.1f} %)"


def readme_summary(data, verdict):
    """The short results list for the README (between its results markers), portable numbers only,
    from the stored results and their portable ``verdict``."""
    rs, rob = data["root_selection"], data["robustness"]
    hyps = {h["hypothesis"]: h for h in data["hypotheses"]}
    q = hyps.get("15-bit rand()/(RAND_MAX+1) inputs")
    split = data["error_split"]["unordered"]["methods"]
    roots_ok = verdict["root_selection"]["reproduces"]
    n = rob["samples"]
    newton_status, analytic_status = verdict["robustness"]["newton"], verdict["robustness"]["analytic"]
    explains_analytic = verdict["hypotheses"]["explains_analytic"]
    explains_newton = verdict["hypotheses"]["explains_newton"]
    best = verdict["hypotheses"]["ranking_newton"][0][1]
    hits, closest = verdict["fig4_base"]["hits"], verdict["fig4_base"]["closest"]
    tail = q["newton_tail"] if q else None
    all_flat = verdict["hypotheses"]["newton_tail_all_flat"].get("15-bit rand()/(RAND_MAX+1) inputs")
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
           f"; {_and(f'`{h}`' for h in explains_newton)} {_verb(explains_newton, 'explains', 'explain')} "
           "them") + f"** ({n} cases; exact test of two Poisson counts, REPORT section 2): "
        f"with NumPy's uniforms, {rob['newton']['1e-9']} / {rob['newton']['1e-8']} / {rob['newton']['1e-7']} "
        f"cases above 1e-9 / 1e-8 / 1e-7 (paper {_paper_counts('newton', ('1e-9', '1e-8', '1e-7'))})."
        + (f" With 15-bit `rand()/(RAND_MAX+1)` inputs: {q['newton']['1e-9']} / {q['newton']['1e-8']} / "
           f"{q['newton']['1e-7']}, and {q['newton_delta_1e-8']['1e-9']} with delta = 1e-8 "
           f"(paper {PAPER['robustness']['newton_delta_1e-8']['1e-9']}). "
           + (f"All {tail['cases']} of those cases have" if all_flat else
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
        + (", so the paper's counts are not attainable in double precision"
           if not verdict["robustness"]["analytic_attainable"] else "")
        + ("; " + _and(f"`{h}`" for h in explains_analytic)
           + f" {_verb(explains_analytic, 'explains', 'explain')} them." if explains_analytic else
           "; no float64 hypothesis tested explains them (the x87 and float32 rows are in results/machine.md)."),
        f"* **Accuracy, beyond the paper** ({data['error_split']['unordered']['samples']} unordered cases against "
        "mpmath; increasing ones in REPORT section 4): "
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
    lines.append(_solvers_readme_line(data["solvers_in_use"], verdict["solvers_in_use"]))
    return "\n".join(lines)


def _and(items):
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _verb(items, one, many):
    """The verb's form for a subject of ``items``: ``one`` for a single item, else ``many``."""
    return one if len(items) == 1 else many


def _solvers_readme_line(study, verdict):
    rows = study["portable"]
    sets = list(rows)
    exact, failing = verdict["correctly_rounded_always"], verdict["failing"]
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
