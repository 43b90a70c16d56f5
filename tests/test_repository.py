"""The repository's habits: ruff-clean and ruff-formatted code, and docs that stand alone (nothing cites a
document outside the repository or an issue number)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".txt"}


def _ruff(*args: str) -> subprocess.CompletedProcess:
    exe = shutil.which("ruff")
    cmd = [exe] if exe else [sys.executable, "-m", "ruff"]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, cwd=REPO_ROOT, timeout=300)


def test_ruff_finds_nothing():
    p = _ruff("check", ".")
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_code_is_ruff_formatted():
    p = _ruff("format", "--check", ".")
    assert p.returncode == 0, p.stdout + p.stderr


def _project_files():
    for top in ("playground", "tests", "docs", "benchmarks", "examples", "README.md"):
        path = REPO_ROOT / top
        files = [path] if path.is_file() else sorted(path.rglob("*"))
        yield from (f for f in files if f.is_file() and f.suffix in TEXT_SUFFIXES and f != Path(__file__))


@pytest.mark.parametrize("pattern", [r"\bSP" + r"EC\b", r"\bissue [0-9]", r"in the workplace"])
def test_no_reference_outside_the_repository(pattern):
    found = [
        f"{f.relative_to(REPO_ROOT)}:{i}"
        for f in _project_files()
        for i, line in enumerate(f.read_text(encoding="utf-8", errors="replace").splitlines(), 1)
        if re.search(pattern, line)
    ]
    assert not found, found
