"""The package works when installed from its wheel, not only from the checkout: bundled scenes and meshes are
package data, and nothing is looked for in the source tree.

The wheel is built from this checkout, installed with its dependencies into a fresh virtual environment, and
run from an empty folder: ``playground run paper_situation_c --json`` and ``playground serve`` (the page must
answer). pip takes the dependencies from its cache when the test extra was installed on the same machine.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.request
import venv
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.slow


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> tuple[Path, Path]:
    """(the virtual environment's bin folder, an empty working folder)."""
    root = tmp_path_factory.mktemp("install")
    wheels = root / "wheels"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(REPO_ROOT)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = wheels.glob("fpm_playground-*.whl")
    env_dir = root / "venv"
    venv.EnvBuilder(with_pip=True, clear=True).create(env_dir)
    bin_dir = env_dir / "bin"
    # without PYTHONPATH: a checkout on it (with its fpm_playground.egg-info) would count as installed already
    inst = subprocess.run(
        [str(bin_dir / "python"), "-m", "pip", "install", "-q", f"{wheel}[web]"],
        capture_output=True,
        text=True,
        timeout=900,
        env=_clean_env(),
    )
    assert inst.returncode == 0, inst.stderr
    work = root / "empty"
    work.mkdir()
    return bin_dir, work


def _clean_env(cache: Path | None = None) -> dict:
    """The environment without the checkout on the path; ``cache``: the user's cache folder (XDG_CACHE_HOME),
    where the compiled kernels go (a fresh one: the first run compiles)."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "NUMBA_CACHE_DIR")}
    if cache is not None:
        env["XDG_CACHE_HOME"] = str(cache)
    return env


def test_the_wheel_holds_the_scenes_and_runs_one_by_name(installed):
    bin_dir, work = installed
    where = subprocess.run(
        [str(bin_dir / "python"), "-c", "import playground, sys; print(playground.__file__)"],
        capture_output=True,
        text=True,
        cwd=work,
        env=_clean_env(),
        timeout=60,
    )
    assert where.returncode == 0, where.stderr
    assert str(bin_dir.parent) in where.stdout, f"imported the checkout, not the wheel: {where.stdout}"
    cache = work.parent / "user-cache"
    p = subprocess.run(
        [str(bin_dir / "playground"), "run", "paper_situation_c", "--json"],
        capture_output=True,
        text=True,
        cwd=work,
        env=_clean_env(cache),
        timeout=300,
    )
    assert p.returncode == 0, p.stderr
    m = json.loads(p.stdout)
    assert m["scene"] == "Paper situation C" and m["status"] == "reached"
    compiled = os.environ.get("FPM_PLAYGROUND_KERNELS", "compiled") == "compiled"
    if compiled:  # the first run after the install says, in one line, that it compiles into the user's cache
        said = [ln for ln in p.stderr.splitlines() if "compiling the numba kernels" in ln]
        assert len(said) == 1 and str(cache / "fpm-playground" / "numba") in said[0], p.stderr
    # a mesh scene: the meshes ship too
    q = subprocess.run(
        [str(bin_dir / "playground"), "run", "suite/mesh_table_side", "--json", "--set", "sim.max_time=1"],
        capture_output=True,
        text=True,
        cwd=work,
        env=_clean_env(cache),
        timeout=300,
    )
    assert q.returncode == 0, q.stderr
    assert "compiling" not in q.stderr  # the second loads them from the cache
    names = subprocess.run(
        [str(bin_dir / "playground"), "scenes"], capture_output=True, text=True, cwd=work, env=_clean_env(), timeout=60
    ).stdout.split()
    assert "suite/door_100" in names and len(names) >= 40
    assert list(work.iterdir()) == []  # running writes nothing into the working folder


def test_serve_from_an_empty_folder_answers(installed):
    bin_dir, work = installed
    port = _free_port()
    proc = subprocess.Popen(
        [str(bin_dir / "playground"), "serve", "--port", str(port)],
        cwd=work,
        env=_clean_env(work.parent / "user-cache"),  # the installed kernels' cache: the suite compiles them once
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        deadline = time.monotonic() + 90
        status = None
        while time.monotonic() < deadline and status is None:
            if proc.poll() is not None:
                pytest.fail(f"playground serve exited with {proc.returncode}: {proc.stdout.read()}")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2) as r:
                    status, body = r.status, r.read()
            except OSError:
                time.sleep(0.5)
        assert status == 200, "the page did not answer within 90 s"
        assert b"<html" in body.lower()
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
