"""Scene files: load, validate, override and check an experiment described in YAML.

Loading never half-succeeds: either a :class:`~playground.specs.Scene` comes back or a
:class:`~playground.specs.SceneError` that names the file, the field path and what was expected. Unknown
fields are errors, so a typo never passes silently. The format is described in docs/scene-format.md.

The modules, bottom up: :mod:`.fields` (checks of one value), :mod:`.schema` (the tables: every field, its
default and check), :mod:`.parse` (mapping → Scene, section by section), :mod:`.assets` (where a mesh file
is found), :mod:`.overrides` (``--set``), :mod:`.check` (the geometric check, which builds World and
RobotModel once).
"""

from __future__ import annotations

from pathlib import Path

from ..fileio import parse_yaml, read_scene_mapping, yaml_rt
from ..resources import bundled_scenes_dir, find_scene
from ..specs import (
    DEFAULT_SENSORS,
    EXPECTED_OUTCOMES,
    MODEL_MODES,
    Arms,
    Baggage,
    Body,
    Circle,
    ControllerParams,
    Limits,
    ObstacleSpec,
    Pose2,
    RobotSpec,
    Scene,
    SceneError,
    SensorSpec,
    SimParams,
)
from .assets import asset_candidates, resolve_asset
from .check import check_scene
from .overrides import apply_overrides
from .parse import scene_from_mapping

__all__ = [
    "Arms",
    "Baggage",
    "Body",
    "Circle",
    "ControllerParams",
    "DEFAULT_SENSORS",
    "EXPECTED_OUTCOMES",
    "Limits",
    "MODEL_MODES",
    "ObstacleSpec",
    "Pose2",
    "RobotSpec",
    "Scene",
    "SceneError",
    "SensorSpec",
    "SimParams",
    "apply_overrides",
    "asset_candidates",
    "check_scene",
    "find_scene",
    "load_scene",
    "loads_scene",
    "parse_yaml",
    "read_scene_mapping",
    "resolve_asset",
    "scene_from_mapping",
    "yaml_rt",
]


def load_scene(path: str | Path, overrides: list[str] | None = None, check: bool = True) -> Scene:
    """Read, override (``--set a.b=value``), validate and (``check``) geometry-check a scene file.

    ``path`` is a file, or the name of a bundled scene (``paper_situation_c``, ``suite/door_100``): see
    :func:`playground.resources.find_scene`."""
    path = Path(path)
    if not path.is_file():
        path = find_scene(path)
    raw = read_scene_mapping(path)
    if overrides:
        apply_overrides(raw, overrides, path)
    scene = scene_from_mapping(raw, path, path.parent)
    if check:
        check_scene(scene)
    return scene


def loads_scene(text: str, file: str = "<upload>", base_dir: Path | None = None, check: bool = True) -> Scene:
    """A scene from YAML text; relative mesh paths resolve from ``base_dir`` (default: the bundled scenes)."""
    scene = scene_from_mapping(parse_yaml(text, file), file, base_dir or bundled_scenes_dir())
    if check:
        check_scene(scene)
    return scene
