"""Every refusal a new user met on the command line: one line on stderr, a non-zero exit, nothing left behind."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FLY = ROOT / "pchip" / "examples" / "flythrough.json"


def run(*args, cwd):
    return subprocess.run([sys.executable, "-m", "pchip", *args], cwd=cwd, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def keys(folder, **first):
    path = folder / "keys.json"
    frames = [{"time": 0.0, "position": [0, 0, 0], "target": [1, 0, 0]},
              {"time": 1.0, "position": [1, 0, 0], "target": [2, 0, 0]}]
    frames[0].update(first)
    path.write_text(json.dumps({"keyframes": frames}).replace('"TIME"', "1e400"))
    return path


CASES = {
    "fps far too high": lambda d: ("camera", str(FLY), "--fps", "1e8", "-o", str(d / "f.csv")),
    "fps 1e9": lambda d: ("camera", str(FLY), "--fps", "1e9"),
    "output is a folder": lambda d: ("camera", str(FLY), "-o", str(d)),
    "plot into a folder named .png": lambda d: (d.joinpath("p.png").mkdir() or "camera", str(FLY),
                                                "-o", str(d / "f.csv"), "--plot", str(d / "p.png")),
    "key time 1e400": lambda d: ("camera", str(keys(d, time="TIME"))),
    "equal key times": lambda d: ("camera", str(keys(d, time=1.0))),
    "shard batch 0": lambda d: ("shard", "--batch", "0"),
    "report without results": lambda d: ("report", "--out", str(d)),
    "figures into a file": lambda d: (d.joinpath("afile").write_text("x") and "figures", "--out", str(d / "afile")),
    "reproduce into a file": lambda d: (d.joinpath("afile").write_text("x") and "reproduce", "--quick",
                                        "--out", str(d / "afile")),
    "figures below a file": lambda d: (d.joinpath("afile").write_text("x") and "figures",
                                       "--out", str(d / "afile" / "x")),
    "camera into /proc": lambda d: ("camera", "flythrough", "-o", "/proc/f.csv"),
    "camera with a missing key file and a new folder": lambda d: ("camera", str(d / "none.json"),
                                                                  "-o", str(d / "new" / "f.csv")),
    "a boolean key time": lambda d: ("camera", str(keys(d, time=True))),
}

#: What the one-line error of some refusals must say: the user's path, never a temporary name.
SAYS = {
    "figures into a file": "cannot write into {d}/afile: it is a file, not a folder",
    "reproduce into a file": "cannot write into {d}/afile: it is a file, not a folder",
    "figures below a file": "cannot create the folder {d}/afile/x: not a directory",
    "camera into /proc": "error: cannot write /proc/f.csv: ",
    "camera with a missing key file and a new folder": "cannot read {d}/none.json: no such file",
    "a boolean key time": "keyframe 0 time must be a number, got the boolean true",
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_refusal_is_one_line(tmp_path, name):
    work = tmp_path / "work"
    work.mkdir()
    args = CASES[name](work)
    before = sorted(p.name for p in work.iterdir())
    out = run(*args, cwd=tmp_path)
    assert out.returncode != 0 and "Traceback" not in out.stderr, out.stderr
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 or out.returncode == 2, out.stderr        # argparse adds its usage line
    assert "np.float64" not in out.stderr
    after = sorted(p.name for p in work.iterdir())
    assert after == before, f"{name} left {set(after) - set(before)}"
    if name in SAYS:
        assert SAYS[name].format(d=work) in out.stderr, out.stderr
        assert ".tmp" not in out.stderr


def test_every_command_creates_the_folders_of_its_outputs(tmp_path):
    """The one rule for output paths: missing folders are created (mkdir -p), by every command."""
    from pchip import cli
    for command in ("reproduce", "figures", "verify"):
        args = cli.build_parser().parse_args([command, "--out", str(tmp_path / command / "deep")])
        cli._prepare_outputs(args)
        assert (tmp_path / command / "deep").is_dir()
    out = run("camera", "flythrough", "-o", str(tmp_path / "a" / "b" / "f.csv"), cwd=tmp_path)
    assert out.returncode == 0 and (tmp_path / "a" / "b" / "f.csv").read_text().startswith("frame,"), out.stderr


def test_the_camera_warns_when_frame_times_collide(tmp_path):
    path = tmp_path / "far.json"
    path.write_text(json.dumps({"keyframes": [{"time": 1e15, "position": [0, 0, 0], "target": [1, 0, 0]},
                                              {"time": 1e15 + 1, "position": [1, 0, 0], "target": [2, 0, 0]}]}))
    out = run("camera", str(path), cwd=tmp_path)
    warnings = [line for line in out.stderr.splitlines() if line.startswith("warning: ")]
    assert out.returncode == 0 and len(warnings) == 1 and "frame times repeat" in warnings[0], out.stderr
    ok = run("camera", "flythrough", cwd=tmp_path)
    assert ok.returncode == 0 and ok.stderr == ""


def test_a_closed_pipe_and_ctrl_c_are_not_tracebacks(tmp_path):
    head = subprocess.run(f"{sys.executable} -m pchip figures --out {tmp_path} | head -1", shell=True,
                          capture_output=True, text=True, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert "Traceback" not in head.stderr and "BrokenPipe" not in head.stderr
    proc = subprocess.Popen([sys.executable, "-m", "pchip", "reproduce", "--quick", "--no-progress",
                             "--out", str(tmp_path / "run")], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    time.sleep(10)                     # well inside the run (it takes about 40 s)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and err.strip().splitlines()[-1] == "interrupted", err
    out = tmp_path / "run"
    assert not out.exists() or [p.name for p in out.iterdir()] == []       # no staging folder, no output
