"""The public API's documentation: numpydoc sections, and its examples run as doctests."""
import doctest
import inspect

import pytest

import pchip
import pchip.jax as pj
from pchip import _jax, bezier, solver, spline

PUBLIC = [pchip.inverse, pchip.inverse_hermite, pchip.Spline, pchip.Spline.inverse, pchip.Spline.from_scipy, pj.inverse,
          pchip.CubicBezier, pchip.CubicBezier.parameter, pj.bezier_parameter]


@pytest.mark.parametrize("function", PUBLIC, ids=lambda f: f.__qualname__)
def test_numpydoc_sections(function):
    doc = inspect.getdoc(function)
    wanted = ("Parameters", "Raises", "Examples") if function in (pchip.Spline, pchip.CubicBezier) else (
        "Parameters", "Returns", "Raises", "Examples")
    for section in wanted:
        assert f"{section}\n{'-' * len(section)}" in doc, f"{function.__qualname__} lacks {section}"


@pytest.mark.parametrize("module", [solver, spline, bezier, _jax], ids=lambda m: m.__name__)   # pchip.jax's are _jax's
def test_examples_run(module):
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0


def test_the_package_is_typed():
    from importlib import resources
    assert (resources.files("pchip") / "py.typed").is_file()
    hints = inspect.get_annotations(pchip.inverse, eval_str=False)
    assert {"x0", "y", "method", "return"} <= set(hints)


# Cross-references: every file, Python name and README section that the docs, the reports and the
# docstrings and comments of the package name must exist.  Placeholders (NAME, *, {...}) and file
# prefixes ('figures/camera_') are read as patterns whose folder must exist.
import ast  # noqa: E402
import importlib  # noqa: E402
import io  # noqa: E402
import re  # noqa: E402
import tokenize  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
_PATH = re.compile(r"(?<![\w/.])((?:pchip|tests|docs|benchmarks|results|notebooks|scripts|book|figures|\.ci)"
                   r"/[\w/.\-*{}]*[\w*}])")
_NAME = re.compile(r"(?<![\w./])~?(pchip(?:\.\w+)+)")
_ROLE = re.compile(r":(?:func|mod|data|class|meth|attr):`~?([\w.]+)`")
_SECTION = re.compile(r"README(?:'s)?,? [\"“']([^\"”']+)[\"”']")
_FILE_SUFFIXES = {"py", "json", "mplstyle", "md", "cpp", "txt"}       # pchip.mplstyle is a file, not a module


def _prose(path):
    """The text of ``path`` that is prose: for Python, its docstrings and comments; else all of it."""
    text = path.read_text()
    if path.suffix != ".py":
        return text
    parts = [t.string for t in tokenize.generate_tokens(io.StringIO(text).readline) if t.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            parts.append(ast.get_docstring(node) or "")
    return "\n".join(parts)


def _path_exists(p):
    if (ROOT / p).exists():
        return True
    placeholder = any(c in p for c in "*{}") or re.search(r"/[A-Z]+[./]|/[A-Z]+$", p) or p.endswith("_")
    return bool(placeholder) and (ROOT / p).parent.exists()


def _name_exists(name, module=None):
    """A dotted name resolves: the longest importable prefix, then attributes; a bare name in ``module``."""
    if not name.startswith("pchip."):
        head = name.split(".")[0]
        if module is not None and (hasattr(module, head) or any(
                isinstance(v, type) and hasattr(v, head) for v in vars(module).values())):   # a method, Sphinx-style
            return True
        try:
            importlib.import_module(head)                                  # the standard library's
        except ImportError:
            return False
        return True
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attribute in parts[i:]:
            if not hasattr(obj, attribute):
                return False
            obj = getattr(obj, attribute)
        return True
    return False


def _documents():
    return (sorted(ROOT.glob("pchip/**/*.py")) + sorted(ROOT.glob("docs/*.md")) + sorted(ROOT.glob("results/*.md"))
            + [ROOT / "README.md", ROOT / "tests" / "README.md", ROOT / "benchmarks" / "README.md"])


def _broken_references(path, text, module=None):
    headings = [line.lstrip("#").strip() for line in (ROOT / "README.md").read_text().splitlines()
                if line.startswith("#")]
    broken = []
    for m in _PATH.finditer(text):
        if not _path_exists(m.group(1).rstrip(".")):
            broken.append(f"{path}: file {m.group(1)}")
    for m in list(_NAME.finditer(text)) + list(_ROLE.finditer(text)):
        name = m.group(1).rstrip(".")
        if "__main__" in name or name.rpartition(".")[2] in _FILE_SUFFIXES or "__mutmut_" in name:
            continue                                  # mutmut's names of mutants (docs/mutation.md) are no code
        if not _name_exists(name, module):
            broken.append(f"{path}: name {name}")
    for m in _SECTION.finditer(text):
        if not any(h.startswith(m.group(1)) for h in headings):
            broken.append(f"{path}: README section {m.group(1)!r}")
    return sorted(set(broken))


def test_every_cross_reference_resolves():
    broken = []
    for path in _documents():
        if not path.exists():
            continue
        rel = path.relative_to(ROOT)
        module = None
        if path.suffix == ".py" and path.name != "__main__.py":
            module = importlib.import_module(".".join(rel.with_suffix("").parts).removesuffix(".__init__"))
        broken += _broken_references(rel, _prose(path), module)
    assert not broken, "references to what does not exist:\n" + "\n".join(broken)


def test_the_cross_reference_check_finds_what_moved():
    import pchip.solver as here
    found = _broken_references("x", 'see ``tests/test_compiled.py``, README "Speed", :func:`_certify`, '
                                    ":mod:`pchip.nothing`, pchip._core.certificate.x_tangent_dd, "
                                    "(see the README, 'Beyond the paper')", here)
    assert len(found) == 6, found
    assert not _broken_references("x", "see ``tests/test_docs.py``, README \"Quick start\", :func:`inverse`, "
                                       "pchip._core.certificate.certify, figures/camera_*.png", here)
