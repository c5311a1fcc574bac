"""pchip.study.compare and verify on small made-up trees: what counts as the same, and what fails."""
import json
import shutil

import numpy as np
import pytest
from PIL import Image

from pchip.study import compare, verify

PDF = b"%PDF-1.4\n1 0 obj << /Type /Page >> endobj\n%%EOF\n"


def tree(root):
    (root / "results").mkdir(parents=True)
    (root / "figures").mkdir()
    (root / "results" / "root_selection.json").write_text(json.dumps({"a": 1, "b": [1, 2]}))
    for name in ("machine.json", "timing.json"):
        (root / "results" / name).write_text("{}")
    (root / "results" / "machine.md").write_text("this machine\n")
    rng = np.random.default_rng(0)
    for stem in ("fig1", "fig4"):
        Image.fromarray(rng.integers(0, 255, (60, 80, 3), dtype=np.uint8)).save(root / "figures" / f"{stem}.png")
        (root / "figures" / f"{stem}.pdf").write_bytes(PDF)
    return root


def rows(a, b):
    names = sorted(verify._files(a) | verify._files(b))
    return {r[0]: r for r in compare.compare_trees(a, b, names)}


def nudge(png, pixels=1):
    image = np.asarray(Image.open(png).convert("RGB")).copy()
    image[:1, :pixels] ^= 1
    Image.fromarray(image).save(png)


def test_identical_trees_match(tmp_path):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b")
    assert all(r[2] in ("same", "machine") for r in rows(a, b).values())


def test_exact_figures_must_be_byte_identical_and_others_within_tolerance(tmp_path):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b")
    nudge(b / "figures" / "fig1.png")
    nudge(b / "figures" / "fig4.png")
    (b / "figures" / "fig4.pdf").write_bytes(PDF.replace(b"1.4", b"1.5"))
    r = rows(a, b)
    assert r["figures/fig1.png"][2] == "DIFFERS"
    assert r["figures/fig4.png"][2] == "within tolerance" and r["figures/fig4.pdf"][2] == "within tolerance"


def test_a_broken_pdf_is_not_excused_by_its_png(tmp_path):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b")
    nudge(b / "figures" / "fig4.png")
    (b / "figures" / "fig4.pdf").write_bytes(b"garbage")
    assert rows(a, b)["figures/fig4.pdf"][2] == "DIFFERS"


def test_numbers_corrupt_json_and_missing_files_fail(tmp_path):
    a, b = tree(tmp_path / "a"), tree(tmp_path / "b")
    (b / "results" / "root_selection.json").write_text(json.dumps({"a": 1, "b": [1, 3]}))
    assert "/b/1: 2 != 3" in rows(a, b)["results/root_selection.json"][3]
    (b / "results" / "root_selection.json").write_text('{"a": ')
    assert rows(a, b)["results/root_selection.json"][2:] == ("DIFFERS", "not valid JSON (fresh)")
    (b / "results" / "timing.json").unlink()
    (b / "results" / "machine.json").write_text("garbage")
    r = rows(a, b)
    assert r["results/timing.json"][2] == "MISSING" and r["results/machine.json"][2] == "DIFFERS"
    shutil.copy(a / "figures" / "fig1.png", b / "figures" / "extra.png")
    assert rows(a, b)["figures/extra.png"][2:] == ("MISSING", "committed")


def test_the_readme_row_names_its_problem(tmp_path):
    a = tree(tmp_path / "a")
    assert verify._readme_row(a)[2] == "MISSING" and "README.md" in verify._readme_row(a)[3]
    (a / "README.md").write_text("# no markers\n")
    status, detail = verify._readme_row(a)[2:]
    assert status == "DIFFERS" and "no generated block" in detail


def test_verify_needs_something_to_compare(tmp_path):
    with pytest.raises(FileNotFoundError):
        verify.check(tmp_path / "x", tmp_path / "y", regenerate=False)
