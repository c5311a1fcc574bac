"""The rendered book (``make book``): every notebook executed and rendered with its figures,
the README and results/*.md as pages, offline, checked as HTML and, where Debian's chromium
is installed, in a headless browser (``book/check.py``, also ``make book-check``).

The build here is the one that executes the notebooks in ``make test``: tests/test_notebooks.py
leaves their execution to it when the book's packages are installed.
"""
import importlib.util
import os
import re
import runpy
import shutil
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
HAS_BOOK = importlib.util.find_spec("myst_nb") is not None and importlib.util.find_spec("sphinx") is not None
needs_book = pytest.mark.skipif(not HAS_BOOK, reason="the book extra (Sphinx, myst-nb) is not installed")


def _load(name):
    spec = importlib.util.spec_from_file_location(f"book_{name}", ROOT / "book" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: The book builds and executes every notebook: the slow lane's (make test), not make check's; its
#: tests share the session's build, so one worker runs them all (xdist's loadgroup).
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("test_book")]

check = _load("check")
build = _load("build")


@pytest.fixture(scope="session")
def book(tmp_path_factory):
    """The book, built once per session as `make book` builds it; (html folder, build log)."""
    out = tmp_path_factory.mktemp("book")
    result = build.build(out, capture_output=True, text=True, env={**os.environ, "TMPDIR": str(out)})
    log = re.sub(r"\x1b\[[0-9;]*m", "", result.stdout + result.stderr)
    if result.returncode != 0:
        notebook = re.search(r"ExecutionError: (\S+\.ipynb)", log)
        cell = re.search(r"An error occurred while executing the following cell:.*?(?=\n\s*The above exception|\n\n\S|\Z)", log, re.S)
        where = f" executing {notebook.group(1)}" if notebook else ""
        pytest.fail(f"the book build failed{where} (exit {result.returncode}):\n"
                    + (cell.group(0) if cell else log[-6000:]), pytrace=False)
    return out / "html", log


@needs_book
def test_every_notebook_is_executed_by_the_build(book):
    _, log = book
    for path in NOTEBOOKS:
        assert re.search(rf"{re.escape(str(path))}: Executed notebook in [\d.]+ seconds", log), \
            f"{path.name} was not executed by the book build"


@needs_book
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_rendered_with_its_outputs(book, path):
    html, _ = book
    page = html / "notebooks" / f"{path.stem}.html"
    assert page.is_file()
    parsed = check.Page(page.read_text(encoding="utf-8"))
    assert parsed.outputs > 0
    problems = [p for p in check.static_problems(html) if p.startswith(f"notebooks/{path.stem}.html")]
    assert problems == []


@needs_book
def test_the_static_check_passes(book):
    html, _ = book
    assert check.static_problems(html) == []
    pages = check.expected_pages()
    images = {name: check.Page((html / name).read_text(encoding="utf-8")).images for name in pages}
    # The README's figures (figures/*.png and the gif; the static check compares their number
    # with README.md's) are in the book, and so are the report's.
    assert sum(1 for src, _ in images["README.html"] if src.startswith("_images/fig")) >= 6
    assert sum(1 for src, _ in images["results/REPORT.html"] if "_images/fig" in src) >= 6
    # The notebooks' figures are images of their pages (PNGs, checked above).
    assert sum(inside for name in pages if name.startswith("notebooks/") for _, inside in images[name]) >= 5


@needs_book
@pytest.mark.skipif(check.find_chromium() is None,
                    reason="Debian's chromium is not installed (make book-check says how to install it)")
def test_the_pages_in_headless_chromium(book, tmp_path):
    html, _ = book
    assert check.browser_problems(html, tmp_path) == []
    shots = sorted(tmp_path.glob("*.png"))
    assert len(shots) == len(check.expected_pages())


@needs_book
def test_the_check_finds_a_broken_book(book, tmp_path):
    html, _ = book
    broken = tmp_path / "html"
    shutil.copytree(html, broken, ignore=shutil.ignore_patterns("mathjax"))
    (broken / "_images" / "fig1.png").unlink()
    name = f"notebooks/{NOTEBOOKS[0].stem}.html"
    text = (broken / name).read_text(encoding="utf-8")
    text = text.replace('<div class="cell_output docutils container">',
                        '<div class="cell_output docutils container"><div class="output traceback '
                        'highlight-ipythontb"><pre>Traceback (most recent call last)</pre></div>', 1)
    text = text.replace("</head>", '<script src="https://cdn.example.org/x.js"></script></head>')
    (broken / name).write_text(text, encoding="utf-8")
    report = broken / "results" / "REPORT.html"
    report.write_text(report.read_text(encoding="utf-8").replace("<table", "<div", 1), encoding="utf-8")
    tables = check.markdown_tables((ROOT / "results" / "REPORT.md").read_text())
    problems = check.static_problems(broken)
    for wanted in ("README.html: image _images/fig1.png: missing",
                   f"{name}: 'Traceback' in the page",
                   f"{name}: 1 error output(s)",
                   f"{name}: loads <script> https://cdn.example.org/x.js from the network",
                   f"results/REPORT.html: {tables - 1} tables, its source has {tables}"):
        assert wanted in problems


@needs_book
def test_a_failing_notebook_fails_the_build(tmp_path):
    source = tmp_path / "source"
    (source / "notebooks").mkdir(parents=True)
    (source / "results").mkdir()
    (source / "README.md").write_text("# A book\n")
    (source / "results" / "REPORT.md").write_text("# Report\n")
    (source / "results" / "machine.md").write_text("# Machine\n")
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Fails"),
                                         nbformat.v4.new_code_cell("1 / 0")])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, source / "notebooks" / "bad.ipynb")
    # TMPDIR: Sphinx also saves the traceback in a temporary file.
    result = build.build(tmp_path / "out", source=source, capture_output=True, text=True,
                         env={**os.environ, "TMPDIR": str(tmp_path)})
    assert result.returncode != 0
    assert "ZeroDivisionError" in result.stdout + result.stderr   # the cell's own error is shown


def test_the_book_is_offline_and_executes_every_notebook():
    conf = (ROOT / "book" / "conf.py").read_text()
    settings = runpy.run_path(str(ROOT / "book" / "conf.py"))
    assert not any("intersphinx" in e for e in settings["extensions"])
    assert not [u for u in settings.get("html_js_files", []) + settings.get("html_css_files", [])
                if str(u).startswith(("http:", "https:", "//"))]
    assert 'nb_execution_mode = "force"' in conf and "nb_execution_raise_on_error = True" in conf
    assert '"notebooks/*.ipynb"' in conf and "notebooks/*\n" in conf   # every notebook, by glob
    assert "sphinx-mathjax-offline" in conf
    assert "-W" in build.command(Path("out"))


def test_environment_yml_installs_the_lock_which_holds_the_book():
    # the lock holds every extra, the book's too (tests/test_setup.py), and environment.yml installs it
    assert "-r requirements.lock" in (ROOT / "environment.yml").read_text()


def test_the_readme_tells_how_to_read_the_book_and_cite_the_work():
    readme = (ROOT / "README.md").read_text()
    assert "make book" in readme and "build/book/html" in readme
    section = (ROOT / "docs" / "book.md").read_text()
    for words in ("make book", "make book-check", "build/book/html", "MathJax"):
        assert words in section
    assert "CITATION.cff" in readme


def test_the_makefile_builds_and_checks_the_book():
    """What `make book` and `make book-check` would run (make -n: printed, not run)."""
    import subprocess

    def would_run(target):
        done = subprocess.run(["make", "-n", target], cwd=ROOT, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout
    assert "book/build.py build/book" in would_run("book")
    checking = would_run("book-check")
    assert "book/check.py --html build/book/html" in checking
    # without a browser it says how to install one and stops; it installs nothing unasked
    assert "apt-get install --no-install-recommends chromium" in checking and "exit 1" in checking
    assert "apt-get update" not in checking and "apt-get install -y" not in checking
    missing = subprocess.run(["make", "book-check", "CHROMIUM=no-such-browser", "-o", "build/book/.built"],
                             cwd=ROOT, capture_output=True, text=True)
    assert missing.returncode != 0 and "no no-such-browser here" in missing.stderr, missing.stderr
    # The lock (installed by $(STAMP)) carries the book's packages, so `make book` needs no other step.
    assert "sphinx==" in (ROOT / "requirements.lock").read_text().lower()


@needs_book
def test_each_figure_is_shown_once(book):
    """A figure left as a cell's value is shown twice (its repr, then the inline backend's display)."""
    html, _ = book
    executed = sorted((html.parent / "jupyter_execute" / "notebooks").glob("*.ipynb"))
    assert len(executed) == len(NOTEBOOKS)
    for path in executed:
        nb = nbformat.read(path, as_version=4)
        for i, cell in enumerate(nb.cells):
            returned = [o for o in cell.get("outputs", []) if o.output_type == "execute_result"
                        and "image/png" in o.get("data", {})]
            assert not returned, f"{path.name}, cell {i}: a figure is its value and is shown twice"


def test_a_missing_result_is_named_before_building(tmp_path):
    assert build.missing_results(tmp_path) == list(build.REQUIRED_RESULTS)
    assert build.missing_results(ROOT) == []
