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
    "a file name too long": lambda d: ("camera", "flythrough", "-o", str(d / ("x" * 300 + ".csv"))),
    "figures into a dangling link": lambda d: (os.symlink(d / "gone", d / "link") or "figures",
                                               "--out", str(d / "link")),
    "camera with a name that is neither a file nor an example": lambda d: ("camera", "nosuch"),
    "render with an unknown option": lambda d: ("render", "--bogus"),
    "camera with an unknown argument": lambda d: ("camera", "flythrough", "extra"),
    "fps 0": lambda d: ("camera", "flythrough", "--fps", "0"),
    "fps abc": lambda d: ("camera", "flythrough", "--fps", "abc"),
}

#: What the one-line error of some refusals must say: the user's path, never a temporary name.
SAYS = {
    "figures into a file": "cannot write into {d}/afile: it is a file, not a folder",
    "reproduce into a file": "cannot write into {d}/afile: it is a file, not a folder",
    "figures below a file": "cannot create the folder {d}/afile/x: not a directory",
    "camera into /proc": "error: cannot write /proc/f.csv: ",
    "camera with a missing key file and a new folder": "cannot read {d}/none.json: no such file",
    "a boolean key time": "keyframe 0 time must be a number, got the boolean true",
    "a file name too long": "name too long",
    "figures into a dangling link": "cannot create the folder {d}/link: it is a symbolic link to nowhere",
    "camera with a name that is neither a file nor an example": "cannot read nosuch: no such file, nor a shipped "
                                                                "example (flythrough, zoom_1e-16_to_1e26)",
    "render with an unknown option": "python -m pchip render: error: unrecognized arguments: --bogus",
    "camera with an unknown argument": "python -m pchip camera: error: unrecognized arguments: extra",
    "fps 0": "argument --fps: expected a positive finite number, got '0'",
    "fps abc": "argument --fps: expected a positive finite number, got 'abc'",
}

#: Refusals whose usage line must be the subcommand's own, not the top-level one.
USAGE = {"render with an unknown option": "usage: python -m pchip render ",
         "camera with an unknown argument": "usage: python -m pchip camera "}


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_refusal_is_one_line(tmp_path, name):
    work = tmp_path / "work"
    work.mkdir()
    args = CASES[name](work)
    before = sorted(p.name for p in work.iterdir())
    out = run(*args, cwd=tmp_path)
    assert out.returncode != 0 and "Traceback" not in out.stderr, out.stderr
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    if out.returncode == 2:               # argparse: its usage (wrapped, continuation lines indented), then one error line
        assert lines[0].startswith("usage: ") and all(line.startswith(" ") for line in lines[1:-1]), out.stderr
        assert ": error: " in lines[-1] and sum(": error: " in line for line in lines) == 1, out.stderr
    else:
        assert len(lines) == 1, out.stderr
    assert "np.float64" not in out.stderr
    after = sorted(p.name for p in work.iterdir())
    assert after == before, f"{name} left {set(after) - set(before)}"
    if name in SAYS:
        assert SAYS[name].format(d=work) in out.stderr, out.stderr
        assert ".tmp" not in out.stderr
    if name in USAGE:
        assert lines[0].startswith(USAGE[name]), out.stderr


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


@pytest.mark.slow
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


def test_special_files_are_written_into_never_replaced(tmp_path):
    """-o into a FIFO (as into /dev/null) writes through it; the FIFO stays a FIFO."""
    import stat
    import threading
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    out = run("camera", "flythrough", "-o", str(fifo), cwd=tmp_path)
    reader.join(timeout=60)
    assert out.returncode == 0, out.stderr
    assert stat.S_ISFIFO(fifo.stat().st_mode) and got and got[0].startswith(b"frame,")


def test_plot_names_are_the_users_and_outputs_are_all_or_nothing(tmp_path):
    out = run("camera", "flythrough", "--plot", str(tmp_path / "my.plot.png"), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["my.plot.pdf", "my.plot.png"]
    work = tmp_path / "work"
    (work / "p.pdf").mkdir(parents=True)                 # the plot's PDF cannot be written
    out = run("camera", "flythrough", "-o", str(work / "new" / "ok.csv"), "--plot", str(work / "p.png"),
              cwd=tmp_path)
    assert out.returncode == 1 and out.stdout == "" and f"cannot write {work / 'p.pdf'}" in out.stderr, out
    assert sorted(p.name for p in work.iterdir()) == ["p.pdf"]          # no CSV, no PNG, no new folder


def test_dash_is_standard_output_and_a_closed_one_is_one_line(tmp_path):
    out = run("camera", "flythrough", "-o", "-", cwd=tmp_path)
    assert out.returncode == 0 and out.stdout.startswith("frame,") and list(tmp_path.iterdir()) == []
    closed = subprocess.run(f"{sys.executable} -m pchip camera flythrough >&-", shell=True, cwd=tmp_path,
                            capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert closed.returncode == 1 and closed.stderr.strip() == "error: standard output is closed: give -o FRAMES.csv"


def test_the_last_frame_is_not_invented(tmp_path):
    path = tmp_path / "short.json"
    path.write_text(json.dumps({"keyframes": [{"time": 0.0, "position": [0, 0, 0], "target": [1, 0, 0]},
                                              {"time": 0.9999999999999, "position": [1, 0, 0], "target": [2, 0, 0]}]}))
    out = run("camera", str(path), "--fps", "1", cwd=tmp_path)
    assert out.returncode == 0 and len(out.stdout.splitlines()) == 2, out.stdout     # header and frame 0


def test_report_writes_both_files_or_neither(tmp_path):
    import shutil
    results = tmp_path / "results"
    results.mkdir()
    for path in (ROOT / "results").glob("*.json"):
        shutil.copy(path, results / path.name)
    (results / "REPORT.md").write_text("old")
    (results / "machine.md").mkdir()
    out = run("report", "--out", str(tmp_path), cwd=tmp_path)
    assert out.returncode == 1 and "machine.md" in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert (results / "REPORT.md").read_text() == "old"


def test_a_missing_extra_is_named_in_one_line(tmp_path):
    """On the library-only route (`pip install .`), a command that needs an extra names it, and
    `import pchip.jax` says which extra brings JAX: the modules stand in as missing here."""
    evaluate = ("import sys; sys.modules['mpmath'] = None; from pchip.cli import main; "
                "sys.exit(main(['evaluate', 'pchip.examples.solvers:bisect20', '--n', '5']))")
    out = subprocess.run([sys.executable, "-c", evaluate], cwd=tmp_path, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 1 and out.stdout == "", out.stderr
    assert out.stderr.strip().splitlines() == ['error: `evaluate` needs the study extra (module mpmath is missing): '
                                              'pip install ".[study]" in the clone, or make']
    jax = "import sys; sys.modules['jax'] = None; import pchip.jax"
    out = subprocess.run([sys.executable, "-c", jax], cwd=tmp_path, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 1 and 'pchip.jax needs JAX (module jax is missing): pip install ".[jax]"' in out.stderr


def test_render_names_the_folder_it_reads(tmp_path):
    """render run outside a checkout reads ./results (its --from): the message gives the whole path."""
    out = run("render", "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert out.returncode == 1 and f"{tmp_path}/results/" in out.stderr and len(out.stderr.splitlines()) == 1
