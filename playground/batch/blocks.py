"""Building blocks of generated scenes: the suite's two LRFs, boxes, meshes, corridor walls, the base scene
mapping (its robots come from :mod:`playground.robots`), and :class:`SceneDraft` (a mapping in the scene
format, docs/scene-format.md, plus the comment above it) with its YAML text and :func:`write_scenes`.

The text is written by the package's one YAML writer (:func:`playground.fileio.dump_yaml`) in the layout of
the paper scenes: the comment on top, the small mappings and every obstacle on one line (flow style).
Geometry (docs/method.md §1.2, §11): x forward along the passage, y left; walls are 0.1 m boxes, 1.5 m tall.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.scalarstring import FoldedScalarString

from ..fileio import atomic_write, dump_yaml
from ..robots import ROBOTS
from ..scene import loads_scene

SENSORS = [
    {"name": "base", "height": 0.23, "range": 4.0, "fov_deg": 240, "resolution_deg": 0.5, "noise_std": 0.0},
    {"name": "arms", "height": 0.60, "range": 4.0, "fov_deg": 240, "resolution_deg": 0.5, "noise_std": 0.0},
]
WALL_T = 0.1  # wall thickness (m)
WALL_H = 1.5  # wall height (m)
TEXT_WIDTH = 108  # the comment's lines ("# " before them) and a long text's lines (indented) are wrapped here
LINE_WIDTH = 120  # a text longer than a line is written as a folded block (``>-``), one line per wrapped line


def rounded(value: float, decimals: int = 3) -> float:
    """Round for the file (so the text is short and the same on every machine; never -0.0)."""
    value = round(float(value), decimals)
    return 0.0 if value == 0 else value


def box(
    name: str, sx: float, sy: float, sz: float, x: float, y: float, z_min: float = 0.0, yaw_deg: float = 0.0
) -> dict[str, Any]:
    obstacle: dict[str, Any] = {
        "name": name,
        "box": [rounded(sx), rounded(sy), rounded(sz)],
        "x": rounded(x),
        "y": rounded(y),
    }
    if z_min:
        obstacle["z_min"] = rounded(z_min)
    if yaw_deg:
        obstacle["yaw_deg"] = rounded(yaw_deg, 1)
    return obstacle


def mesh(name: str, asset: str, x: float, y: float, yaw_deg: float = 0.0) -> dict[str, Any]:
    obstacle: dict[str, Any] = {"name": name, "mesh": asset, "x": rounded(x), "y": rounded(y)}
    if yaw_deg:
        obstacle["yaw_deg"] = rounded(yaw_deg, 1)
    return obstacle


def corridor_walls(width: float, x0: float, x1: float, prefix: str = "wall") -> list[dict[str, Any]]:
    """Two walls whose inner faces are at y = ±width/2, from x0 to x1."""
    cx, length = (x0 + x1) / 2, x1 - x0
    off = width / 2 + WALL_T / 2
    return [
        box(f"{prefix}_left", length, WALL_T, WALL_H, cx, off),
        box(f"{prefix}_right", length, WALL_T, WALL_H, cx, -off),
    ]


def base_scene(
    name: str,
    description: str,
    expect: str,
    robot: str,
    goal_x: float,
    obstacles: list,
    model: str = "by_height",
    max_time: float = 40.0,
    goal_y: float = 0.0,
) -> dict[str, Any]:
    """A scene mapping, in file order: the suite's robot ``robot`` ("long", "short", "low") at the origin
    facing +x, the goal at (goal_x, goal_y), the two LRFs, d_s = d_r = 0.2 m."""
    parts = ROBOTS[robot]
    return {
        "expect": expect,
        "name": name,
        "description": description,
        "robot": {
            "start": {"x": 0.0, "y": 0.0, "yaw_deg": 0.0},
            "goal": {"x": rounded(goal_x), "y": rounded(goal_y)},
            **{k: dict(v) for k, v in parts.items()},
            "limits": {"v_max": 0.5, "v_min": 0.0, "omega_max": 1.0, "omega_min": 0.0},
        },
        "sensors": [dict(s) for s in SENSORS],
        "controller": {"model": model, "d_s": 0.2, "d_r": 0.2},
        "sim": {"dt": 0.05, "max_time": rounded(max_time, 1), "goal_tolerance": 0.1, "seed": 0},
        "obstacles": obstacles,
    }


# ----------------------------------------------------------------------------------------------
# The file text


def _flow(value: Any) -> Any:
    """``value`` with every mapping and list in it in flow style (on one line)."""
    if isinstance(value, dict):
        node: Any = CommentedMap((k, _flow(v)) for k, v in value.items())
    elif isinstance(value, list):
        node = CommentedSeq(_flow(v) for v in value)
    else:
        return value
    node.fa.set_flow_style()
    return node


def _folded(text: str) -> Any:
    """``text`` as a folded block scalar wrapped at word boundaries, or as it is when folding would change it
    (it loads back as the same string)."""
    lines = textwrap.wrap(text, TEXT_WIDTH, break_long_words=False, break_on_hyphens=False)
    if len(lines) < 2 or " ".join(lines) != text:
        return text
    folded = FoldedScalarString(text)
    folded.fold_pos = [sum(len(line) + 1 for line in lines[: i + 1]) - 1 for i in range(len(lines) - 1)]
    return folded


def scene_yaml(data: dict[str, Any], comment: str = "") -> str:
    """The YAML text of a scene mapping: ``comment`` on top (wrapped), ``robot`` as a block of one-line
    mappings, every list as a block of one-line items, the other small mappings on one line, a text too long
    for one line as a folded block."""
    document = CommentedMap()
    for key, value in data.items():
        if isinstance(value, str) and len(f"{key}: {value}") > LINE_WIDTH:
            document[key] = _folded(value)
        elif key == "robot" and isinstance(value, dict):
            document[key] = CommentedMap((k, _flow(v)) for k, v in value.items())
        elif isinstance(value, list):
            document[key] = CommentedSeq(_flow(v) for v in value)
            if not value:
                document[key].fa.set_flow_style()  # obstacles: []
        else:
            document[key] = _flow(value)
    lines = [
        wrapped
        for paragraph in comment.strip().splitlines()
        for wrapped in (textwrap.wrap(paragraph, TEXT_WIDTH) or [""])
    ]
    if lines:
        document.yaml_set_start_comment("\n".join(lines))
    return dump_yaml(document)


@dataclass
class SceneDraft:
    family: str
    data: dict[str, Any]  # the scene mapping, in file order
    comment: str  # the lines written above it (without '#')

    @property
    def expect(self) -> str:
        return self.data["expect"]

    def text(self) -> str:
        return scene_yaml(self.data, self.comment)


def write_scenes(drafts: list[tuple[str, SceneDraft]], out_dir: Path) -> list[Path]:
    """Write each ``(file name, draft)`` into ``out_dir`` (atomically), after checking that it validates."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for file_name, draft in drafts:
        text = draft.text()
        loads_scene(text, file_name, base_dir=out_dir)  # never write a scene that does not validate
        path = out_dir / file_name
        atomic_write(path, text)
        paths.append(path)
    return paths
