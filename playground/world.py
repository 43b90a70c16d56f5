"""The world (docs/method.md §2): solids on the floor and their cross-sections, cached per height.

The obstacle kinds share one small interface (:class:`Solid`): a box, a prism (a cylinder or a polygon,
holes allowed) and a trimesh mesh. Adding a kind means one more class here and a line in :func:`make_solid`.
Everything the sensors and the ground truth ask of the world — segments at a sensor height, footprints inside
a z-slab — is computed once per scene and cached, never per step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from . import kernels
from .angles import TWO_PI
from .specs import ObstacleSpec, Scene, SceneError

_EPS_Z = 1e-6


def _pose_matrix(x: float, y: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, x], [s, c, y]])


class Solid:
    """An obstacle: what it is at a height, and what it covers inside a z-slab (world frame)."""

    name: str
    z_min_m: float
    z_max_m: float

    def segments_at(self, height_m: float) -> np.ndarray:  # (n, 4): x0, y0, x1, y1
        raise NotImplementedError

    def sides_at(self, height_m: float) -> np.ndarray:
        """For each of :meth:`segments_at`: +1 if the solid is on the segment's left (its outward normal
        (ey, -ex) on the right), -1 if on its right, 0 if unknown. A ray from outside enters a closed solid
        through a segment that faces it, so the LRFs may skip the others."""
        return np.zeros(len(self.segments_at(height_m)))

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        raise NotImplementedError

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        raise NotImplementedError


class BoxSolid(Solid):
    def __init__(self, spec: ObstacleSpec):
        sx, sy, sz = spec.box
        self.name = spec.name
        self.z_min_m = spec.z_min_m
        self.z_max_m = spec.z_min_m + sz
        corners = np.array([[-sx / 2, -sy / 2], [sx / 2, -sy / 2], [sx / 2, sy / 2], [-sx / 2, sy / 2]])
        m = _pose_matrix(spec.x_m, spec.y_m, spec.yaw_rad)
        self.corners = corners @ m[:, :2].T + m[:, 2]
        self.polygon = Polygon(self.corners)
        nxt = np.roll(self.corners, -1, axis=0)
        self.segments = np.hstack([self.corners, nxt])

    def segments_at(self, height_m: float) -> np.ndarray:
        if self.z_min_m <= height_m <= self.z_max_m:
            return self.segments
        return np.empty((0, 4))

    def sides_at(self, height_m: float) -> np.ndarray:
        return np.ones(len(self.segments_at(height_m)))  # the corners run counter-clockwise

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        return self.polygon if self.z_min_m <= height_m <= self.z_max_m else None

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        return self.polygon if (self.z_min_m < z1 and z0 < self.z_max_m) else None


def cylinder_sides(radius_m: float, max_error_m: float = 1e-3) -> int:
    """How many sides the polygon of a cylinder has: enough that its edges lie within ``max_error_m`` of the
    circle (at least 16, at most 256)."""
    n = math.pi / math.acos(radius_m / (radius_m + max_error_m))
    return int(min(256, max(16, math.ceil(n))))


class PrismSolid(Solid):
    """A vertical prism: a floor polygon (holes allowed) from ``z_min`` to ``z_max``, the same at every height
    in between. Cylinders and polygon obstacles are prisms; a cylinder's polygon circumscribes its circle, its
    edges within 1 mm of it (:func:`cylinder_sides`), so the robot never sees or clears less than the cylinder."""

    def __init__(self, name: str, polygon: Polygon, z_min_m: float, z_max_m: float):
        self.name = name
        self.z_min_m = z_min_m
        self.z_max_m = z_max_m
        # exterior counter-clockwise, holes clockwise: the solid is on the left of every segment
        self.polygon = orient(polygon, sign=1.0)
        rings = [self.polygon.exterior, *self.polygon.interiors]
        segs = []
        for ring in rings:
            c = np.asarray(ring.coords)[:, :2]  # closed: the last point repeats the first
            segs.append(np.hstack([c[:-1], c[1:]]))
        self.segments = np.vstack(segs)

    @classmethod
    def from_spec(cls, spec: ObstacleSpec) -> PrismSolid:
        m = _pose_matrix(spec.x_m, spec.y_m, spec.yaw_rad)
        if spec.cylinder is not None:
            r, h = spec.cylinder
            n = cylinder_sides(r)
            a = (np.arange(n) + 0.5) * (TWO_PI / n)
            rc = r / math.cos(math.pi / n)  # circumscribed: the edges touch the circle at their middles
            poly = Polygon(np.column_stack([spec.x_m + rc * np.cos(a), spec.y_m + rc * np.sin(a)]))
            return cls(spec.name, poly, spec.z_min_m, spec.z_min_m + h)

        def place(ring):
            pts = np.asarray(ring, dtype=float)
            return pts @ m[:, :2].T + m[:, 2]

        poly = Polygon(place(spec.polygon), [place(h) for h in spec.holes])
        return cls(spec.name, poly, spec.z_min_m, spec.z_min_m + spec.height_m)

    def segments_at(self, height_m: float) -> np.ndarray:
        if self.z_min_m <= height_m <= self.z_max_m:
            return self.segments
        return np.empty((0, 4))

    def sides_at(self, height_m: float) -> np.ndarray:
        return np.ones(len(self.segments_at(height_m)))

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        return self.polygon if self.z_min_m <= height_m <= self.z_max_m else None

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        return self.polygon if (self.z_min_m < z1 and z0 < self.z_max_m) else None


def load_mesh(path: Path, scale: float = 1.0):
    """A trimesh mesh from a file (a glTF scene is flattened into one mesh).

    Raises ``ValueError`` when the file is not a mesh trimesh can read or holds no triangles."""
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as e:  # noqa: BLE001 - trimesh raises many kinds for a file it cannot parse
        raise ValueError(f"cannot read it as a mesh ({type(e).__name__}: {e})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError("it holds no triangles")
    if scale != 1.0:
        mesh = mesh.copy()
        mesh.apply_scale(scale)
    return mesh


_SNAP_M = 1e-6  # mesh files store float32: snap vertices to micrometres so 0.69999999 is 0.7 again
_LEVEL_TOL = 2e-6  # a height this close to a vertex level is *at* that level
_EPS_LEVEL = 1e-5  # at a level, the section is the union of the sections this far below and above
_ROUND_XY = 7  # decimals of section end points, so the pieces of one outline join exactly


class MeshSolid(Solid):
    """A mesh obstacle (a table, a shelf): exact sections at sensor heights with ``trimesh``.

    The mesh may be several closed parts concatenated (the boxes of a table); each connected part is
    sectioned on its own with the even–odd rule (a ring-shaped section keeps its hole) and the parts'
    sections are united (overlapping parts are fine). Like a box, the solid is closed: at a height where
    it has a horizontal face (a vertex level, e.g. the underside of a table top) the section is the union
    of the sections just below and just above."""

    def __init__(self, spec: ObstacleSpec):
        import trimesh

        self.name = spec.name
        mesh = load_mesh(spec.mesh, spec.scale)
        v = np.round(np.asarray(mesh.vertices, dtype=float) / _SNAP_M) * _SNAP_M
        c, s = math.cos(spec.yaw_rad), math.sin(spec.yaw_rad)
        xy = v[:, :2] @ np.array([[c, s], [-s, c]]) + (spec.x_m, spec.y_m)
        verts = np.column_stack([xy, v[:, 2] + spec.z_min_m])
        self.mesh = trimesh.Trimesh(verts, np.asarray(mesh.faces), process=False)
        self._trimesh = trimesh
        self.z_min_m = float(verts[:, 2].min())
        self.z_max_m = float(verts[:, 2].max())
        self._levels = np.unique(np.round(verts[:, 2], 9))
        #: connected part of every face (the boxes of a concatenated mesh)
        self._part = connected_components(self.mesh.face_adjacency, len(self.mesh.faces))
        # which parts are closed with outward normals (positive signed volume, consistent winding): only their
        # section segments get a side (see Solid.sides_at)
        tri = verts[np.asarray(mesh.faces)]
        vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6.0
        part_vol = np.bincount(self._part, weights=vol)
        self._outward = (part_vol > 1e-12) & bool(self.mesh.is_winding_consistent) & bool(self.mesh.is_watertight)

    def _at_level(self, height_m: float) -> bool:
        return bool(len(self._levels)) and float(np.min(np.abs(self._levels - height_m))) <= _LEVEL_TOL

    def _raw_section(self, height_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Segments (n, 4) of the plane z = h through the mesh (h not at a level), each one's part, and each
        one's side (:meth:`Solid.sides_at`, from its face's normal)."""
        if not (self.z_min_m < height_m < self.z_max_m):
            return np.empty((0, 4)), np.empty(0, dtype=int), np.empty(0)
        lines, faces = self._trimesh.intersections.mesh_plane(
            self.mesh, [0.0, 0.0, 1.0], [0.0, 0.0, height_m], return_faces=True
        )
        if len(lines) == 0:
            return np.empty((0, 4)), np.empty(0, dtype=int), np.empty(0)
        seg = np.round(np.asarray(lines)[:, :, :2].reshape(-1, 4), _ROUND_XY)
        keep = (seg[:, 0] != seg[:, 2]) | (seg[:, 1] != seg[:, 3])  # a face touching the plane at a point
        seg, faces = np.ascontiguousarray(seg[keep]), np.asarray(faces)[keep]
        part = self._part[faces]
        n = np.asarray(self.mesh.face_normals)[faces, :2]
        ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        dot = (ey * n[:, 0] - ex * n[:, 1]) / np.maximum(np.hypot(ex, ey) * np.hypot(n[:, 0], n[:, 1]), 1e-300)
        side = np.where(np.abs(dot) > 1e-6, np.sign(dot), 0.0) * self._outward[part]
        return seg, part, side

    def _heights(self, height_m: float) -> list[float]:
        """Where to section for height h: h itself, or just below and just above a vertex level."""
        if self._at_level(height_m):
            return [height_m - _EPS_LEVEL, height_m + _EPS_LEVEL]
        return [height_m]

    def segments_at(self, height_m: float) -> np.ndarray:
        if not (self.z_min_m - _LEVEL_TOL <= height_m <= self.z_max_m + _LEVEL_TOL):
            return np.empty((0, 4))
        segs = [self._raw_section(h)[0] for h in self._heights(height_m)]
        return np.ascontiguousarray(np.vstack(segs))

    def sides_at(self, height_m: float) -> np.ndarray:
        if not (self.z_min_m - _LEVEL_TOL <= height_m <= self.z_max_m + _LEVEL_TOL):
            return np.empty(0)
        return np.concatenate([self._raw_section(h)[2] for h in self._heights(height_m)])

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        if not (self.z_min_m - _LEVEL_TOL <= height_m <= self.z_max_m + _LEVEL_TOL):
            return None
        polys = []
        for h in self._heights(height_m):
            seg, part, _ = self._raw_section(h)
            for k in np.unique(part):
                polys += _even_odd_faces(seg[part == k])
        return shapely.union_all(polys) if polys else None

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        """What the mesh covers for z in (z0, z1): the union of its sections just inside the slab's ends and
        just either side of every vertex level inside (exact for meshes made of prisms, such as tables and
        shelves)."""
        lo, hi = max(z0, self.z_min_m), min(z1, self.z_max_m)
        if hi - lo <= _LEVEL_TOL:
            return None
        eps = min(_EPS_LEVEL, (hi - lo) / 4)
        levels = [lo + eps, hi - eps]
        inner = self._levels[(self._levels > lo + eps) & (self._levels < hi - eps)]
        for z in inner:
            levels += [z - eps, z + eps]
        parts = []
        for z in levels:
            seg, part, _ = self._raw_section(float(z))
            for k in np.unique(part):
                parts += _even_odd_faces(seg[part == k])
        return shapely.union_all(parts) if parts else None


def _even_odd_faces(seg: np.ndarray) -> list[BaseGeometry]:
    """The solid faces of one closed part's section: polygonize its outline and keep the faces at even
    nesting depth (the outside of a ring is solid, its hole is not, an island in the hole is again)."""
    if len(seg) == 0:
        return []
    lines = shapely.union_all(shapely.linestrings(seg.reshape(-1, 2, 2)))
    faces = list(shapely.get_parts(shapely.polygonize([lines])))
    if len(faces) <= 1:
        return faces
    shells = [Polygon(f.exterior) for f in faces]
    out = []
    for i, f in enumerate(faces):
        pt = f.representative_point()
        depth = sum(1 for j, sh in enumerate(shells) if j != i and sh.contains(pt))
        if depth % 2 == 0:
            out.append(f)
    return out


def connected_components(edges: np.ndarray, n: int) -> np.ndarray:
    """Component label (0, 1, …, in the order of each component's smallest node) of each of ``n`` nodes joined
    by ``edges`` (E, 2), vectorised (trimesh's own needs scipy, which the project does not depend on): each round
    hooks the larger of the two roots of every edge onto the smaller, then follows parents to the roots; a
    component's root ends as its smallest node. A few rounds, where label propagation needs one per hop of the
    longest path (hundreds over an occupancy grid)."""
    parent = np.arange(n)
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    while len(edges):
        ru, rv = parent[edges[:, 0]], parent[edges[:, 1]]
        apart = ru != rv
        if not apart.any():
            break
        edges, ru, rv = edges[apart], ru[apart], rv[apart]
        np.minimum.at(parent, np.maximum(ru, rv), np.minimum(ru, rv))
        while True:  # pointer jumping until every node points at its root
            up = parent[parent]
            if np.array_equal(up, parent):
                break
            parent = up
    return np.unique(parent, return_inverse=True)[1]


def grid_components(mask: np.ndarray) -> np.ndarray:
    """Component label (4-neighbours, labels as :func:`connected_components` gives them) of each True cell of a
    2-D mask, -1 elsewhere."""
    ny, nx = mask.shape
    idx = np.arange(ny * nx).reshape(ny, nx)
    right = np.column_stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()])[(mask[:, :-1] & mask[:, 1:]).ravel()]
    down = np.column_stack([idx[:-1].ravel(), idx[1:].ravel()])[(mask[:-1] & mask[1:]).ravel()]
    lab = connected_components(np.vstack([right, down]), ny * nx).reshape(ny, nx)
    return np.where(mask, lab, -1)


def make_solid(spec: ObstacleSpec) -> Solid:
    """The one place that knows the obstacle kinds (a new kind is a Solid class and a line here)."""
    kind = spec.kind
    if kind == "box":
        return BoxSolid(spec)
    if kind in ("cylinder", "polygon"):
        return PrismSolid.from_spec(spec)
    return MeshSolid(spec)


@dataclass(frozen=True)
class Section:
    """The world at one sensor height: wall segments, the obstacle each belongs to, and bounding boxes."""

    height_m: float
    segments: np.ndarray  # (M, 4) x0, y0, x1, y1, world frame
    owner: np.ndarray  # (M,) index into World.solids
    side: np.ndarray | None = None  # (M,) Solid.sides_at: +1 / -1 which side the solid is on, 0 unknown

    @cached_property
    def bounds(self) -> np.ndarray:  # (M, 4) xmin, ymin, xmax, ymax
        s = self.segments
        return np.column_stack(
            [
                np.minimum(s[:, 0], s[:, 2]),
                np.minimum(s[:, 1], s[:, 3]),
                np.maximum(s[:, 0], s[:, 2]),
                np.maximum(s[:, 1], s[:, 3]),
            ]
        )


TILE_M = 4.0  # a footprint with more vertices than TILE_VERTICES is cut into tiles this wide
TILE_VERTICES = 256


def tiles(geom: BaseGeometry) -> list[BaseGeometry]:
    """A footprint as pieces that together are exactly it: itself when small, else cut in halves, again and
    again, until each piece has at most ``TILE_VERTICES`` vertices or is at most ``TILE_M`` wide. The ground
    truth then measures distances to the pieces near the robot only, so a step in a large map (one wall polygon
    of thousands of vertices) costs what is near, not what is in the map; the distance to the whole is the
    smallest distance to a piece. Halving costs a few passes over the vertices, where cutting the whole
    footprint by every square of a grid costs one pass per square."""
    if shapely.get_num_coordinates(geom) <= TILE_VERTICES:
        return [geom]
    out: list[BaseGeometry] = []
    todo = [geom]
    while todo:
        g = todo.pop()
        x0, y0, x1, y1 = g.bounds
        if shapely.get_num_coordinates(g) <= TILE_VERTICES or max(x1 - x0, y1 - y0) <= TILE_M:
            out.append(g)
            continue
        if x1 - x0 >= y1 - y0:  # cut across the longer side, on a multiple of TILE_M where one falls inside
            m = math.floor((x0 + x1) / 2 / TILE_M) * TILE_M
            m = m if x0 < m < x1 else (x0 + x1) / 2
            halves = (shapely.box(x0 - 1, y0 - 1, m, y1 + 1), shapely.box(m, y0 - 1, x1 + 1, y1 + 1))
        else:
            m = math.floor((y0 + y1) / 2 / TILE_M) * TILE_M
            m = m if y0 < m < y1 else (y0 + y1) / 2
            halves = (shapely.box(x0 - 1, y0 - 1, x1 + 1, m), shapely.box(x0 - 1, m, x1 + 1, y1 + 1))
        for h in halves:
            part = shapely.intersection(g, h)
            polys = [q for q in shapely.get_parts(part) if q.geom_type == "Polygon" and q.area > 0]
            if polys:
                todo.append(polys[0] if len(polys) == 1 else shapely.MultiPolygon(polys))
    return out


@dataclass(frozen=True)
class Slab:
    """What every obstacle covers inside one z-range, with a spatial index for clearance queries."""

    geoms: np.ndarray  # shapely geometries
    names: tuple[str, ...]
    tree: shapely.STRtree | None


@dataclass(frozen=True)
class PackedPieces:
    """A slab's pieces as flat arrays for the compiled distance (playground.kernels): closed rings of
    vertices ``xy``, ring r = rows ring[r] … ring[r + 1] − 1; piece g = rings piece[g] … piece[g + 1] − 1;
    ``area`` which rings bound an area (polygons' shells and holes; lines and points are edges only); ``box``
    each piece's bounds."""

    xy: np.ndarray
    ring: np.ndarray
    piece: np.ndarray
    area: np.ndarray
    box: np.ndarray

    @classmethod
    def of(cls, geoms) -> PackedPieces:
        coords, ring, piece, area, boxes = [], [0], [0], [], []
        for g in geoms:
            n_rings = 0
            for part in shapely.get_parts(g):
                for sub in shapely.get_parts(part) if part.geom_type == "GeometryCollection" else [part]:
                    if sub.is_empty:
                        continue
                    if sub.geom_type == "Polygon":
                        rings = [np.asarray(r.coords)[:, :2] for r in shapely.get_rings(sub)]
                        flags = [True] * len(rings)
                    elif sub.geom_type in ("LineString", "LinearRing"):
                        rings, flags = [np.asarray(sub.coords)[:, :2]], [False]
                    elif sub.geom_type == "Point":
                        c = np.asarray(sub.coords)[:, :2]
                        rings, flags = [np.vstack([c, c])], [False]  # one edge of length 0
                    else:
                        raise TypeError(f"cannot pack a {sub.geom_type}")
                    for r, f in zip(rings, flags):
                        coords.append(r)
                        ring.append(ring[-1] + len(r))
                        area.append(f)
                        n_rings += 1
            piece.append(piece[-1] + n_rings)
            boxes.append(g.bounds if not g.is_empty else (math.inf, math.inf, -math.inf, -math.inf))
        return cls(
            np.ascontiguousarray(np.vstack(coords) if coords else np.empty((0, 2)), dtype=float),
            np.array(ring, dtype=np.int64),
            np.array(piece, dtype=np.int64),
            np.array(area, dtype=np.bool_),
            np.ascontiguousarray(np.array(boxes, dtype=float).reshape(-1, 4)),
        )

    @classmethod
    def joined(cls, packs: list[PackedPieces]) -> tuple[PackedPieces, np.ndarray]:
        """Several slabs' pieces end to end (the rings' and pieces' starts shifted), and where each slab's pieces
        start (len(packs) + 1), for _kernels_nb.clearance_all."""
        xy = [pk.xy for pk in packs]
        ring, piece, n_v, n_r = [np.zeros(1, dtype=np.int64)], [np.zeros(1, dtype=np.int64)], 0, 0
        for pk in packs:
            ring.append(pk.ring[1:] + n_v)
            piece.append(pk.piece[1:] + n_r)
            n_v, n_r = n_v + len(pk.xy), n_r + len(pk.area)
        cut = np.cumsum([0] + [len(pk.piece) - 1 for pk in packs], dtype=np.int64)
        joined = cls(
            np.ascontiguousarray(np.vstack(xy) if xy else np.empty((0, 2)), dtype=float),
            np.concatenate(ring),
            np.concatenate(piece),
            np.concatenate([np.empty(0, dtype=np.bool_)] + [pk.area for pk in packs]),
            np.ascontiguousarray(np.vstack([np.empty((0, 4))] + [pk.box for pk in packs])),
        )
        return joined, cut


class World:
    def __init__(self, solids: list[Solid]):
        self.solids = solids
        self.names = tuple(s.name for s in solids)
        self._sections: dict[float, Section] = {}
        self._slabs: dict[tuple[float, float], Slab] = {}
        self._tiles: dict[int, tuple[BaseGeometry, list]] = {}  # id(footprint) -> (footprint, its pieces)
        self._query_cache: tuple[list, list[tuple[Slab, np.ndarray]]] | None = None
        #: every slab's pieces and queried parts end to end, for the compiled clearance (cached per model)
        self._joined_cache: tuple[object, tuple] | None = None

    @classmethod
    def from_scene(cls, scene: Scene) -> World:
        """The scene's obstacles as solids; a mesh file that cannot be used is a :class:`SceneError`."""
        solids = []
        for i, o in enumerate(scene.obstacles):
            try:
                solids.append(make_solid(o))
            except ValueError as e:
                if o.mesh is None:
                    raise
                raise SceneError(
                    scene.source,
                    f"obstacles[{i}].mesh",
                    f"expected a mesh file trimesh can read (GLB, glTF, STL, OBJ, PLY), but {o.mesh}: {e}",
                ) from None
        return cls(solids)

    def section(self, height_m: float) -> Section:
        """Segments at a height, computed once and cached."""
        key = round(height_m, 9)
        sec = self._sections.get(key)
        if sec is None:
            segs, owners, sides = [], [], []
            for i, s in enumerate(self.solids):
                seg = s.segments_at(height_m)
                if len(seg):
                    segs.append(seg)
                    owners.append(np.full(len(seg), i))
                    sides.append(s.sides_at(height_m))
            sec = Section(
                height_m,
                np.vstack(segs) if segs else np.empty((0, 4)),
                np.concatenate(owners) if owners else np.empty(0, dtype=int),
                np.concatenate(sides) if sides else np.empty(0),
            )
            self._sections[key] = sec
        return sec

    def footprints_at(self, height_m: float) -> list[tuple[str, BaseGeometry]]:
        return [(s.name, g) for s in self.solids if (g := s.footprint_at(height_m)) is not None]

    def slab(self, z0: float, z1: float) -> Slab:
        key = (round(z0, 9), round(z1, 9))
        slab = self._slabs.get(key)
        if slab is None:
            geoms, names = [], []
            for s in self.solids:
                g = s.slab_footprint(z0, z1)
                if g is not None and not g.is_empty:
                    hit = self._tiles.get(id(g))
                    if hit is None or hit[0] is not g:  # a prism's footprint is one object at every height
                        hit = self._tiles[id(g)] = (g, tiles(g))
                    pieces = hit[1]
                    geoms += pieces
                    names += [s.name] * len(pieces)
            arr = np.array(geoms, dtype=object)
            slab = Slab(arr, tuple(names), shapely.STRtree(arr) if geoms else None)
            self._slabs[key] = slab
        return slab

    def _queries(self, robot) -> list[tuple[Slab, np.ndarray]]:
        """The robot's parts grouped by what they are tested against: one (slab, part indices) per distinct
        set of obstacle footprints. Parts of different z-ranges whose slabs hold the very same footprints
        (boxes, which are the same at every height they reach) share one query. Cached per robot model."""
        cached = self._query_cache
        if cached is not None and cached[0] is robot.parts_by_slab:
            return cached[1]
        groups: dict[tuple[int, ...], tuple[Slab, list[np.ndarray]]] = {}
        for (z0, z1), idx in robot.parts_by_slab:
            slab = self.slab(z0, z1)
            if slab.tree is None:
                continue
            groups.setdefault(tuple(id(g) for g in slab.geoms), (slab, []))[1].append(idx)
        queries = [(slab, np.concatenate(idx)) for slab, idx in groups.values()]
        self._query_cache = (robot.parts_by_slab, queries)  # holds the list: its id cannot be reused
        return queries

    def clearance(self, robot, pose: tuple[float, float, float]) -> tuple[float, str | None, str | None]:
        """3-D ground truth: the smallest distance between any robot part and any obstacle whose z-range
        overlaps that part's, with the part and obstacle names (0 or less: a collision)."""
        if kernels.enabled():
            return self._clearance_compiled(robot, pose)
        best, best_part, best_obs = math.inf, None, None
        geoms = robot.posed_parts(pose, reuse=True)
        for slab, idx in self._queries(robot):
            (which, nearest), dist = slab.tree.query_nearest(geoms[idx], return_distance=True, all_matches=False)
            if len(dist):
                k = int(dist.argmin())
                if dist[k] < best:
                    best = float(dist[k])
                    best_part = robot.parts[int(idx[int(which[k])])].name
                    best_obs = slab.names[int(nearest[k])]
        return best, best_part, best_obs

    def _joined(self, robot) -> tuple:
        """:meth:`_queries` as flat arrays for one compiled call over every slab (cached per model): (slabs, each
        slab's queried parts, where each slab's pieces start, and the kernel's arrays in one pack (kernels.pack):
        the model's outlines (robot.outline_arrays), the parts end to end, where each slab's parts start, the
        slabs' pieces joined (PackedPieces.joined: vertices, rings, pieces, area flags, boxes), the pieces' cut)."""
        cached = self._joined_cache
        if cached is not None and cached[0] is robot.parts_by_slab:
            return cached[1]
        queries = self._queries(robot)
        pieces, cut = PackedPieces.joined([PackedPieces.of(slab.geoms) for slab, _ in queries])
        idx = [np.ascontiguousarray(i, dtype=np.int64) for _, i in queries]
        parts = np.concatenate([np.empty(0, dtype=np.int64), *idx])
        parts_cut = np.cumsum([0] + [len(i) for i in idx], dtype=np.int64)
        part_xy, part_ring = robot.outline_arrays
        packed = kernels.pack(
            (part_xy, part_ring, parts, parts_cut, pieces.xy, pieces.ring, pieces.piece, pieces.area, pieces.box, cut)
        )
        joined = ([slab for slab, _ in queries], idx, cut, packed)
        self._joined_cache = (robot.parts_by_slab, joined)
        return joined

    def _clearance_compiled(self, robot, pose: tuple[float, float, float]) -> tuple[float, str | None, str | None]:
        """:meth:`clearance` by the compiled polygon distance (exact: the least distance over every pair of a
        part's edge and a piece's edge, 0 when one holds a point of the other), every slab in one call
        (_kernels_nb.clearance_all)."""
        slabs, idx, cut, packed = self._joined(robot)
        d, i, g, k = kernels.get().clearance_all(float(pose[0]), float(pose[1]), float(pose[2]), *packed)
        if k < 0:
            return math.inf, None, None
        return float(d), robot.parts[int(idx[k][i])].name, slabs[k].names[int(g - cut[k])]

    def first_collision(self, robot, pose: tuple[float, float, float]) -> str | None:
        d, _, obs = self.clearance(robot, pose)
        return obs if d <= 0.0 else None

    def obstacle_at_point(self, x: float, y: float, z0: float, z1: float) -> str | None:
        slab = self.slab(z0, z1)
        if slab.tree is None:
            return None
        pt = shapely.Point(x, y)
        hits = slab.tree.query(pt, predicate="intersects")
        return slab.names[int(hits[0])] if len(hits) else None

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        secs = [s.footprint_at(0.5 * (s.z_min_m + s.z_max_m)) for s in self.solids]
        geoms = [g for g in secs if g is not None]
        if not geoms:
            return (-1.0, -1.0, 1.0, 1.0)
        return tuple(shapely.union_all(geoms).bounds)  # type: ignore[return-value]
