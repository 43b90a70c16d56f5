"""The world (SPEC §2): solids on the floor and their cross-sections, cached per height.

Two obstacle kinds share one small interface (:class:`Solid`): a box and a trimesh mesh. Adding a kind
means one more class here. Everything the sensors and the ground truth ask of the world — segments at a
sensor height, footprints inside a z-slab — is computed once per scene and cached, never per step.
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

from .scene import ObstacleSpec, Scene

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

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        return self.polygon if self.z_min_m <= height_m <= self.z_max_m else None

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        return self.polygon if (self.z_min_m < z1 and z0 < self.z_max_m) else None


def load_mesh(path: Path, scale: float = 1.0):
    """A trimesh mesh from a file (a glTF scene is flattened into one mesh)."""
    import trimesh

    mesh = trimesh.load(str(path), force="mesh")
    if scale != 1.0:
        mesh = mesh.copy()
        mesh.apply_scale(scale)
    return mesh


class MeshSolid(Solid):
    """A mesh obstacle (a table, a shelf): exact sections at sensor heights with ``trimesh``."""

    def __init__(self, spec: ObstacleSpec):
        import trimesh

        self.name = spec.name
        mesh = load_mesh(spec.mesh, spec.scale).copy()
        c, s = math.cos(spec.yaw_rad), math.sin(spec.yaw_rad)
        tf = np.array([[c, -s, 0, spec.x_m], [s, c, 0, spec.y_m], [0, 0, 1, spec.z_min_m], [0, 0, 0, 1.0]])
        mesh.apply_transform(tf)
        self.mesh = mesh
        self._trimesh = trimesh
        self.z_min_m = float(mesh.bounds[0, 2])
        self.z_max_m = float(mesh.bounds[1, 2])
        self._levels = np.unique(np.round(mesh.vertices[:, 2], 9))

    def segments_at(self, height_m: float) -> np.ndarray:
        if not (self.z_min_m < height_m < self.z_max_m):
            return np.empty((0, 4))
        lines = self._trimesh.intersections.mesh_plane(self.mesh, [0.0, 0.0, 1.0], [0.0, 0.0, height_m])
        if len(lines) == 0:
            return np.empty((0, 4))
        return np.ascontiguousarray(lines[:, :, :2].reshape(-1, 4))

    def footprint_at(self, height_m: float) -> BaseGeometry | None:
        seg = self.segments_at(height_m)
        if len(seg) == 0:
            return None
        lines = shapely.linestrings(seg.reshape(-1, 2, 2))
        polys = shapely.get_parts(shapely.polygonize([shapely.union_all(lines)]))
        if len(polys) == 0:
            return None
        return shapely.union_all(polys)

    def slab_footprint(self, z0: float, z1: float) -> BaseGeometry | None:
        """What the mesh covers for z in (z0, z1): the union of its sections at the slab's ends and at every
        vertex level inside (exact for meshes made of prisms, such as tables and shelves)."""
        lo, hi = max(z0, self.z_min_m), min(z1, self.z_max_m)
        if lo >= hi:
            return None
        levels = [lo + _EPS_Z, hi - _EPS_Z]
        inner = self._levels[(self._levels > lo) & (self._levels < hi)]
        for z in inner:
            levels += [z - _EPS_Z, z + _EPS_Z]
        parts = [g for z in levels if (g := self.footprint_at(float(z))) is not None]
        return shapely.union_all(parts) if parts else None


def make_solid(spec: ObstacleSpec) -> Solid:
    """The one place that knows the obstacle kinds."""
    if spec.box is not None:
        return BoxSolid(spec)
    return MeshSolid(spec)


@dataclass(frozen=True)
class Section:
    """The world at one sensor height: wall segments, the obstacle each belongs to, and bounding boxes."""

    height_m: float
    segments: np.ndarray  # (M, 4) x0, y0, x1, y1, world frame
    owner: np.ndarray  # (M,) index into World.solids

    @cached_property
    def bounds(self) -> np.ndarray:  # (M, 4) xmin, ymin, xmax, ymax
        s = self.segments
        return np.column_stack([np.minimum(s[:, 0], s[:, 2]), np.minimum(s[:, 1], s[:, 3]),
                                np.maximum(s[:, 0], s[:, 2]), np.maximum(s[:, 1], s[:, 3])])


@dataclass(frozen=True)
class Slab:
    """What every obstacle covers inside one z-range, with a spatial index for clearance queries."""

    geoms: np.ndarray  # shapely geometries
    names: tuple[str, ...]
    tree: shapely.STRtree | None


class World:
    def __init__(self, solids: list[Solid]):
        self.solids = solids
        self.names = tuple(s.name for s in solids)
        self._sections: dict[float, Section] = {}
        self._slabs: dict[tuple[float, float], Slab] = {}

    @classmethod
    def from_scene(cls, scene: Scene) -> "World":
        return cls([make_solid(o) for o in scene.obstacles])

    def section(self, height_m: float) -> Section:
        """Segments at a height, computed once and cached."""
        key = round(height_m, 9)
        sec = self._sections.get(key)
        if sec is None:
            segs, owners = [], []
            for i, s in enumerate(self.solids):
                seg = s.segments_at(height_m)
                if len(seg):
                    segs.append(seg)
                    owners.append(np.full(len(seg), i))
            sec = Section(height_m,
                          np.vstack(segs) if segs else np.empty((0, 4)),
                          np.concatenate(owners) if owners else np.empty(0, dtype=int))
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
                    geoms.append(g)
                    names.append(s.name)
            arr = np.array(geoms, dtype=object)
            slab = Slab(arr, tuple(names), shapely.STRtree(arr) if geoms else None)
            self._slabs[key] = slab
        return slab

    def clearance(self, robot, pose: tuple[float, float, float]) -> tuple[float, str | None, str | None]:
        """3-D ground truth: the smallest distance between any robot part and any obstacle whose z-range
        overlaps that part's, with the part and obstacle names (0 or less: a collision)."""
        best, best_part, best_obs = math.inf, None, None
        for part, geom in zip(robot.parts, robot.posed_parts(pose)):
            slab = self.slab(part.z_min_m, part.z_max_m)
            if slab.tree is None:
                continue
            idx, dist = slab.tree.query_nearest(geom, return_distance=True, all_matches=False)
            if len(idx) and dist[0] < best:
                best, best_part, best_obs = float(dist[0]), part.name, slab.names[int(idx[0])]
        return best, best_part, best_obs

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
