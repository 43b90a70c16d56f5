"""Shared test fixtures and paths.

Bundled scenes and meshes are read where the installed package has them (``playground.resources``), so the
same tests run against a checkout, an editable install or a wheel; the repository's own files (docs) are
found from this folder.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from playground.resources import bundled_assets_dir, bundled_scenes_dir

REPO_ROOT = Path(__file__).resolve().parent.parent
SCENES = bundled_scenes_dir()
ASSETS = bundled_assets_dir()


@pytest.fixture
def scenes_dir() -> Path:
    """The bundled scenes' folder (read only: tests that save write into ``tmp_path``)."""
    return SCENES


@pytest.fixture
def in_tmp_cwd(tmp_path, monkeypatch) -> Path:
    """Run the test from an empty temporary working folder (where ``./scenes/`` saves go)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path
