"""`make lab`: JupyterLab from the lock, opened on notebooks/, with the project's kernel.

The server test runs `make lab`'s own two command lines (read from `make -n lab`) with this
environment's Python: the `ipykernel install` into a temporary prefix instead of .venv, then
JupyterLab on a temporary copy of notebooks/, headless, on a free port with a random token, and
with Jupyter's config, data and runtime folders and IPython's in a temporary folder, so nothing
of the user's home is read or written.  It lists
the notebooks through the REST API, starts the project's kernel, runs the code cells of one
notebook over the kernel's websocket in the Jupyter message protocol (each execute_reply must
say "ok"; a cell that raises must say "error"), and shuts the server down.
"""
import asyncio
import importlib.util
import json
import os
import secrets
import shlex
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
import uuid
from datetime import datetime, timezone
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
#: The quickest notebook (about 2.5 s under nbclient on the 2-core VM; 01: 3, 02: 4, 06: 4).
QUICKEST = ROOT / "notebooks" / "03_symbolic_derivation.ipynb"
HAS_LAB = importlib.util.find_spec("jupyterlab") is not None


def _would_run(*args):
    done = subprocess.run(["make", "-n", "lab", *args], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def _line(lines, words):
    found = [line for line in lines if words in line]
    assert len(found) == 1, f"`make -n lab` has {len(found)} lines with {words!r}:\n" + "\n".join(lines)
    return found[0]


def _kernel_install_line():
    return _line(_would_run(), "-m ipykernel install")


def _kernel():
    """(name, display name) of the kernelspec that `make lab` installs."""
    argv = shlex.split(_kernel_install_line())
    return argv[argv.index("--name") + 1], argv[argv.index("--display-name") + 1]


def test_make_lab_opens_the_notebooks_with_the_project_kernel():
    lines = _would_run()
    install = shlex.split(_kernel_install_line())
    assert install[0] == ".venv/bin/python" and "--sys-prefix" in install   # into .venv, not the home
    name, display = _kernel()
    assert name == "pchip" and "pchip" in display and ".venv" in display
    lab = _line(lines, "-m jupyterlab")
    assert lab.startswith(".venv/bin/python -m jupyterlab") and "--notebook-dir=notebooks" in lab.split()
    assert f"--MappingKernelManager.default_kernel_name={name}" in lab.split()   # a new notebook's kernel
    assert ("--allow-root" in lab.split()) == (os.geteuid() == 0)     # JupyterLab refuses root without it
    assert "--no-browser" not in lab
    headless = _line(_would_run("LAB_OPTS=--no-browser --port=8890"), "-m jupyterlab")
    assert headless.split()[-2:] == ["--no-browser", "--port=8890"]
    assert lines.index(_kernel_install_line()) < lines.index(lab)


def test_the_notebooks_name_the_project_kernel():
    name, display = _kernel()
    for path in NOTEBOOKS:
        spec = nbformat.read(path, as_version=4).metadata.get("kernelspec", {})
        assert (spec.get("name"), spec.get("display_name"), spec.get("language")) == (name, display, "python"), \
            f"{path.name}: kernelspec {spec}"


# --- the server -------------------------------------------------------------------------------

def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Lab:
    """A JupyterLab server of this environment, headless, on a temporary copy of notebooks/."""

    def __init__(self, tmp_path):
        self.home = tmp_path
        self.root = tmp_path / "notebooks"
        shutil.copytree(ROOT / "notebooks", self.root, ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
        self.token = secrets.token_hex(16)
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        prefix = tmp_path / "prefix"
        self.env = {**os.environ,
                    "JUPYTER_CONFIG_DIR": str(tmp_path / "config"), "JUPYTER_DATA_DIR": str(tmp_path / "data"),
                    "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"), "IPYTHONDIR": str(tmp_path / "ipython"),
                    "JUPYTERLAB_SETTINGS_DIR": str(tmp_path / "lab-settings"),
                    "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path / "lab-workspaces"),
                    "JUPYTER_PATH": str(prefix / "share" / "jupyter")}
        # make lab's own kernel installation, into the temporary prefix instead of .venv
        install = shlex.split(_kernel_install_line())
        install = [sys.executable, *install[1:install.index("--sys-prefix")], "--prefix", str(prefix),
                   *install[install.index("--sys-prefix") + 1:]]
        subprocess.run(install, env=self.env, check=True, capture_output=True)
        # make lab's own command line, on the copy, headless, with a port and a token of its own
        lab = shlex.split(_line(_would_run(), "-m jupyterlab"))
        lab = [sys.executable, *[f"--notebook-dir={self.root}" if a == "--notebook-dir=notebooks" else a for a in lab[1:]]]
        self.log = open(tmp_path / "lab.log", "w+")
        self.process = subprocess.Popen(
            [*lab, "--no-browser", "--ServerApp.open_browser=False", f"--port={self.port}", "--ServerApp.port_retries=0",
             "--ServerApp.ip=127.0.0.1", f"--IdentityProvider.token={self.token}"],
            cwd=tmp_path, env=self.env, stdout=self.log, stderr=subprocess.STDOUT)

    def output(self):
        self.log.flush()
        self.log.seek(0)
        return self.log.read()[-4000:]

    def request(self, method, path, body=None, timeout=30):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.url + path, data=data, method=method,
                                     headers={"Authorization": f"token {self.token}",
                                              "Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as answer:
                text = answer.read()
                return answer.status, json.loads(text) if text else None
        except urllib.error.HTTPError as error:   # an answer, but not 2xx: fail with what the server says
            raise AssertionError(f"{method} {path}: HTTP {error.code}: {error.read()[:300]!r}\n{self.output()}")

    def wait_until_up(self, limit=120):
        deadline = time.monotonic() + limit
        while time.monotonic() < deadline:
            assert self.process.poll() is None, f"JupyterLab exited ({self.process.returncode}):\n{self.output()}"
            try:
                return self.request("GET", "/api/status", timeout=5)[1]
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                time.sleep(0.25)
        pytest.fail(f"JupyterLab did not answer /api/status in {limit} s:\n{self.output()}")

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()


def _message(session, msg_type, content, channel="shell"):
    return {"header": {"msg_id": uuid.uuid4().hex, "session": session, "username": "test_lab",
                       "msg_type": msg_type, "version": "5.3", "date": datetime.now(timezone.utc).isoformat()},
            "parent_header": {}, "metadata": {}, "content": content, "channel": channel, "buffers": []}


async def _run_cells(lab, kernel_id, sources, timeout=120):
    """Each source executed in turn over the kernel's websocket: [(its execute_reply's content, its error
    outputs, its printed text), ...]."""
    from tornado.httpclient import HTTPRequest
    from tornado.websocket import websocket_connect

    session = uuid.uuid4().hex
    url = f"ws://127.0.0.1:{lab.port}/api/kernels/{kernel_id}/channels?session_id={session}"
    ws = await websocket_connect(HTTPRequest(url, headers={"Authorization": f"token {lab.token}"}))

    async def reply_to(request):
        # The reply comes on the shell channel, the outputs on iopub, in no fixed order between the
        # two: the request is done when both its reply and iopub's "idle" for it have come.
        await ws.write_message(json.dumps(request))
        errors, printed, reply, idle = [], [], None, False
        while reply is None or not idle:
            text = await asyncio.wait_for(ws.read_message(), timeout)
            assert text is not None, "the kernel's websocket closed"
            msg = json.loads(text)
            if msg["parent_header"].get("msg_id") != request["header"]["msg_id"]:
                continue
            if msg["channel"] == "iopub" and msg["msg_type"] == "error":
                errors.append(msg["content"])
            if msg["channel"] == "iopub" and msg["msg_type"] == "stream":
                printed.append(msg["content"]["text"])
            if msg["channel"] == "iopub" and msg["msg_type"] == "status":
                idle = msg["content"]["execution_state"] == "idle"
            if msg["channel"] == "shell" and msg["msg_type"].endswith("_reply"):
                reply = msg["content"]
        return reply, errors, "".join(printed)
    try:
        info, _, _ = await reply_to(_message(session, "kernel_info_request", {}))
        assert info["status"] == "ok" and info["language_info"]["name"] == "python"
        replies = []
        for source in sources:
            replies.append(await reply_to(_message(session, "execute_request", {
                "code": source, "silent": False, "store_history": True, "user_expressions": {},
                "allow_stdin": False, "stop_on_error": True})))
        return replies
    finally:
        ws.close()


@pytest.mark.skipif(not HAS_LAB, reason="JupyterLab (the lab extra, in requirements.lock) is not installed")
def test_jupyterlab_serves_and_runs_a_notebook_with_the_project_kernel(tmp_path):
    kernel, display = _kernel()
    lab = Lab(tmp_path)
    try:
        status = lab.wait_until_up()
        assert "started" in status
        # the notebooks, every one
        _, listing = lab.request("GET", "/api/contents")
        assert sorted(item["name"] for item in listing["content"] if item["type"] == "notebook") \
            == [p.name for p in NOTEBOOKS]
        # the project's kernel, as the notebooks name it
        _, specs = lab.request("GET", "/api/kernelspecs")
        assert specs["kernelspecs"][kernel]["spec"]["display_name"] == display and specs["default"] == kernel
        # one notebook's code cells, in the kernel the notebook names, from the notebook's folder
        nb = nbformat.read(lab.root / QUICKEST.name, as_version=4)
        assert nb.metadata.kernelspec.name == kernel
        _, started = lab.request("POST", "/api/kernels", {"name": nb.metadata.kernelspec.name, "path": ""})
        assert started["name"] == kernel
        cells = [cell.source for cell in nb.cells if cell.cell_type == "code"]
        probe = "import os, sys\nprint(sys.executable, os.getcwd(), sep='\\n')"
        replies = asyncio.run(_run_cells(lab, started["id"], cells + [probe, "1 / 0"]))
        for i, (reply, errors, _) in enumerate(replies[:-1]):
            assert reply["status"] == "ok" and not errors, f"{QUICKEST.name}, code cell {i}: {reply} {errors}"
        # the kernel is this environment's Python, in the notebooks' folder
        assert replies[-2][2].splitlines() == [sys.executable, str(lab.root)]
        # a cell that raises is an error (the check can fail)
        reply, errors, _ = replies[-1]
        assert reply["status"] == "error" and reply["ename"] == "ZeroDivisionError"
        assert [e["ename"] for e in errors] == ["ZeroDivisionError"]
        _, kernels = lab.request("GET", "/api/kernels")
        assert [k["id"] for k in kernels] == [started["id"]]
        # stopped through the API, the server exits
        lab.request("POST", "/api/shutdown")
        assert lab.process.wait(timeout=60) == 0, lab.output()
    finally:
        lab.stop()
