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


def test_the_lock_file_pins_every_dependency_within_its_range():
    from packaging.requirements import Requirement
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    pins = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert version, f"requirements.lock: {line!r} is not an exact pin"
            pins[name.strip().lower().replace("_", "-")] = version.strip()
    for spec in project["dependencies"] + extras["study"] + extras["test"]:
        req = Requirement(spec)
        name = req.name.lower().replace("_", "-")
        assert name in pins, f"{name} is not in requirements.lock"
        assert req.specifier.contains(pins[name], prereleases=True), f"{name}=={pins[name]} is outside {req.specifier}"
    assert "-r requirements.lock" in (ROOT / "Makefile").read_text()


def test_license_and_citation():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"]["text"] == "MIT"
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    cff = (ROOT / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in cff and f"version: {project['version']}" in cff
    assert "Fridenfalk" in cff and "A Solution to Inverse Interpolation in Computer Graphics" in cff
    assert "CITATION.cff" in (ROOT / "README.md").read_text()
