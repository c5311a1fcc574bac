"""The two installation routes name the same packages and versions."""
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _normalise(spec):
    spec = spec.replace(" ", "")
    name = re.match(r"[A-Za-z0-9_.\-]+", spec).group(0)
    return name.lower(), spec[len(name):]


def test_environment_yml_installs_the_lock():
    """The conda route installs what `make` installs: requirements.lock's exact versions."""
    text = (ROOT / "environment.yml").read_text()
    pip_lines = [line.split("#")[0].strip() for line in text.split("- pip:")[-1].splitlines()]
    assert "- -r requirements.lock" in pip_lines and "- --no-deps -e ." in pip_lines
    conda = [line.strip() for line in text.split("- pip:")[0].split("dependencies:")[-1].splitlines()
             if line.strip().startswith("- ")]
    assert conda == ["- python=3.11", "- pip"]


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
