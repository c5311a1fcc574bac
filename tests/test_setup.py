"""The two installation routes name the same packages and versions."""
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _environment():
    import yaml
    return yaml.safe_load((ROOT / "environment.yml").read_text())


def test_environment_yml_installs_the_lock():
    """The conda route installs what `make` installs: requirements.lock's exact versions."""
    deps = _environment()["dependencies"]
    assert deps[:2] == ["python=3.11", "pip"] and len(deps) == 3
    assert deps[2]["pip"] == ["-r requirements.lock", "-e ."]


def test_environment_yml_pip_list_is_a_requirements_file_pip_accepts(tmp_path):
    """What conda does with the pip: list: it writes it to a requirements file beside environment.yml
    and runs `pip install -r` on it from there.  A dry run resolves every line (no install)."""
    lines = _environment()["dependencies"][2]["pip"]
    (tmp_path / "requirements.lock").symlink_to(ROOT / "requirements.lock")   # `-r` is relative to the file
    requirements = tmp_path / "condaenv.requirements.txt"
    requirements.write_text("\n".join(lines) + "\n")
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--dry-run", "--disable-pip-version-check",
                           "--quiet", "-r", str(requirements)], cwd=ROOT, capture_output=True, text=True)
    errors = [line for line in done.stderr.splitlines() if not line.startswith("WARNING")]
    assert done.returncode == 0, "\n".join(errors)


def _ci_with_make_exiting(tmp_path, status):
    """Run .ci/run with a `make` on PATH that records its arguments and its folder, then exits ``status``."""
    tmp_path = tmp_path / f"make-exits-{status}"
    fake = tmp_path / "bin" / "make"
    fake.parent.mkdir(parents=True)
    fake.write_text(f'#!/bin/sh\necho "$PWD $*" >> "{tmp_path}/calls"\nexit {status}\n')
    fake.chmod(0o755)
    env = {**os.environ, "PATH": f"{fake.parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(["bash", str(ROOT / ".ci" / "run")], cwd=tmp_path, env=env, capture_output=True)
    calls = (tmp_path / "calls").read_text().splitlines() if (tmp_path / "calls").exists() else []
    return done.returncode, calls


def test_ci_runs_make_test_in_the_checkout_and_fails_with_it(tmp_path):
    status, calls = _ci_with_make_exiting(tmp_path, 0)
    assert status == 0 and calls == [f"{ROOT} test"]
    status, _ = _ci_with_make_exiting(tmp_path, 3)
    assert status == 3, ".ci/run must fail when `make test` fails"


def test_the_readme_quick_start_runs_the_two_commands():
    """README's quick start is a shell block whose commands include `make reproduce` and `make test`,
    and both are targets the Makefile can run (make -n: what they would do, nothing done)."""
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Quick start", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [line.split("#")[0].strip() for line in block.splitlines() if line.split("#")[0].strip()]
    assert "make reproduce" in commands and "make test" in commands
    for target in ("reproduce", "test"):
        dry = subprocess.run(["make", "-n", target], cwd=ROOT, capture_output=True, text=True)
        assert dry.returncode == 0, dry.stderr
    assert "-m pytest" in subprocess.run(["make", "-n", "test"], cwd=ROOT, capture_output=True, text=True).stdout


def test_the_lock_file_pins_every_dependency_within_its_range():
    """Every dependency and every extra (study, test, book, lab, ...) is pinned in the lock within its
    range, and `make lock` resolves them all."""
    from packaging.requirements import Requirement
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    pins = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert version, f"requirements.lock: {line!r} is not an exact pin"
            pins[re.sub(r"[-_.]+", "-", name.strip().lower())] = version.strip()
    for spec in project["dependencies"] + [spec for extra in extras.values() for spec in extra]:
        req = Requirement(spec)
        name = re.sub(r"[-_.]+", "-", req.name.lower())
        assert name in pins, f"{name} is not in requirements.lock"
        assert req.specifier.contains(pins[name], prereleases=True), f"{name}=={pins[name]} is outside {req.specifier}"
    makefile = (ROOT / "Makefile").read_text()
    assert "-r requirements.lock" in makefile
    resolved = re.search(r'install .*"\.\[([a-z,]+)\]"', makefile.split("\nlock:")[1]).group(1).split(",")
    covered = {spec for name in resolved for spec in extras[name]}
    for name, specs in extras.items():           # jax and symbolic are within study
        assert set(specs) <= covered, f"`make lock` resolves {resolved}, which leave out the {name} extra"


def test_license_and_citation():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"]["text"] == "MIT"
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    cff = (ROOT / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in cff and f"version: {project['version']}" in cff
    assert "Fridenfalk" in cff and "A Solution to Inverse Interpolation in Computer Graphics" in cff
    assert "CITATION.cff" in (ROOT / "README.md").read_text()


#: Ignored paths that no make target creates (kept out of the clean check).
NOT_MADE_BY_MAKE = {"/.whl/", "/.gl/"}


def test_make_clean_removes_what_make_made(tmp_path):
    """Every path .gitignore names (what the targets leave: .venv, build/, caches, mutants/,
    pchip.egg-info, __pycache__, notebook checkpoints) is gone after `make clean`; the
    tracked files stay."""
    made = []
    for pattern in (ROOT / ".gitignore").read_text().split():
        if pattern in NOT_MADE_BY_MAKE:
            continue
        name = pattern.strip("/").replace("*", "pchip")
        for where in (tmp_path / name, tmp_path / "pchip" / "study" / name):
            (where / "inside").mkdir(parents=True)
            made.append(where)
        if name in ("__pycache__", ".ipynb_checkpoints"):
            continue
        made.pop()                                   # the others are top-level only
        (tmp_path / "pchip" / "study" / name / "inside").rmdir()
        (tmp_path / "pchip" / "study" / name).rmdir()
    (tmp_path / ".ruff_cache" / "x").mkdir(parents=True)
    made.append(tmp_path / ".ruff_cache")
    (tmp_path / "Makefile").write_text((ROOT / "Makefile").read_text())
    (tmp_path / "pchip" / "study" / "kept.py").write_text("")
    out = subprocess.run(["make", "clean"], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert [str(p.relative_to(tmp_path)) for p in made if p.exists()] == []
    assert (tmp_path / "pchip" / "study" / "kept.py").exists() and (tmp_path / "Makefile").exists()
