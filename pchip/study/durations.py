"""How long the repository's commands take: one file of measurements, the only source of stated times.

``pchip/study/data/durations.json`` holds wall-clock times measured by
``scripts/measure_durations.py`` (each command run in turn in a fresh clone, as
a newcomer runs them, on the machine it names), and the exhaustive runs' times
as ``results/exhaustive.json`` recorded them.  README's "How long" table
(:func:`readme_table`, between its ``durations`` markers, by ``python -m pchip readme``) and the command
line's help texts (:func:`stated`) are written from it, so that they cannot
disagree; ``tests/test_durations.py`` checks that no other text states a time.

This module reads package data only (no study extra), so the command line can
build its help without matplotlib or JAX.
"""
from __future__ import annotations

import json
from functools import cache
from importlib import resources

__all__ = ["measurements", "seconds", "stated", "readme_table", "CAMPAIGN", "README_BLOCK"]

#: The four runs of the exhaustive campaign (``make exhaustive``), whose times add up to it.
CAMPAIGN = ("exhaustive segments numpy", "exhaustive ease numpy", "exhaustive segments jax",
            "exhaustive ease jax")

#: README's block between ``<!-- durations:start -->`` and ``<!-- durations:end -->``.
README_BLOCK = "durations"


@cache
def measurements():
    """The file's contents: ``{"measurements": {name: {"seconds", "command", "date", "machine", "how"}}}``."""
    text = (resources.files(__package__) / "data" / "durations.json").read_text()
    return json.loads(text)


def seconds(name):
    """The measured wall time of ``name`` in seconds (``make exhaustive``: its four runs' sum)."""
    if name == "make exhaustive":
        return sum(seconds(run) for run in CAMPAIGN)
    try:
        return float(measurements()["measurements"][name]["seconds"])
    except KeyError:
        raise KeyError(f"durations.json has no measurement named {name!r}") from None


def _words(s):
    """A wall time as a reader states it: seconds below 100 s, whole minutes below 100 min, then hours."""
    if s < 100:
        return f"{s:.0f} s"
    if s < 6000:
        return f"{s / 60:.0f} min"
    return f"{s / 3600:.1f} hours"


def stated(name):
    """The time of ``name`` as the help texts state it: "3 min measured on 2 cores" (or "not measured
    yet" for a name the file lacks: tests/test_durations.py fails on it)."""
    entries = measurements()["measurements"]
    if name not in entries and not (name == "make exhaustive" and all(run in entries for run in CAMPAIGN)):
        return "not measured yet"
    cores = entries[CAMPAIGN[0] if name == "make exhaustive" else name]["cores"]
    return f"{_words(seconds(name))} measured on {cores} cores"


def readme_table():
    """README's "How long" block: every measurement, its command, and where and when it was made;
    the exhaustive campaign's four runs on one row."""
    rows = ["| command | wall time | measured |", "|---|---|---|"]
    entries = measurements()["measurements"]
    for name, m in entries.items():
        if name not in CAMPAIGN:
            rows.append(f"| `{m['command']}` | {_words(float(m['seconds']))} | {m['how']}, {m['machine']}, "
                        f"{m['cores']} cores, {m['date']} |")
    runs = [entries[run] for run in CAMPAIGN if run in entries]
    if runs:
        parts = " + ".join(_words(float(m["seconds"])) for m in runs)
        rows.append(f"| `make exhaustive`: segments, ease through numpy; segments, ease through jax | {parts} = "
                    f"{_words(sum(float(m['seconds']) for m in runs))} | {runs[0]['how']}, {runs[0]['machine']}, "
                    f"{runs[0]['cores']} cores, {runs[0]['date']} |")
    return "\n".join(rows)
