"""How an artefact is stored: ``results/<name>.json`` (and ``<name>.npz`` for a figure's arrays)."""
from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np

from ..publish import write_bytes, write_json
from ..scales import SEED

__all__ = ["json_path", "arrays_path", "save", "save_arrays", "load", "load_arrays"]


def json_path(results_dir, name):
    return Path(results_dir) / f"{name}.json"


def arrays_path(results_dir, name):
    return Path(results_dir) / f"{name}.npz"


def save(results_dir, name, scale, data):
    """Write ``results_dir/name.json``: {"artefact", "scale", "seed", "data"}; returns its path."""
    return write_json(json_path(results_dir, name), {"artefact": name, "scale": scale, "seed": SEED, "data": data})


def save_arrays(results_dir, name, arrays):
    """Write ``results_dir/name.npz`` with the same bytes on every run (``numpy.savez`` stamps
    each member with the time: here every member is dated 1980-01-01); returns its path."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for key in sorted(arrays):
            member = io.BytesIO()
            np.lib.format.write_array(member, np.ascontiguousarray(arrays[key]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, member.getvalue())
    return write_bytes(arrays_path(results_dir, name), buffer.getvalue())


def load(results_dir, name):
    """The stored record of artefact ``name`` ({"artefact", "scale", "seed", "data"})."""
    path = json_path(results_dir, name)
    if not path.exists():
        raise FileNotFoundError(f"{path.absolute()} not found: run `python -m pchip reproduce` "
                                f"(or `python -m pchip reproduce --only {name}`) first")
    try:
        record = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ValueError(f"{path} is not valid JSON: rerun `python -m pchip reproduce --only {name}`") from None
    if not isinstance(record, dict) or record.get("artefact") != name or "data" not in record:
        raise ValueError(f"{path} does not hold the artefact {name!r}: rerun `python -m pchip reproduce --only {name}`")
    return record


def load_arrays(results_dir, name):
    path = arrays_path(results_dir, name)
    if not path.exists():
        raise FileNotFoundError(f"{path.absolute()} not found: run `python -m pchip reproduce --only {name}` first")
    try:
        with np.load(path, allow_pickle=False) as stored:
            return {key: stored[key] for key in stored.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError):
        raise ValueError(f"{path} is not a valid archive of the artefact's arrays: rerun "
                         f"`python -m pchip reproduce --only {name}`") from None
