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


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None


@pytest.mark.skipif(BOOK, reason="executed by the book build (tests/test_book.py)")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
