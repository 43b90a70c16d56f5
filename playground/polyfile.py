"""Polygon files: many prisms' floor polygons beside a scene, as GeoJSON (docs/scene-format.md, "polygons").

An imported map holds thousands of polygons. Written into the scene's YAML they make a file of megabytes that
ruamel parses in minutes; as one GeoJSON file beside the scene (``obstacles: [{name: map, polygons:
depot.walls.geojson, height: 1.5}]``) the standard library reads them in milliseconds, and GIS tools open the
file too. Coordinates are metres in the obstacle's frame (the entry's x, y, yaw_deg place them; by default
they are world coordinates), not longitude and latitude: the same use of GeoJSON as the Nav2 route graphs.

The file is a ``FeatureCollection`` whose features' geometries are ``Polygon`` (rings ``[outer, hole, ...]``,
each ``[[x, y], ...]``, closed or not) or ``MultiPolygon``; any other geometry is an error naming the feature.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .fileio import atomic_write

Ring = tuple[tuple[float, float], ...]


class PolygonFileError(ValueError):
    """What is wrong, and where in the file (``features[k]...``)."""


def _ring(raw, where: str) -> Ring:
    if not isinstance(raw, list) or not all(
        isinstance(p, list) and len(p) >= 2 and all(isinstance(v, (int, float)) and math.isfinite(v) for v in p[:2])
        for p in raw
    ):
        raise PolygonFileError(f"{where}: expected a ring [[x, y], ...] of finite numbers")
    pts = [(float(p[0]), float(p[1])) for p in raw]
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts.pop()  # GeoJSON closes its rings
    if len(pts) < 3:
        raise PolygonFileError(f"{where}: expected at least 3 distinct points, got {len(pts)}")
    return tuple(pts)


def read_polygons(path: str | Path) -> list[tuple[Ring, tuple[Ring, ...]]]:
    """The (outer ring, holes) of every polygon in the file, in its order. Raises :class:`PolygonFileError`
    (what is wrong and where) or OSError. Validity (simple rings, holes inside) is the scene loader's check."""
    try:
        data = json.loads(Path(path).read_text())
    except json.JSONDecodeError as e:
        raise PolygonFileError(f"not valid JSON (line {e.lineno}: {e.msg})") from None
    if (
        not isinstance(data, dict)
        or data.get("type") != "FeatureCollection"
        or not isinstance(data.get("features"), list)
    ):
        raise PolygonFileError('expected a GeoJSON {"type": "FeatureCollection", "features": [...]}')
    out = []
    for k, f in enumerate(data["features"]):
        g = f.get("geometry") if isinstance(f, dict) else None
        where = f"features[{k}].geometry"
        if not isinstance(g, dict) or g.get("type") not in ("Polygon", "MultiPolygon"):
            got = g.get("type") if isinstance(g, dict) else type(g).__name__
            raise PolygonFileError(f"{where}: expected a Polygon or MultiPolygon, got {got!r}")
        coords = g.get("coordinates")
        polys = [coords] if g["type"] == "Polygon" else coords
        if not isinstance(polys, list):
            raise PolygonFileError(f"{where}.coordinates: expected a list")
        for j, rings in enumerate(polys):
            w = f"{where}.coordinates" + (f"[{j}]" if g["type"] == "MultiPolygon" else "")
            if not isinstance(rings, list) or not rings:
                raise PolygonFileError(f"{w}: expected rings [outer, hole, ...]")
            out.append((_ring(rings[0], w + "[0]"), tuple(_ring(r, f"{w}[{i}]") for i, r in enumerate(rings[1:], 1))))
    return out


def polygons_text(polygons, decimals: int = 6) -> str:
    """GeoJSON text of (outer, holes) rings, one feature a line; rings closed as GeoJSON wants them."""

    def ring(r) -> str:
        pts = list(r) + [r[0]]
        return "[" + ",".join(f"[{round(float(x), decimals)!r},{round(float(y), decimals)!r}]" for x, y in pts) + "]"

    head = '{"type":"Feature","properties":{"index":%d},"geometry":{"type":"Polygon","coordinates":['
    lines = [
        head.replace("%d", str(i)) + ",".join(ring(r) for r in (outer, *holes)) + "]}}"
        for i, (outer, holes) in enumerate(polygons)
    ]
    return '{"type":"FeatureCollection","features":[\n' + ",\n".join(lines) + "\n]}\n"


def write_polygons(path: str | Path, polygons, decimals: int = 6) -> None:
    """Write (outer, holes) rings as a GeoJSON file, atomically."""
    atomic_write(Path(path), polygons_text(polygons, decimals))
