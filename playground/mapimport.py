"""Import ROS maps: a map_server occupancy map as obstacle polygons, and a Nav2 route graph.

    >>> m = read_ros_map("depot.yaml")              # the map YAML and its PGM/PNG image
    >>> polygons = occupied_polygons(m)             # shapely Polygons in metres, holes kept
    >>> graph = read_route_graph("depot_graph.geojson")
    >>> graph.nodes[0], graph.edges[0]              # {id: (x, y)}, [(id_from, id_to)]

Cell classification follows Nav2's ``nav2_map_server`` (``map_io.cpp``), which agrees with ROS 1's
``map_server`` for 8-bit grey images:

* the pixel's *shade* in [0, 1] is the mean of its R, G, B channels (a grey image has one channel) divided by
  the channel maximum; in ``trinary`` mode the opacity of an image with an alpha channel is averaged in too;
* ``occ = 1 - shade`` (``negate: 0``) or ``occ = shade`` (``negate: 1``);
* ``trinary`` and ``scale``: occupied if ``occ > occupied_thresh``, free if ``occ < free_thresh``, otherwise
  unknown (in ``scale`` mode a pixel that is not fully opaque is unknown; its in-between values, which ROS scales
  to 1..99, count as unknown here and are kept in :attr:`OccupancyMap.values`);
* ``raw``: the cell value is ``round(shade * 255)`` itself (``negate`` is ignored, as in Nav2), an occupancy in
  percent when in 0..100, unknown otherwise; it is classified with the same thresholds on ``value / 100``.

Note that with Nav2's usual ``free_thresh: 0.25`` the grey 205 that map savers write for unknown space has
``occ = 50/255 = 0.196`` and so reads as *free* -- that is what map_server does, and what this module does.

Image row 0 is the top of the map (largest y). The YAML ``origin`` is the pose of the map's lower-left corner;
a non-zero yaw rotates the whole grid counter-clockwise about that corner (note that Nav2's costmaps ignore
the yaw, so such maps are rare).

Polygons (:func:`occupied_polygons`) are the exact union of the occupied cells -- one polygon per 4-connected
group of cells, holes kept -- traced from the grid with vectorised numpy (no union of boxes), then simplified
per polygon within half a cell; a 4000 x 4000 map takes well under a second (``benchmarks/bench_mapimport.py``).

Every bad input raises :class:`MapError`, one line naming the file, the field and what was expected.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
import shapely
from shapely.geometry import Polygon

__all__ = [
    "MapError",
    "OccupancyMap",
    "RouteGraph",
    "read_ros_map",
    "occupied_polygons",
    "polygons_from_mask",
    "read_route_graph",
]

MODES = ("trinary", "scale", "raw")
REQUIRED_FIELDS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")


class MapError(ValueError):
    """A map or route graph that cannot be used; ``str()`` is ``"<file>: <field>: <what was expected>"``."""

    def __init__(self, file: str | Path, field: str, message: str):
        self.file = str(file)
        self.field = field
        self.message = message
        super().__init__(f"{self.file}: {field}: {message}")

    def __reduce__(self):  # pickles whole, e.g. from a worker process to the parent
        return (type(self), (self.file, self.field, self.message))


# ----------------------------------------------------------------------------------------------
# The occupancy map


@dataclass(frozen=True, eq=False)
class OccupancyMap:
    """A map_server map. All arrays are ``(height, width)`` in image orientation: row 0 is the top (max y).

    ``values`` holds the ROS ``OccupancyGrid`` values per cell (int8: -1 unknown, 0 free, 100 occupied, 1..99
    in between for ``scale``/``raw``); ``occupied``, ``free`` and ``unknown`` partition the cells.
    """

    occupied: np.ndarray
    free: np.ndarray
    unknown: np.ndarray
    values: np.ndarray
    resolution_m: float
    origin: tuple[float, float, float]  # x_m, y_m, yaw_rad of the lower-left corner of the map
    mode: str = "trinary"
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.25
    source: str = ""

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` in cells."""
        return self.occupied.shape

    def grid_to_world(self, u: Any, v: Any) -> tuple[np.ndarray, np.ndarray]:
        """World ``(x, y)`` in metres of grid point ``(u, v)``, in cells from the map's lower-left corner.

        The lower-left corner of cell (row ``r``, column ``c``) is ``u = c, v = height - 1 - r``.
        """
        return _grid_to_world(np.asarray(u, float), np.asarray(v, float), self.resolution_m, self.origin)

    def cell_center(self, row: int, col: int) -> tuple[float, float]:
        """World ``(x, y)`` of the centre of cell (``row``, ``col``); row 0 is the top of the map."""
        x, y = self.grid_to_world(col + 0.5, self.shape[0] - row - 0.5)
        return float(x), float(y)

    def polygons(
        self, unknown: Literal["obstacle", "free"] = "obstacle", simplify_m: float | None = None
    ) -> list[Polygon]:
        """Same as :func:`occupied_polygons` on this map."""
        return occupied_polygons(self, unknown, simplify_m)


def _classify(
    shade: np.ndarray, mode: str, negate: bool, occupied_thresh: float, free_thresh: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """map_server's cell value, occupied and free flags for each pixel shade (brightness in [0, 1])."""
    if mode == "raw":
        raw = np.rint(shade * 255.0)
        known = raw <= 100
        values = np.where(known, raw, -1).astype(np.int8)
        return values, known & (raw / 100.0 > occupied_thresh), known & (raw / 100.0 < free_thresh)
    occ = shade if negate else 1.0 - shade
    occupied, free = occ > occupied_thresh, occ < free_thresh
    values = np.full(shade.shape, -1, np.int8)
    if mode == "scale":
        between = ~(occupied | free)
        values[between] = np.rint((occ[between] - free_thresh) / (occupied_thresh - free_thresh) * 100.0)
    values[occupied], values[free] = 100, 0
    return values, occupied, free


def read_ros_map(yaml_path: str | Path) -> OccupancyMap:
    """Read a ROS map_server map: its YAML and the image it names (PGM, PNG, ... via Pillow).

    Required YAML fields: ``image`` (relative to the YAML's folder, or absolute), ``resolution`` (> 0 m/cell),
    ``origin`` ([x, y, yaw]), ``negate`` (0/1), ``occupied_thresh`` and ``free_thresh`` (with
    ``0 <= free_thresh < occupied_thresh <= 1``); optional ``mode`` (``trinary``, the default, ``scale`` or
    ``raw``). A non-zero origin yaw is supported: the grid is rotated about its lower-left corner.
    Raises :class:`MapError` on any bad input.
    """
    path = Path(yaml_path)
    doc = _read_yaml(path)
    for key in REQUIRED_FIELDS:
        if key not in doc:
            raise MapError(path, key, "missing required field")

    image = doc["image"]
    if not isinstance(image, str) or not image.strip():
        raise MapError(path, "image", f"expected the image file name, got {image!r}")
    resolution = _number(path, "resolution", doc["resolution"], "a positive number")
    if not (resolution > 0 and math.isfinite(resolution)):
        raise MapError(path, "resolution", f"expected a positive number, got {doc['resolution']!r}")
    origin = doc["origin"]
    if (
        not isinstance(origin, (list, tuple))
        or len(origin) != 3
        or not all(_is_number(v) and math.isfinite(v) for v in origin)
    ):
        raise MapError(path, "origin", f"expected a list of 3 numbers [x, y, yaw], got {origin!r}")
    negate = doc["negate"]
    if negate not in (0, 1) or not isinstance(negate, (int, bool)):
        raise MapError(path, "negate", f"expected 0 or 1, got {negate!r}")
    occ_th = _number(path, "occupied_thresh", doc["occupied_thresh"], "a number in (0, 1]")
    free_th = _number(path, "free_thresh", doc["free_thresh"], "a number in [0, 1)")
    if not 0.0 <= free_th <= 1.0:
        raise MapError(path, "free_thresh", f"expected a number in [0, 1), got {doc['free_thresh']!r}")
    if not 0.0 <= occ_th <= 1.0:
        raise MapError(path, "occupied_thresh", f"expected a number in (0, 1], got {doc['occupied_thresh']!r}")
    if not free_th < occ_th:
        raise MapError(
            path,
            "free_thresh",
            f"expected 0 <= free_thresh < occupied_thresh <= 1, got free_thresh {free_th!r} "
            f"and occupied_thresh {occ_th!r}",
        )
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise MapError(path, "mode", f"expected one of {', '.join(MODES)}, got {mode!r}")

    image_path = Path(image)
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    total, n_channels, maxval, opaque = _read_image(path, image_path, average_alpha=mode == "trinary")
    # every possible channel sum through map_server's arithmetic once, then a table look-up per pixel
    table = _classify(np.arange(n_channels * maxval + 1) / (n_channels * maxval), mode, bool(negate), occ_th, free_th)
    values, occupied, free = (t[total] for t in table)
    if mode == "scale" and opaque is not None:  # a pixel that is not opaque is unknown
        values[~opaque], occupied[~opaque], free[~opaque] = -1, False, False
    unknown = ~(occupied | free)
    return OccupancyMap(
        occupied=occupied,
        free=free,
        unknown=unknown,
        values=values,
        resolution_m=float(resolution),
        origin=(float(origin[0]), float(origin[1]), float(origin[2])),
        mode=mode,
        negate=bool(negate),
        occupied_thresh=float(occ_th),
        free_thresh=float(free_th),
        source=str(path),
    )


def _read_yaml(path: Path) -> dict:
    from ruamel.yaml import YAML
    from ruamel.yaml.error import YAMLError

    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapError(path, "(file)", "expected a map YAML file, not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise MapError(path, "(file)", f"expected a readable map YAML file ({type(e).__name__}: {e})") from None
    try:
        doc = YAML(typ="safe", pure=True).load(text)
    except YAMLError as e:
        detail = " ".join(str(e).split())
        raise MapError(path, "(file)", f"expected valid YAML ({detail})") from None
    if not isinstance(doc, dict):
        raise MapError(path, "(top level)", f"expected a mapping of map fields, got {type(doc).__name__}")
    return doc


def _read_image(
    yaml_path: Path, image_path: Path, average_alpha: bool
) -> tuple[np.ndarray, int, int, np.ndarray | None]:
    """The image as map_server sees it: ``(channel_sum, n_channels, maxval, opaque)``.

    ``channel_sum`` (int array, ``(height, width)``) adds R, G and B (a grey level counts three times, so grey
    and colour images agree; one channel only without alpha), plus the opacity when ``average_alpha`` (Nav2's
    trinary mode) and the image has an alpha channel; the shade is ``channel_sum / (n_channels * maxval)``.
    ``opaque`` marks fully opaque pixels (None without an alpha channel).
    """
    from PIL import Image, UnidentifiedImageError

    if not image_path.is_file():
        raise MapError(yaml_path, "image", f"expected an image file, not found: {image_path}")
    try:
        with Image.open(image_path) as im:
            im.load()
            return _channel_sum(im, average_alpha)
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as e:
        detail = " ".join(str(e).split()) or type(e).__name__
        raise MapError(
            yaml_path, "image", f"expected a readable PGM/PNG image, {image_path} is not ({detail})"
        ) from None


def _channel_sum(im: Any, average_alpha: bool) -> tuple[np.ndarray, int, int, np.ndarray | None]:
    if im.mode in ("I;16", "I;16B", "I;16L", "I;16N", "I"):  # 16-bit grey
        return np.clip(np.asarray(im, dtype=np.int64), 0, 65535), 1, 65535, None
    if im.mode == "P":
        im = im.convert("RGBA" if "transparency" in im.info else "RGB")
    elif im.mode == "1":
        im = im.convert("L")
    elif im.mode not in ("L", "LA", "RGB", "RGBA"):
        if im.mode == "F":
            raise ValueError("a floating-point image is not a map image")
        im = im.convert("RGBA" if im.has_transparency_data else "RGB")
    a = np.asarray(im)
    if a.ndim == 2:
        return a, 1, 255, None
    colour = a[..., 0].astype(np.int32) * 3 if im.mode == "LA" else a[..., :3].sum(axis=2, dtype=np.int32)
    if im.mode == "RGB":
        return colour, 3, 255, None
    alpha = a[..., -1]
    if average_alpha:
        return colour + alpha, 4, 255, alpha == 255
    return colour, 3, 255, alpha == 255


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(path: Path, field: str, v: Any, expected: str) -> float:
    if not _is_number(v) or not math.isfinite(v):
        raise MapError(path, field, f"expected {expected}, got {v!r}")
    return float(v)


# ----------------------------------------------------------------------------------------------
# Polygons


def occupied_polygons(
    occ_map: OccupancyMap, unknown: Literal["obstacle", "free"] = "obstacle", simplify_m: float | None = None
) -> list[Polygon]:
    """Merge the map's occupied cells into polygons in world coordinates (metres), holes kept.

    ``unknown="obstacle"`` counts unknown cells as occupied, ``"free"`` leaves them out. Outlines are simplified
    (topology preserved) within ``simplify_m``, by default half a cell; ``0`` keeps the exact cell outlines.
    """
    if unknown not in ("obstacle", "free"):
        raise ValueError(f"unknown: expected 'obstacle' or 'free', got {unknown!r}")
    mask = occ_map.occupied | occ_map.unknown if unknown == "obstacle" else occ_map.occupied
    return polygons_from_mask(mask, occ_map.resolution_m, occ_map.origin, simplify_m)


def polygons_from_mask(
    mask: np.ndarray,
    resolution_m: float = 1.0,
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
    simplify_m: float | None = None,
) -> list[Polygon]:
    """Polygons covering the True cells of a boolean ``(height, width)`` mask (row 0 at the top).

    The result is the union of the cells, found by tracing the outlines of the mask (vectorised, see
    :func:`_outline_rings`) in exact integer cell coordinates: one polygon per 4-connected group of cells, holes
    kept, cells that touch only at a corner in separate polygons (or a hole touching its shell at that corner),
    so every polygon is valid. Each polygon is then simplified on its own (``shapely.simplify`` with
    ``preserve_topology=True``, tolerance ``simplify_m``, by default half a cell; ``0`` keeps the exact
    outline, which has no collinear vertices), so two polygons that touch may overlap by up to the tolerance
    afterwards, and placed in the world with ``resolution_m`` and ``origin`` (x, y, yaw of the lower-left
    corner). Polygons with no area are dropped.
    """
    mask = np.asarray(mask, dtype=bool)
    if mask.ndim != 2:
        raise ValueError(f"mask: expected a 2-D array, got shape {mask.shape}")
    if not resolution_m > 0:
        raise ValueError(f"resolution_m: expected a positive number, got {resolution_m!r}")
    tolerance = 0.5 if simplify_m is None else float(simplify_m) / resolution_m
    if not tolerance >= 0:
        raise ValueError(f"simplify_m: expected a number >= 0, got {simplify_m!r}")
    polys = _assemble_polygons(*_outline_rings(mask))
    if tolerance > 0:
        complex_ = shapely.get_num_coordinates(polys) > 5  # a rectangle stays as it is
        polys[complex_] = shapely.simplify(polys[complex_], tolerance, preserve_topology=True)
    polys = polys[~shapely.is_empty(polys) & (shapely.area(polys) > 0)]
    polys = shapely.transform(
        polys, lambda uv: np.column_stack(_grid_to_world(uv[:, 0], uv[:, 1], resolution_m, origin))
    )
    return list(polys)


def _assemble_polygons(xy: np.ndarray, ring_of_vertex: np.ndarray, n_rings: int) -> np.ndarray:
    """Polygons from the rings of :func:`_outline_rings`: each anticlockwise ring is a shell, each clockwise
    ring a hole of the smallest shell around it."""
    if n_rings == 0:
        return np.empty(0, dtype=object)
    starts = np.flatnonzero(np.r_[True, ring_of_vertex[1:] != ring_of_vertex[:-1]])
    following = np.arange(1, len(xy) + 1)
    following[np.r_[starts[1:] - 1, len(xy) - 1]] = starts  # each vertex's successor along its ring
    x, y = xy[:, 0], xy[:, 1]
    area2 = np.add.reduceat(x * y[following] - x[following] * y, starts)  # twice the signed area
    shell = area2 > 0
    shell_ids, hole_ids = np.flatnonzero(shell), np.flatnonzero(~shell)
    rings = shapely.linearrings(xy, indices=ring_of_vertex)
    parent = np.full(n_rings, -1, np.int64)
    parent[shell_ids] = shell_ids
    if len(hole_ids):
        # the centre of the cell on the left of (inside the occupied side of) each hole's first edge
        first = starts[hole_ids]
        step = np.sign(xy[following[first]] - xy[first])
        inside = xy[first] + 0.5 * (step + np.column_stack([-step[:, 1], step[:, 0]]))
        tree = shapely.STRtree(shapely.polygons(rings[shell_ids]))
        hole_at, shell_at = tree.query(shapely.points(inside), predicate="within")
        order = np.lexsort((area2[shell_ids[shell_at]], hole_at))  # per hole, the smallest shell first
        hole_at, shell_at = hole_at[order], shell_at[order]
        first_of_hole = np.r_[True, hole_at[1:] != hole_at[:-1]]
        parent[hole_ids[hole_at[first_of_hole]]] = shell_ids[shell_at[first_of_hole]]
    ring_ids = np.flatnonzero(parent >= 0)
    ring_ids = ring_ids[np.lexsort((~shell[ring_ids], parent[ring_ids]))]  # each shell, then its holes
    poly_index = np.unique(parent[ring_ids], return_inverse=True)[1]
    return shapely.polygons(rings[ring_ids], indices=poly_index)


# Grid vertices see four cells around them; their occupancy as bits: SW 1, SE 2, NW 4, NE 8 (y up).
_CODES = np.arange(16)
_SW, _SE, _NW, _NE = ((_CODES >> b) & 1 > 0 for b in range(4))
# Outline edges leaving a vertex, with the occupied cells on their left, along E, N, W, S (anticlockwise order)
_OUT = np.stack([_NE & ~_SE, _NW & ~_NE, _SW & ~_NW, _SE & ~_SW], axis=1)
_SADDLE = (_CODES == 6) | (_CODES == 9)  # two diagonal cells occupied
_CORNER = ~np.isin(_CODES, (0, 3, 5, 10, 12, 15))  # the outline turns (or meets itself) here


def _outline_rings(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The outlines of the True cells: ``(xy, ring_of_vertex, n_rings)``.

    ``xy`` (int64, ``(n, 2)``) holds the corner vertices of every ring, ring after ring, in cell units with y up
    from the bottom edge of the map; ``ring_of_vertex`` numbers the rings 0..n_rings-1 (non-decreasing). Rings run
    with the True cells on their left: outer outlines anticlockwise, holes clockwise, and none repeats a vertex.

    Vectorised: each corner vertex of the outline (where it turns) is found from the 2x2 cells around it; the
    next corner along an edge is the neighbouring corner in row-major (horizontal edges) or column-major
    (vertical edges) order; the rings are the cycles of that successor map, labelled and ordered by pointer
    jumping. At a saddle (two diagonal cells) the outline turns left, keeping the cells apart; a ring that
    comes back to the same saddle is split there (a hole touching its shell, or two holes touching).
    """
    h, w = mask.shape
    p = np.zeros((h + 2, w + 2), np.uint8)
    p[1:-1, 1:-1] = mask[::-1]
    code = p[:-1, :-1] | (p[:-1, 1:] << 1) | (p[1:, :-1] << 2) | (p[1:, 1:] << 3)
    cy, cx = np.nonzero(_CORNER[code])  # corners in row-major order
    ccode = code[cy, cx]
    n = len(cy)
    if n == 0:
        return np.zeros((0, 2), np.int64), np.zeros(0, np.int64), 0
    by_column = np.lexsort((cy, cx))
    column_rank = np.empty(n, np.int64)
    column_rank[by_column] = np.arange(n)
    # one state per outline edge leaving a corner (two at a saddle): its corner and its direction
    s_corner, s_dir = np.nonzero(_OUT[ccode])
    m = len(s_corner)
    target = np.empty(m, np.int64)
    for d, shift in ((0, 1), (2, -1)):  # E, W: next/previous corner in its row
        sel = s_dir == d
        target[sel] = s_corner[sel] + shift
    for d, shift in ((1, 1), (3, -1)):  # N, S: next/previous corner in its column
        sel = s_dir == d
        target[sel] = by_column[column_rank[s_corner[sel]] + shift]
    # the state leaving the target corner: its only one, or at a saddle the left turn -- the saddle's states
    # are (E, W) or (N, S), and arriving northwards or westwards turns into the second one
    target_saddle = _SADDLE[ccode[target]]
    first_state = np.cumsum(1 + _SADDLE[ccode]) - (1 + _SADDLE[ccode])
    nxt = first_state[target] + (target_saddle & ((s_dir == 1) | (s_dir == 2)))

    label = _cycle_labels(nxt)
    rank = _distance_to_cycle_end(nxt, label)
    # ring by ring (in order of their labels), each from its first state: position = ring start + steps from it
    heads = np.flatnonzero(label == np.arange(m))
    ring_start = np.zeros(m, np.int64)
    ring_start[heads] = np.cumsum(rank[heads] + 1) - (rank[heads] + 1)
    sequence = np.empty(m, np.int64)
    sequence[ring_start[label] + rank[label] - rank] = np.arange(m)
    corner_seq, label_seq = s_corner[sequence], label[sequence]

    # rings that pass the same saddle twice: split them there
    saddle = _SADDLE[ccode[s_corner]]
    sad_states = np.flatnonzero(saddle)  # in pairs, the two states of one saddle
    twice = label[sad_states[0::2]] == label[sad_states[1::2]]
    bad = np.isin(label_seq, label[sad_states[0::2][twice]])
    pieces = [corner_seq[~bad]]
    ring_ids = [np.unique(label_seq[~bad], return_inverse=True)[1]]
    n_rings = int(ring_ids[0][-1]) + 1 if len(ring_ids[0]) else 0
    if bad.any():
        bad_seq, bad_lab = corner_seq[bad], label_seq[bad]
        walk_starts = np.flatnonzero(np.r_[True, bad_lab[1:] != bad_lab[:-1]])
        split = [ring for walk in np.split(bad_seq, walk_starts[1:]) for ring in _split_walk(walk.tolist())]
        lengths = np.array([len(ring) for ring in split])
        pieces.append(np.fromiter((v for ring in split for v in ring), np.int64, int(lengths.sum())))
        ring_ids.append(np.repeat(np.arange(n_rings, n_rings + len(split)), lengths))
        n_rings += len(split)
    corners = np.concatenate(pieces)
    return np.column_stack([cx[corners], cy[corners]]).astype(np.int64), np.concatenate(ring_ids), n_rings


def _cycle_labels(nxt: np.ndarray) -> np.ndarray:
    """For a permutation ``nxt``, the smallest index on each element's cycle (pointer jumping)."""
    label = np.arange(len(nxt))
    jump = nxt
    while True:
        new = np.minimum(label, label[jump])
        if np.array_equal(new, label):
            return label
        label, jump = new, jump[jump]


def _distance_to_cycle_end(nxt: np.ndarray, label: np.ndarray) -> np.ndarray:
    """Steps from each element to the last one of its cycle (the one before its label), by pointer jumping."""
    idx = np.arange(len(nxt))
    succ = np.where(nxt == label, idx, nxt)
    dist = (succ != idx).astype(np.int64)
    while True:
        succ2 = succ[succ]
        if np.array_equal(succ2, succ):
            return dist
        dist = dist + dist[succ]
        succ = succ2


def _split_walk(walk: list[int]) -> list[list[int]]:
    """Split a closed walk of vertices into simple rings at the vertices it visits more than once."""
    rings: list[list[int]] = []
    path: list[int] = []
    at: dict[int, int] = {}
    for v in walk:
        i = at.get(v)
        if i is None:
            at[v] = len(path)
            path.append(v)
        else:  # back at v: the loop since then is a ring
            rings.append(path[i:])
            for u in path[i + 1 :]:
                del at[u]
            del path[i + 1 :]
    rings.append(path)
    return rings


def _grid_to_world(
    u: np.ndarray, v: np.ndarray, resolution_m: float, origin: tuple[float, float, float]
) -> tuple[np.ndarray, np.ndarray]:
    ox, oy, yaw = origin
    if yaw == 0.0:
        return ox + resolution_m * u, oy + resolution_m * v
    c, s = math.cos(yaw), math.sin(yaw)
    return ox + resolution_m * (c * u - s * v), oy + resolution_m * (s * u + c * v)


# ----------------------------------------------------------------------------------------------
# Nav2 route graph


class RouteGraph(NamedTuple):
    """A route graph: ``nodes`` {id: (x, y)} in map coordinates and directed ``edges`` [(id_from, id_to)]."""

    nodes: dict[int, tuple[float, float]]
    edges: list[tuple[int, int]]


def read_route_graph(geojson_path: str | Path) -> RouteGraph:
    """Read a Nav2 route graph GeoJSON (``nav2_route``'s file format).

    A FeatureCollection whose ``Point`` features are the nodes (``properties.id``) and whose ``LineString`` or
    ``MultiLineString`` features are directed edges (``properties.startid`` → ``properties.endid``). Other
    properties (edge ids, costs, metadata) and the ``crs`` are ignored: coordinates are taken as map metres.
    Raises :class:`MapError` on malformed input (missing fields, bad coordinates, duplicate node ids, edges to
    nodes that do not exist).
    """
    path = Path(geojson_path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapError(path, "(file)", "expected a route graph GeoJSON file, not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise MapError(path, "(file)", f"expected a readable GeoJSON file ({type(e).__name__}: {e})") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise MapError(path, "(file)", f"expected valid JSON ({e.msg} at line {e.lineno} column {e.colno})") from None
    if not isinstance(doc, dict) or doc.get("type") != "FeatureCollection":
        got = doc.get("type") if isinstance(doc, dict) else type(doc).__name__
        raise MapError(path, "type", f"expected a GeoJSON FeatureCollection, got {got!r}")
    features = doc.get("features")
    if not isinstance(features, list):
        raise MapError(path, "features", f"expected a list of features, got {type(features).__name__}")

    nodes: dict[int, tuple[float, float]] = {}
    raw_edges: list[tuple[str, int, int]] = []
    for i, feature in enumerate(features):
        where = f"features[{i}]"
        if not isinstance(feature, dict):
            raise MapError(path, where, f"expected a Feature object, got {type(feature).__name__}")
        geometry = feature.get("geometry")
        props = feature.get("properties")
        if not isinstance(geometry, dict):
            raise MapError(path, f"{where}.geometry", f"expected a geometry object, got {geometry!r}")
        if not isinstance(props, dict):
            raise MapError(path, f"{where}.properties", f"expected a properties object, got {props!r}")
        kind = geometry.get("type")
        if kind == "Point":
            node_id = _graph_id(path, f"{where}.properties.id", props.get("id"))
            coords = geometry.get("coordinates")
            if (
                not isinstance(coords, list)
                or len(coords) not in (2, 3)
                or not all(_is_number(c) and math.isfinite(c) for c in coords)
            ):
                raise MapError(path, f"{where}.geometry.coordinates", f"expected [x, y] numbers, got {coords!r}")
            if node_id in nodes:
                raise MapError(path, f"{where}.properties.id", f"expected a unique node id, got {node_id} again")
            nodes[node_id] = (float(coords[0]), float(coords[1]))
        elif kind in ("LineString", "MultiLineString"):
            start = _graph_id(path, f"{where}.properties.startid", props.get("startid"))
            end = _graph_id(path, f"{where}.properties.endid", props.get("endid"))
            raw_edges.append((where, start, end))
        else:
            raise MapError(
                path,
                f"{where}.geometry.type",
                f"expected Point (node), LineString or MultiLineString (edge), got {kind!r}",
            )
    for where, start, end in raw_edges:
        for key, node_id in (("startid", start), ("endid", end)):
            if node_id not in nodes:
                raise MapError(path, f"{where}.properties.{key}", f"expected the id of a node, got {node_id}")
    return RouteGraph(nodes, [(start, end) for _, start, end in raw_edges])


def _graph_id(path: Path, field: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise MapError(path, field, f"expected an integer id, got {v!r}")
    return v
