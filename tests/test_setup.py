"""The two installation routes name the same packages and versions."""
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _normalise(spec):
    spec = spec.replace(" ", "")
    name = re.match(r"[A-Za-z0-9_.\-]+", spec).group(0)
    return name.lower(), spec[len(name):]


def test_environment_yml_matches_pyproject():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    wanted = {_normalise(s) for s in project["dependencies"] + extras["study"] + extras["test"]}
    # The jax and symbolic extras are parts of the study extra.
    assert set(extras["jax"]) | set(extras["symbolic"]) <= set(extras["study"])
    conda = set()
    in_pip = in_dependencies = False
    for line in (ROOT / "environment.yml").read_text().splitlines():
        stripped = line.split("#")[0].strip()
        if stripped == "dependencies:":
            in_dependencies = True
            continue
        if not in_dependencies:
            continue
        if stripped == "- pip:":
            in_pip = True
            continue
        if in_pip or not stripped.startswith("- "):
            continue
        name, version = _normalise(stripped[2:])
        if name not in ("python", "pip"):
            conda.add((name, version))
    assert conda == wanted
    assert '-e ".[study,test]"' in (ROOT / "environment.yml").read_text().split("pip:")[-1]


def test_ci_runs_make_test():
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    assert "make reproduce" in readme and "make test" in readme
