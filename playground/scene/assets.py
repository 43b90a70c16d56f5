"""Mesh files named in a scene: where a ``mesh:`` path is looked for."""

from __future__ import annotations

from pathlib import Path

from ..resources import bundled_assets_dir, package_dir


def asset_candidates(name: str, base_dir: Path | None) -> list[Path]:
    """Where a mesh path is looked for, in order: as given if absolute; else next to the scene file, in the
    working folder, in the installed package (so ``assets/table.glb`` names a bundled mesh), then among the
    bundled meshes (``table.glb``)."""
    p = Path(name).expanduser()
    if p.is_absolute():
        return [p]
    out = [base_dir.absolute() / p] if base_dir is not None else []
    return out + [Path.cwd() / p, package_dir() / p, bundled_assets_dir() / p]


def resolve_asset(name: str, base_dir: Path | None) -> Path | None:
    """The first of :func:`asset_candidates` that is a file (resolved), or None."""
    for c in asset_candidates(name, base_dir):
        if c.is_file():
            return c.resolve()
    return None
