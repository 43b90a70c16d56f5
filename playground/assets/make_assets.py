"""Make the bundled mesh obstacles (this folder): ``python playground/assets/make_assets.py``.

Each asset is a few axis-aligned boxes concatenated into one mesh, standing on the floor (z from 0 up, z is
up as trimesh reads the file; no Y-up conversion), centred on the origin in x and y, exported as GLB.
The scene places it with ``x``, ``y``, ``yaw_deg`` and ``scale``.

- ``table.glb``: a 1.6 m (x) x 1.0 m (y) table, top from 0.70 to 0.75 m: above both paper sensors
  (0.23 and 0.60 m), so the LRFs see only its four thin legs (0.05 x 0.05 m, inset 0.10 m under the top).
  Between the legs of a long side: 1.30 m (a 0.6 m body keeps d_s = 0.2 m on both sides with 0.15 m spare);
  between the legs of a short side: 0.70 m.
- ``shelf.glb``: a closed shelf 1.2 m (x) x 0.4 m (y) x 1.5 m; its body (z 0.30–1.50) overhangs a kick plate
  (z 0–0.30) recessed 0.10 m at the front (+y) and 0.05 m at the sides, flush at the back: the LRF at 0.23 m
  sees the 1.1 x 0.3 m kick plate, the one at 0.60 m the 1.2 x 0.4 m body.
"""

from __future__ import annotations

import sys
from pathlib import Path

import trimesh

from playground.fileio import atomic_write

HERE = Path(__file__).resolve().parent

# (name, [(x_min, y_min, z_min), (x_max, y_max, z_max)]) per box
LEG = 0.05
INSET = 0.10  # from the top's edge to the leg's outer face
TOP_X, TOP_Y, TOP_Z0, TOP_Z1 = 1.6, 1.0, 0.70, 0.75


def table_boxes() -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
    hx, hy = TOP_X / 2, TOP_Y / 2
    boxes = [((-hx, -hy, TOP_Z0), (hx, hy, TOP_Z1))]
    for sx in (-1, 1):
        for sy in (-1, 1):
            x_out, y_out = sx * (hx - INSET), sy * (hy - INSET)
            x_in, y_in = x_out - sx * LEG, y_out - sy * LEG
            boxes.append(((min(x_in, x_out), min(y_in, y_out), 0.0), (max(x_in, x_out), max(y_in, y_out), TOP_Z0)))
    return boxes


SHELF_X, SHELF_Y, SHELF_Z = 1.2, 0.4, 1.5
KICK_Z, KICK_FRONT, KICK_SIDE = 0.30, 0.10, 0.05


def shelf_boxes() -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
    hx, hy = SHELF_X / 2, SHELF_Y / 2
    body = ((-hx, -hy, KICK_Z), (hx, hy, SHELF_Z))
    kick = ((-hx + KICK_SIDE, -hy, 0.0), (hx - KICK_SIDE, hy - KICK_FRONT, KICK_Z))
    return [body, kick]


def boxes_mesh(boxes) -> trimesh.Trimesh:
    parts = []
    for lo, hi in boxes:
        extents = [hi[i] - lo[i] for i in range(3)]
        centre = [(hi[i] + lo[i]) / 2 for i in range(3)]
        parts.append(
            trimesh.creation.box(extents=extents, transform=trimesh.transformations.translation_matrix(centre))
        )
    return trimesh.util.concatenate(parts)


def export_atomic(mesh: trimesh.Trimesh, path: Path) -> None:
    atomic_write(path, mesh.export(file_type="glb"))


ASSETS = {"table.glb": table_boxes, "shelf.glb": shelf_boxes}


def main(out_dir: Path = HERE) -> list[Path]:
    out = []
    for name, make in ASSETS.items():
        path = out_dir / name
        mesh = boxes_mesh(make())
        export_atomic(mesh, path)
        b = mesh.bounds
        print(
            f"{path}: {len(mesh.faces)} faces, x {b[0, 0]:.3f}..{b[1, 0]:.3f}, y {b[0, 1]:.3f}..{b[1, 1]:.3f}, "
            f"z {b[0, 2]:.3f}..{b[1, 2]:.3f}"
        )
        out.append(path)
    return out


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
