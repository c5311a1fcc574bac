"""The README as a newcomer reads it: its Python blocks run as written, its length, its commands.

Every ```python block of README.md and docs/*.md that holds ``>>>`` lines is
run as a doctest (its printed values must match), from an empty folder
outside the checkout, so nothing relies on the repository root.
"""
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))


def python_blocks(path):
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


@pytest.mark.parametrize("path", PAGES, ids=lambda p: p.name)
def test_the_python_blocks_run_as_written(path, tmp_path):
    blocks = python_blocks(path)
    for i, block in enumerate(blocks):
        if ">>>" in block:
            code = ("import doctest, sys\n"
                    f"test = doctest.DocTestParser().get_doctest({block!r}, {{}}, 'block {i}', None, 0)\n"
                    "runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)\n"
                    "runner.run(test)\n"
                    "sys.exit(1 if runner.failures else 0)\n")
        else:
            code = block
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
        assert out.returncode == 0, f"{path.name}, python block {i}:\n{out.stdout}\n{out.stderr}"
    if path.name == "README.md":
        assert blocks and ">>>" in blocks[0]        # the runnable example comes first


def test_the_readme_is_short_and_leads_with_usage():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 250
    headings = [line for line in text.splitlines() if line.startswith("## ")]
    assert headings[:3] == ["## Install", "## Five lines", "## Quick start"]
    install = text[text.index("## Install"):text.index("## Five lines")]
    assert "`make`" in install and "`pip install .`" in install and "environment.yml" in install
    quick = text[text.index("## Quick start"):text.index("## What reproduces")]
    order = [quick.index(f"make {t}") for t in ("quick", "book", "test", "reproduce", "help")]
    assert order == sorted(order)
    assert "build/quick/results/REPORT.md" in quick and ".venv/bin/python -m pchip" in install
    assert "g++" in text


def test_every_notebook_is_listed():
    text = (ROOT / "README.md").read_text()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        assert f"(notebooks/{nb.name})" in text, nb.name


def test_every_make_target_is_in_make_help():
    makefile = (ROOT / "Makefile").read_text()
    phony = makefile.split(".PHONY:")[1].splitlines()[0].split()
    helped = re.findall(r"^## (\S+)", makefile, flags=re.M)
    assert sorted(phony) == sorted(helped)
    out = subprocess.run(["make", "-s", "help"], capture_output=True, text=True, cwd=ROOT, check=True)
    assert all(f"make {t}" in out.stdout for t in phony)


def test_docs_links_resolve():
    for page in [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md")):
        for target in re.findall(r"\]\(([^)\s#]+)(?:#[^)]*)?\)", page.read_text()):
            if target.startswith(("http:", "https:", "mailto:")):
                continue
            assert (page.parent / target).exists(), f"{page.name} links to a missing {target}"


@pytest.mark.slow
def test_figures_leaves_a_committed_figure_within_its_tolerance(tmp_path):
    """The path rule: `python -m pchip figures` keeps a figure that differs from the fresh one only
    within its tolerance (a machine whose libm moves a few pixels leaves the tree clean), replaces
    one beyond it, and writes only under --out."""
    import numpy as np
    from PIL import Image
    from pchip.study import compare
    out = tmp_path / "repo"
    (out / "figures").mkdir(parents=True)
    fresh = tmp_path / "fresh"
    subprocess.run([sys.executable, "-m", "pchip", "figures", "--out", str(fresh)], check=True,
                   capture_output=True, cwd=tmp_path)
    for name in ("fig4.png", "fig5.png"):
        image = np.array(Image.open(fresh / "figures" / name).convert("RGB"), dtype=np.int16)
        if name == "fig4.png":
            image[:40, :40] -= 1                 # a few pixels move by one level: within the tolerance
        else:
            image -= 60                          # the whole figure darker: beyond it
        image = np.clip(image, 0, 255)
        Image.fromarray(image.astype(np.uint8)).save(out / "figures" / name)
    near, far = (out / "figures" / n for n in ("fig4.png", "fig5.png"))
    assert compare.images_match(near, fresh / "figures" / "fig4.png")
    assert not compare.images_match(far, fresh / "figures" / "fig5.png")
    kept = near.read_bytes()
    subprocess.run([sys.executable, "-m", "pchip", "figures", "--out", str(out)], check=True,
                   capture_output=True, cwd=tmp_path)
    assert near.read_bytes() == kept
    assert far.read_bytes() == (fresh / "figures" / "fig5.png").read_bytes()
    assert sorted(p.name for p in out.iterdir()) == ["figures"]
