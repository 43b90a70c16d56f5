"""Where the data lives: the scenes and meshes that ship inside the package, and the user's working folder.

The bundled files are package data, read through :mod:`importlib.resources`, so they are found the same way
from a source checkout, an editable install and an installed wheel. They are never written: a bundled scene
edited in the page is saved into ``./scenes/`` of the working folder (created when needed), and a scene
*name* (``paper_situation_c``, ``suite/door_100``) is looked up there first, then among the bundled scenes.
The package must be installed as files (a wheel or a checkout), not run from inside a zip archive.
"""

from __future__ import annotations

import shutil
from importlib import resources
from pathlib import Path

from .specs import SceneError

SCENE_SUFFIXES = (".yaml", ".yml")
MESH_SUFFIXES = (".glb", ".gltf", ".stl", ".obj", ".ply")
DEFAULT_SCENE = "paper_situation_c"


def package_dir() -> Path:
    """The installed package's own folder (bundled data sits below it)."""
    return Path(str(resources.files("playground")))


def bundled_scenes_dir() -> Path:
    return package_dir() / "scenes"


def bundled_assets_dir() -> Path:
    return package_dir() / "assets"


def user_scenes_dir() -> Path:
    """``./scenes`` of the working folder: where edited bundled scenes and new scenes are saved."""
    return Path.cwd() / "scenes"


def is_bundled(path: str | Path) -> bool:
    """Whether a file lies inside the installed package (and so must not be written)."""
    try:
        Path(path).resolve().relative_to(package_dir().resolve())
        return True
    except ValueError:
        return False


def save_folder_for(path: str | Path) -> Path:
    """Where a scene opened from ``path`` is saved: its own folder, or for a bundled scene the same relative
    folder under ``./scenes/`` of the working folder."""
    path = Path(path).resolve()
    if not is_bundled(path):
        return path.parent
    try:
        rel = path.parent.relative_to(bundled_scenes_dir().resolve())
    except ValueError:
        rel = Path()
    return user_scenes_dir() / rel


def bundled_scene_names() -> list[str]:
    """Every bundled scene by name: its path below the scenes folder, without the suffix (``suite/door_100``)."""
    root = bundled_scenes_dir()
    return sorted(
        p.relative_to(root).with_suffix("").as_posix()
        for p in root.rglob("*")
        if p.suffix in SCENE_SUFFIXES and p.is_file()
    )


def scene_candidates(name: str | Path) -> list[Path]:
    """Where ``playground run NAME`` looks, in order: the path as given; ``./scenes/NAME.yaml``; the bundled
    ``NAME.yaml`` (a name may include folders, ``suite/door_100``, and may end in .yaml)."""
    p = Path(name).expanduser()
    out = [p]
    if p.is_absolute():
        return out
    stems = [p] if p.suffix in SCENE_SUFFIXES else [p.with_name(p.name + s) for s in SCENE_SUFFIXES]
    for folder in (user_scenes_dir(), bundled_scenes_dir()):
        out += [folder / s for s in stems]
    # a path written as in the source checkout (scenes/paper_situation_c.yaml) names a bundled scene too
    if p.parts and p.parts[0] == "scenes" and len(p.parts) > 1:
        out += [bundled_scenes_dir().joinpath(*s.parts[1:]) for s in stems]
    return out


def find_scene(name: str | Path) -> Path:
    """A scene file by path or by bundled name; :class:`SceneError` naming the places looked at if none."""
    cands = scene_candidates(name)
    for c in cands:
        if c.is_file():
            return c
    shown = ", ".join(str(c) for c in dict.fromkeys(cands))
    raise SceneError(name, "", f"file not found (looked at: {shown}; `playground scenes` lists the bundled scenes)")


def default_scene_path() -> Path:
    return bundled_scenes_dir() / f"{DEFAULT_SCENE}.yaml"


def copy_bundled_scenes(dest: str | Path) -> list[Path]:
    """Copy every bundled scene into ``dest`` (keeping sub-folders); files already there are left alone.
    Returns the files written."""
    dest = Path(dest)
    written = []
    for name in bundled_scene_names():
        src = bundled_scenes_dir() / f"{name}.yaml"
        out = dest / f"{name}.yaml"
        if out.exists():
            continue
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, out)
        written.append(out)
    return written


def list_assets() -> list[str]:
    """The bundled mesh files (file names), offered by the editor's "add mesh"."""
    d = bundled_assets_dir()
    if not d.is_dir():
        return []
    return sorted(p.name for p in d.iterdir() if p.suffix.lower() in MESH_SUFFIXES and p.is_file())
