"""The notebooks are committed without outputs and run top to bottom.

Where the book's packages are installed (make installs them), the book build of
tests/test_book.py executes every notebook, in this folder, failing on any cell
error, and checks its rendered outputs; the notebooks are not run a second time
here.  Without them (an environment without the book extra) nbclient runs each
notebook below.
"""
import importlib.util
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
BOOK = importlib.util.find_spec("myst_nb") is not None and importlib.util.find_spec("sphinx") is not None


def test_there_are_notebooks():
    assert len(NOTEBOOKS) >= 5


#: How a contributor strips the notebooks before committing (nbconvert comes with JupyterLab, in the
#: lock): outputs, execution counts and the cell metadata the test below refuses.
STRIP = "make clear-notebooks"


def test_make_clear_notebooks_strips_what_the_test_refuses(tmp_path):
    """`make clear-notebooks NOTEBOOKS=...` on a notebook with outputs, counts and timings leaves one
    that test_committed_without_outputs accepts."""
    import shutil
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[1]
    jupyter = Path(sys.executable).parent / "jupyter"
    if not jupyter.exists() or importlib.util.find_spec("nbconvert") is None:
        pytest.skip("nbconvert is not installed (the lock installs it with JupyterLab)")
    nb = nbformat.read(NOTEBOOKS[0], as_version=4)
    code = next(c for c in nb.cells if c.cell_type == "code")
    code.outputs = [nbformat.v4.new_output("stream", text="saved\n")]
    code.execution_count = 3
    code.metadata.update(execution={"iopub.execute_input": "2026-12-22T00:00:00Z"}, scrolled=True)
    path = tmp_path / NOTEBOOKS[0].name
    nbformat.write(nb, path)
    with pytest.raises(AssertionError):
        test_committed_without_outputs(path)
    command = subprocess.run(["make", "-n", "-s", "clear-notebooks", f"NOTEBOOKS={path}", "-o", ".venv/.installed-stamp"],
                             cwd=root, capture_output=True, text=True, check=True).stdout.strip()
    command = command.replace(".venv/bin/jupyter", str(jupyter), 1)
    subprocess.run(command, shell=True, cwd=root, check=True, capture_output=True)
    test_committed_without_outputs(path)
    shutil.rmtree(tmp_path)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None, \
                f"{path.name}, cell {i}: saved outputs; strip them: {STRIP}"
        # execution timing (nbclient's, or JupyterLab's "Record cell timing"), a collapsed output's state
        assert not {"execution", "collapsed", "scrolled"} & set(cell.metadata), \
            f"{path.name}, cell {i}: metadata {sorted(cell.metadata)}; strip it: {STRIP}"
    # ipywidgets' saved widget state (not in the lock; JupyterLab: Settings > Save Widget State off)
    assert "widgets" not in nb.metadata, f"{path.name}: saved widget state; delete metadata.widgets"


@pytest.mark.skipif(BOOK, reason="executed by the book build (tests/test_book.py)")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
