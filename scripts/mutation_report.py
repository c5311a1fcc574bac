"""Word the result of `make mutation` (mutmut's ``mutants/`` folder) as docs/mutation.md.

The score per file, then every mutant that survived and every function no
selected test reaches, each with the changed line and the one-line argument
from ``docs/mutation-survivors.toml`` (why the mutant is harmless, or which test
now kills it); a survivor without an argument is listed as ``not argued`` and
makes the script exit 1, so that `make mutation` fails until each is argued.

    python scripts/mutation_report.py --out docs/mutation.md
"""

from __future__ import annotations

import argparse
import ast
import difflib
import json
import os
import subprocess
import sys
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# mutmut 3.8.1's exit codes (mutmut/stats.py), in the words of its own table.
STATUS = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 33: "no tests",
          36: "timeout", 24: "timeout", -24: "timeout", 152: "timeout", 255: "timeout",
          None: "not checked"}
COLUMNS = ("killed", "timeout", "survived", "no tests", "not checked", "other")


def status(exit_code):
    return STATUS.get(exit_code, "other")


def functions(path: Path) -> dict[str, ast.FunctionDef]:
    """Every function and method of a module by mutmut's mangled local name (x_f, xǁClassǁm)."""
    found = {}
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            found[f"x_{node.name}"] = node
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    found[f"xǁ{node.name}ǁ{item.name}"] = item
    return found


def mutant_bodies(path: Path) -> dict[str, list[str]]:
    """The source lines of each ``..__mutmut_N`` / ``..__mutmut_orig`` function in a mutated copy."""
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    bodies = {}
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef) and "__mutmut_" in node.name:
            bodies[node.name] = lines[node.lineno:node.end_lineno]  # without the def line, whose name differs
    return bodies


def changed_line(orig: list[str], mutant: list[str]) -> tuple[int, str, str]:
    """(offset in the body, old line, new line) of a mutant's first change."""
    matcher = difflib.SequenceMatcher(a=orig, b=mutant, autojunk=False)
    for tag, i1, i2, j1, j2 in matcher.get_opcodes():
        if tag != "equal":
            old = orig[i1].strip() if i1 < i2 else ""
            new = mutant[j1].strip() if j1 < j2 else "(line removed)"
            return i1, old, new
    return 0, "", "(no textual change)"


def read(source_paths, mutants_dir: Path):
    rows, survivors, untested = [], [], {}
    for source in source_paths:
        meta = json.loads((mutants_dir / f"{source}.meta").read_text(encoding="utf-8"))
        codes = meta["exit_code_by_key"]
        counts = Counter(status(code) for code in codes.values())
        rows.append((source, len(codes), counts))
        real = functions(ROOT / source)
        bodies = mutant_bodies(mutants_dir / source)
        for name, code in sorted(codes.items(), key=lambda kv: _natural(kv[0])):
            local = name.rpartition(".")[2]
            mangled = local.partition("__mutmut_")[0]
            if status(code) == "no tests":
                untested.setdefault(f"{source}:{mangled}", 0)
                untested[f"{source}:{mangled}"] += 1
            if status(code) not in ("survived", "other"):
                continue
            offset, old, new = changed_line(bodies[f"{mangled}__mutmut_orig"], bodies[local])
            line = real[mangled].lineno + 1 + offset if mangled in real else 0
            survivors.append((name, status(code), f"{source}:{line}", old, new))
    return rows, survivors, untested


def _effects(script, names, mutants_dir: Path) -> dict:
    """The JSON a scripts/mutation_*_effects.py prints for ``names``, run on the mutated package."""
    env = dict(os.environ, PYTHONPATH=str(mutants_dir.resolve()), JAX_PLATFORMS="mutation-without-jax",
               PCHIP_NO_NUMBA="1")
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / script)], input="\n".join(names),
                         cwd=mutants_dir, env=env, capture_output=True, text=True, check=True)
    return json.loads(run.stdout)


def bound_arguments(survivors, mutants_dir: Path) -> dict[str, str]:
    """Computed arguments for the surviving mutants of bound.py (a derivation, whose output is the
    shipped constants): scripts/mutation_bound_effects.py derives again under each mutant."""
    names = [s[0] for s in survivors if s[0].startswith("pchip._core.bound.")]
    if not names:
        return {}
    effects = _effects("mutation_bound_effects.py", names, mutants_dir)
    before = effects.pop("original")
    keys = ("float64", "float32", "float64 absolute", "float32 absolute")
    out = {}
    for name, after in effects.items():
        if "error" in after or not after["shipped"]:
            continue                               # it breaks or moves a constant: to be killed
        if after["exact"] == before["exact"]:
            out[name] = ("harmless: bound.py imported and derived again under it, the four unrounded budgets "
                         "are exactly the same rationals (an equivalent mutant, or code the derivation does not reach)")
            continue
        moved = ", ".join(f"{k} {change:+.2e} relatively" for k, change in zip(keys, after["relative change"])
                          if change)
        out[name] = (f"harmless: bound.py imported and derived again under it, the shipped constants are still the derived ones "
                     f"(the round-up to a power of two absorbs {moved})")
    return out


def solver_arguments(survivors, mutants_dir: Path) -> tuple[dict[str, str], dict[str, str]]:
    """(arguments, findings) for the surviving mutants outside bound.py: scripts/mutation_solver_effects.py
    inverts a fixed sample under each.  Argued: ``accurate`` gives the same bits (it is certified) and
    what changed stays inside the contracts (``fast`` within 8 float64 / 2 float32 ulps, only the
    fallback count moving).  A finding: the sample shows the mutant breaks a contract (a test
    must kill it), or shows no effect at all (the sample does not reach it: it stays not argued)."""
    names = [s[0] for s in survivors if not s[0].startswith("pchip._core.bound.")]
    if not names:
        return {}, {}
    effects = _effects("mutation_solver_effects.py", names, mutants_dir)
    return classify(effects.pop("original"), effects)


def classify(base, effects):
    """(arguments, findings) from the effects of mutants (``base``: without a mutant)."""
    arguments, findings = {}, {}
    for name, e in effects.items():
        if "error" in e:
            findings[name] = f"the sample raises under it ({e['error']}): a test must kill it"
            continue
        keep = {k: v for k, v in e.items() if k != "kernel decided"}
        if keep == {k: v for k, v in base.items() if k != "kernel decided"} and e["kernel decided"] == base["kernel decided"]:
            findings[name] = "no effect on the sample (it does not reach the change)"
            continue
        within = (e["accurate same"] and e["kernel decides right"] and e["fast ulps"] <= 8
                  and e["float32 fast ulps"] <= 2)
        change = (f"fast within {e['fast ulps']} ulps (float32 {e['float32 fast ulps']}), fallbacks "
                  f"{base['fallbacks']} -> {e['fallbacks']}, float32 kernel decides {e['kernel decided']:.4f} "
                  f"(was {base['kernel decided']:.4f})")
        if within:
            arguments[name] = (f"harmless on the effects sample: accurate's bits unchanged and every decided "
                               f"float32 kernel answer right; what moved stays in the contracts ({change})")
        else:
            findings[name] = f"breaks a contract on the effects sample ({change}): a test must kill it"
    return arguments, findings


def _natural(name):
    stem, _, number = name.rpartition("__mutmut_")
    return (stem, int(number) if number.isdigit() else -1)


def render(rows, survivors, untested, arguments, commit, findings=None) -> tuple[str, int]:
    findings = findings or {}
    out = ["# Mutation score of the core", "",
           "Written by `make mutation` (mutmut 3.8.1 over pyproject.toml's `[tool.mutmut]` files and test "
           "selection; `scripts/mutation_report.py`), on the core as of commit " + f"`{commit[:12]}`.",
           "The mutants are judged by the NumPy and Python-float tests: JAX is off in the run and numba's "
           "compiled kernel is not used (tests/conftest.py and the Makefile say why). A timeout counts as "
           "killed, as mutmut counts it. Each survivor and each function no selected test reaches has a "
           "one-line argument: written in `docs/mutation-survivors.toml`, or, for bound.py (a derivation "
           "whose output is the shipped constants), computed by `scripts/mutation_bound_effects.py`, "
           "which derives again under the mutant; for the solver, computed by "
           "`scripts/mutation_solver_effects.py`, which inverts a fixed sample larger than the tests' under "
           "the mutant: argued where `accurate` keeps its bits (it is certified) and what moved stays in "
           "the contracts (`fast` within 8 float64 / 2 float32 ulps, the fallback count). A survivor the "
           "sample does not reach stays not argued, and so does one the sample shows breaking a contract "
           "(a test must kill it).", "",
           "| file | mutants | " + " | ".join(COLUMNS) + " | score |",
           "|---|" + "---:|" * (len(COLUMNS) + 2)]
    total = Counter()
    for source, n, counts in rows:
        total.update(counts)
        total["mutants"] += n
        out.append(f"| `{source}` | {n} | " + " | ".join(str(counts.get(c, 0)) for c in COLUMNS)
                   + f" | {_score(counts)} |")
    out.append(f"| all | {total['mutants']} | " + " | ".join(str(total.get(c, 0)) for c in COLUMNS)
               + f" | {_score(total)} |")
    out += ["", "Score: (killed + timeout) / (killed + timeout + survived), mutmut's own rule.", ""]
    unargued = 0
    out += ["## Functions no selected test reaches", ""]
    for key, n in sorted(untested.items()):
        why = arguments.get(key)
        unargued += why is None
        out.append(f"- `{key}` ({n} mutants): {why or '**not argued**'}")
    out += ["", "## Surviving mutants", ""]
    for name, kind, where, old, new in survivors:
        why = arguments.get(name)
        unargued += why is None
        extra = "" if kind == "survived" else f" ({kind})"
        seen = f" ({findings[name]})" if name in findings and why is None else ""
        out.append(f"- `{name}`{extra}, `{where}`: `{old}` → `{new}`: {why or '**not argued**'}{seen}")
    out += ["", f"Not argued: {unargued}.", ""]
    return "\n".join(out), unargued


def _score(counts):
    caught = counts.get("killed", 0) + counts.get("timeout", 0)
    tested = caught + counts.get("survived", 0)
    return f"{100 * caught / tested:.1f} %" if tested else "n/a"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mutants", type=Path, default=ROOT / "mutants", help="mutmut's folder (default: mutants/)")
    parser.add_argument("--arguments", type=Path, default=ROOT / "docs" / "mutation-survivors.toml",
                        help="the survivors' arguments (default: docs/mutation-survivors.toml)")
    parser.add_argument("--out", type=Path, required=True, help="where to write the report")
    parser.add_argument("--no-effects", dest="effects", action="store_false",
                        help="skip measuring the solver survivors' effects on a sample (minutes)")
    args = parser.parse_args(argv)
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mutmut"]
    if not (args.mutants / "mutmut-stats.json").is_file():
        parser.error(f"{args.mutants} holds no mutmut run: run `make mutation` first")
    # the commit of the mutated files as they are here (mutmut's own record is of its first run)
    commit = subprocess.run(["git", "log", "-1", "--format=%H", "--", *config["source_paths"]], cwd=ROOT,
                            capture_output=True, text=True).stdout.strip() or "unknown"
    rows, survivors, untested = read(config["source_paths"], args.mutants)
    arguments = bound_arguments(survivors, args.mutants)
    solver, findings = solver_arguments(survivors, args.mutants) if args.effects else ({}, {})
    arguments.update(solver)
    if args.arguments.is_file():
        arguments.update(tomllib.loads(args.arguments.read_text(encoding="utf-8")).get("arguments", {}))
    text, unargued = render(rows, survivors, untested, arguments, commit, findings)
    args.out.write_text(text, encoding="utf-8")
    print(f"wrote {args.out}: {len(survivors)} survivors, {len(untested)} untested functions, {unargued} not argued")
    return 1 if unargued else 0


if __name__ == "__main__":
    sys.exit(main())
