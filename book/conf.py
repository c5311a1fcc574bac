"""Sphinx configuration of the rendered book (``make book``; see README, "Reading the book").

The source folder is the repository root (``sphinx -c book . build/book/html``),
so every relative link and image of README.md and results/*.md resolves as it
does on GitHub; only the files named in ``include_patterns`` become pages.  The
README is the front page; its table of contents (every notebook, by glob, then
the report) is added to it here, at read time, so README.md itself stays plain
Markdown.

Offline by construction: no intersphinx, no CDN.  MathJax (the sympy
notebook's equations) comes from the ``sphinx-mathjax-offline`` package, which
copies MathJax 3 into ``_static/mathjax``; the theme ships its own fonts and
scripts.  ``book/check.py`` asserts that no page loads anything from the network.

The notebooks are committed without outputs: myst-nb executes every one on
each build (``force``: no cache, so a change to the package shows at once), in
the notebooks folder, and the build fails on any cell error.  Sphinx reads
serially: sphinx-mathjax-offline does not declare parallel reading safe, and
under ``-W`` the warning that ``-j`` then gives would fail the build.
"""
from pathlib import Path
import tomllib

ROOT = Path(__file__).resolve().parents[1]
_project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]

project = "pchip: inverse PCHIP, reproduced and certified"
author = "The pchip contributors"
copyright = "The pchip contributors (MIT License)"
release = version = _project["version"]

extensions = ["myst_nb", "sphinx.ext.mathjax", "sphinx-mathjax-offline"]

root_doc = "README"
# Pages: the README, the details behind it (docs/), every notebook (a new one is picked up
# by the glob), the reports.
include_patterns = ["README.md", "docs/*.md", "notebooks/*.ipynb", "results/*.md"]
exclude_patterns = [".venv", "build", ".git", "mutants", ".hypothesis", ".pytest_cache",
                    "**/.ipynb_checkpoints"]
TOCTREE = """

```{toctree}
:hidden:
:caption: Details

docs/solver
docs/contract
docs/speed
docs/solvers-in-use
docs/reproducibility
docs/camera
docs/scale-out
docs/layout
docs/mutation
docs/book
```

```{toctree}
:hidden:
:caption: Notebooks
:glob:

notebooks/*
```

```{toctree}
:hidden:
:caption: Results
:glob:

results/REPORT
results/*
```
"""

# Execution: every notebook, every build, from its own folder; a cell error fails the build.
nb_execution_mode = "force"
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_in_temp = False
# The notebooks name the project's kernel, "pchip" (`make lab` installs it into .venv); the build
# runs them on "python3", ipykernel's own kernel of the Python that builds, the same interpreter,
# so the book needs no kernelspec installed.
nb_kernel_rgx_aliases = {"pchip": "python3"}
nb_merge_streams = True
# A cell's Markdown output (IPython.display.Markdown) is read as MyST, so its tables are tables
# (myst-nb's default, CommonMark, has none).
nb_render_markdown_format = "myst"

# The README's and the report's headings are link targets (#reproducible-on-any-machine).
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

html_theme = "sphinx_book_theme"
html_title = "pchip: a reproduction of Fridenfalk (2014)"
html_theme_options = {
    "home_page_in_toc": True,
    "show_toc_level": 2,
    "use_download_button": False,
    "use_fullscreen_button": False,
}
html_last_updated_fmt = None
html_show_sourcelink = False
html_copy_source = False
# build/book/html/index.html sends the reader to the front page (README.html).
html_extra_path = ["extra"]


def _add_toctree(app, docname, source):
    if docname == root_doc:
        source[0] += TOCTREE


def setup(app):
    app.connect("source-read", _add_toctree)
