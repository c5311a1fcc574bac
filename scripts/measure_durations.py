"""Measure the commands whose times the repository states, into pchip/study/data/durations.json.

Clones the repository (its committed HEAD) into a temporary folder and runs each
command there in turn (the set-up first, then README's quick start, the test
lanes last), timing each with a monotonic clock; the exhaustive runs' times are read from results/exhaustive.json
(the runs take hours; `make exhaustive` is not rerun here).  Other measurements
already in the file are kept unless measured again (``--only``).  Run it on a
quiet machine: the times are the machine's, and the file says which machine.

    .venv/bin/python scripts/measure_durations.py                 # everything
    .venv/bin/python scripts/measure_durations.py --only render   # one command
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "pchip" / "study" / "data" / "durations.json"

#: name -> the command, in the order they are run (each after the ones above it, in one clone).
#: The test lanes run on the clone as committed but for its file of times: their tests check that every
#: time the help states is in it, so it gets the measurements made so far (and README their block)
#: first.  reproduce comes last: it rewrites the clone's machine results, which the tests read.
COMMANDS = {
    "set-up": "make .venv/.installed-stamp",
    "make quick": "make quick",
    "make book": "make book",
    "render": ".venv/bin/python -m pchip render",
    "make check": "make check",
    "make test": "make test",
    "make reproduce": "make reproduce",
}
TESTS = ("make check", "make test")
EXHAUSTIVE = {"exhaustive segments numpy": "segments-numpy", "exhaustive ease numpy": "ease-numpy",
              "exhaustive segments jax": "segments-jax", "exhaustive ease jax": "ease-jax"}


def machine():
    model = "unknown CPU"
    for line in Path("/proc/cpuinfo").read_text().splitlines() if Path("/proc/cpuinfo").exists() else ():
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    return model, os.cpu_count()


class Failed(Exception):
    """A command failed: its message, and the measurements made before it."""


def write(path, measured):
    path.write_text(json.dumps({"about": "wall-clock times of the repository's commands; written by "
                                         "scripts/measure_durations.py (pchip.study.durations reads it)",
                                "measurements": measured}, indent=1) + "\n")


def ordered(entries):
    return {name: entries[name] for name in [*COMMANDS, *EXHAUSTIVE] if name in entries}


def measure(names, clone, kept):
    model, cores = machine()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone, capture_output=True,
                            text=True, check=True).stdout.strip()
    today = datetime.datetime.now(datetime.timezone.utc).date().isoformat()
    out = {}
    for name, command in COMMANDS.items():
        if name not in names:
            if name == "set-up":              # not measured again, but the commands after it need it
                subprocess.run(command, shell=True, cwd=clone, check=True, capture_output=True)
            continue
        if name in TESTS:
            write(clone / FILE.relative_to(ROOT), ordered({**kept, **out}))
            subprocess.run([".venv/bin/python", "-m", "pchip", "readme"], cwd=clone, check=True,
                           capture_output=True)
        print(f"{name}: {command}", file=sys.stderr, flush=True)
        log = clone / "build" / f"measure {name}.log"
        log.parent.mkdir(exist_ok=True)
        began = time.monotonic()
        with log.open("w") as output:
            done = subprocess.run(command, shell=True, cwd=clone, stdout=output, stderr=subprocess.STDOUT)
        took = time.monotonic() - began
        if done.returncode != 0:
            raise Failed(f"{command} failed (exit {done.returncode}) after {took:.0f} s; its output ends:\n"
                         + log.read_text()[-3000:], out)
        print(f"  {took:.1f} s", file=sys.stderr, flush=True)
        out[name] = {"command": command, "seconds": round(took, 1), "how": f"fresh clone at {commit}",
                     "machine": model, "cores": cores, "date": today}
    return out


def exhaustive_runs(names):
    runs = json.loads((ROOT / "results" / "exhaustive.json").read_text())["runs"]
    commit, date = subprocess.run(["git", "log", "-1", "--format=%h %cs", "--", "results/exhaustive.json"],
                                  cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    model, cores = machine()
    out = {}
    for name, key in EXHAUSTIVE.items():
        if name in names:
            run = runs[key]
            workload, backend = key.split("-")
            out[name] = {"command": f"python -m pchip exhaustive --workload {workload} --backend {backend}",
                         "seconds": run["wall_seconds_this_run"],
                         "how": f"results/exhaustive.json ({run['engine']}, committed at {commit})",
                         "machine": model, "cores": cores, "date": date}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    every = [*COMMANDS, *EXHAUSTIVE]
    parser.add_argument("--only", nargs="+", choices=every, metavar="NAME",
                        help="measure these only (" + ", ".join(every) + "); keep the file's other entries")
    parser.add_argument("--out", type=Path, default=FILE, help="the file to write (default: the package's)")
    parser.add_argument("--keep", type=Path, metavar="DIR",
                        help="clone into DIR (a new folder) and keep it, with each command's log in DIR/build")
    args = parser.parse_args(argv)
    names = set(args.only or every)
    kept = json.loads(args.out.read_text())["measurements"] if args.out.exists() else {}
    with tempfile.TemporaryDirectory(prefix="pchip-durations-") as tmp:
        clone = args.keep or Path(tmp) / "pchip"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
        kept = {**kept, **exhaustive_runs(names)}
        try:
            kept = {**kept, **measure(names, clone, kept)}
        except Failed as failed:
            message, made = failed.args
            write(args.out, ordered({**kept, **made}))         # what was measured before it stays
            sys.exit(message)
    write(args.out, ordered(kept))
    print(f"wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
