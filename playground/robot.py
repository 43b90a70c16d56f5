"""The robot (docs/method.md §3): its parts as solids with z-ranges, and the multi-circle model (paper §2).

Parts are shapely polygons in the robot frame (x = front, y = left). The model encloses the body in one
circle and every piece of a part that the body circle does not cover in circles of its own: its minimum
enclosing circle when that is no larger than the body circle, otherwise a row of equal circles along the
piece's long axis. Each circle keeps its part's z-range, so the model differs by height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, box
from shapely.geometry.base import BaseGeometry

from .specs import RobotSpec

_CIRCLE_SEGMENTS = 16  # quarter-circle segments of the body polygon used for ground truth


@dataclass(frozen=True)
class Part:
    name: str
    shape: BaseGeometry  # robot frame
    z_min_m: float
    z_max_m: float


@dataclass(frozen=True)
class Circles:
    """A multi-circle model: centres (robot frame), radii and z-ranges, as arrays."""

    xy: np.ndarray  # (C, 2)
    r: np.ndarray  # (C,)
    z_min: np.ndarray  # (C,)
    z_max: np.ndarray  # (C,)

    def __len__(self) -> int:
        return len(self.r)

    def at_height(self, height_m: float) -> Circles:
        """The model at a sensor height: the circles whose z-range contains it (docs/method.md §3.4)."""
        m = (self.z_min <= height_m) & (height_m <= self.z_max)
        return Circles(self.xy[m], self.r[m], self.z_min[m], self.z_max[m])

    @property
    def is_multi(self) -> bool:
        """More than one circle, or one off-centre: turning changes what the robot needs (eq. 6)."""
        return len(self.r) > 1 or (len(self.r) == 1 and bool(np.any(np.abs(self.xy) > 1e-9)))

    @classmethod
    def of(cls, rows: list[tuple[float, float, float, float, float]]) -> Circles:
        a = np.array(rows, dtype=float).reshape(-1, 5)
        return cls(a[:, :2].copy(), a[:, 2].copy(), a[:, 3].copy(), a[:, 4].copy())


def hand_positions(spec: RobotSpec) -> np.ndarray:
    """The two hands (left, right) in the robot frame, from the arm angle."""
    a = spec.arms
    assert a is not None
    hx = a.shoulder_x_m + a.length_m * math.cos(a.angle_rad)
    hy = a.shoulder_y_m + a.length_m * math.sin(a.angle_rad)
    return np.array([[hx, hy], [hx, -hy]])


def robot_parts(spec: RobotSpec) -> list[Part]:
    """Body cylinder, arms from the shoulders at the arm angle, baggage held between the hands."""
    body = spec.body
    parts = [Part("body", Point(0.0, 0.0).buffer(body.radius_m, _CIRCLE_SEGMENTS), 0.0, body.height_m)]
    if spec.arms is not None:
        a = spec.arms
        z0, z1 = a.height_m - a.thickness_m / 2, a.height_m + a.thickness_m / 2
        for side, hand in zip(("left", "right"), hand_positions(spec)):
            shoulder = (a.shoulder_x_m, math.copysign(a.shoulder_y_m, hand[1]) if hand[1] else 0.0)
            arm = LineString([shoulder, tuple(hand)]).buffer(a.thickness_m / 2, 4)
            parts.append(Part(f"arm_{side}", arm, z0, z1))
        if spec.baggage is not None:
            b = spec.baggage
            hands = hand_positions(spec)
            length = b.length_m if b.length_m is not None else float(hands[0, 1] - hands[1, 1])
            cx = float(hands[0, 0])
            parts.append(
                Part(
                    "baggage",
                    box(cx - b.depth_m / 2, -length / 2, cx + b.depth_m / 2, length / 2),
                    b.z_min_m,
                    b.z_max_m,
                )
            )
    return parts


def _enclosing_circle(geom: BaseGeometry) -> tuple[float, float, float]:
    """Minimum enclosing circle (centre x, y, radius) of a geometry."""
    r = float(shapely.minimum_bounding_radius(geom))
    c = shapely.minimum_bounding_circle(geom).centroid
    # the circle polygon is a close approximation: make sure every vertex is inside
    pts = shapely.get_coordinates(geom)
    r = max(r, float(np.max(np.hypot(pts[:, 0] - c.x, pts[:, 1] - c.y))))
    return c.x, c.y, r


def _row_of_circles(geom: BaseGeometry, r_max: float) -> list[tuple[float, float, float]]:
    """The fewest equal circles no larger than ``r_max`` that cover the geometry's minimum rotated
    rectangle, centred along its long axis."""
    rect = np.asarray(shapely.minimum_rotated_rectangle(geom).exterior.coords)[:4]
    e1, e2 = rect[1] - rect[0], rect[2] - rect[1]
    if np.hypot(*e1) < np.hypot(*e2):
        e1, e2 = e2, e1
    length, width = float(np.hypot(*e1)), float(np.hypot(*e2))
    axis = e1 / length
    centre = rect.mean(axis=0)
    if width / 2 >= r_max:
        raise ValueError("a part is wider than the body circle on both axes; give explicit circles")
    n = 1
    while math.hypot(length / (2 * n), width / 2) > r_max:
        n += 1
    r = math.hypot(length / (2 * n), width / 2)
    offsets = (np.arange(n) - (n - 1) / 2) * (length / n)
    return [(float(centre[0] + o * axis[0]), float(centre[1] + o * axis[1]), r) for o in offsets]


def derive_circles(parts: list[Part]) -> Circles:
    """Paper §2, docs/method.md §3.2: body circle, plus circles for what of each other part it cannot enclose."""
    body = parts[0]
    bx, by, br = _enclosing_circle(body.shape)
    rows = [(bx, by, br, body.z_min_m, body.z_max_m)]
    disk = Point(bx, by).buffer(br, 64)
    for part in parts[1:]:
        rest = part.shape.difference(disk)
        if rest.is_empty or rest.area < 1e-9:
            continue
        cx, cy, r = _enclosing_circle(rest)
        circles = [(cx, cy, r)] if r <= br else _row_of_circles(rest, br)
        rows += [(x, y, rr, part.z_min_m, part.z_max_m) for x, y, rr in circles]
    return Circles.of(rows)


class RobotModel:
    """Parts for ground truth, circles for the controller."""

    def __init__(self, parts: list[Part], circles: Circles, explicit_circles: bool = False):
        self.parts = parts
        self.circles = circles
        self.top_m = max(p.z_max_m for p in parts)
        coords = [np.asarray(p.shape.exterior.coords) for p in parts]
        self._coords = np.vstack(coords)  # every part's outline, stacked: one transform per pose
        self._ring_index = np.repeat(np.arange(len(parts)), [len(c) for c in coords])
        self._scratch: np.ndarray | None = None  # see posed_parts(reuse=True)
        #: the outlines as flat arrays for the compiled ground truth: vertices (robot frame) and where each
        #: part's closed ring starts (part i: rows ring[i] … ring[i + 1] − 1)
        self.outline_arrays = (
            np.ascontiguousarray(self._coords[:, :2], dtype=float),
            np.concatenate([[0], np.cumsum([len(c) for c in coords])]).astype(np.int64),
        )
        slabs: dict[tuple[float, float], list[int]] = {}
        for i, p in enumerate(parts):
            slabs.setdefault((p.z_min_m, p.z_max_m), []).append(i)
        #: parts grouped by z-range, so the ground truth asks each slab of the world once
        self.parts_by_slab = [(z, np.array(i)) for z, i in slabs.items()]
        shapes = [p.shape for p in parts]
        if explicit_circles:  # a model given in the scene may be wider than the parts: enclose it too
            shapes += [Point(cx, cy).buffer(cr, 64) for (cx, cy), cr in zip(circles.xy, circles.r)]
        x, y, r = _enclosing_circle(shapely.union_all(shapes))
        if explicit_circles:  # exactly, not only the polygons' vertices
            r = max(r, float(np.max(np.hypot(circles.xy[:, 0] - x, circles.xy[:, 1] - y) + circles.r)))
        #: the one circle of mode ``circle`` (situation A): encloses the whole robot (and, when the scene gives
        #: its circles, the whole model), at every height (docs/method.md §3)
        self.enclosing = Circles.of([(x, y, r, 0.0, self.top_m)])

    @classmethod
    def from_spec(cls, spec: RobotSpec) -> RobotModel:
        parts = robot_parts(spec)
        if spec.circles:
            circles = Circles.of([(c.x_m, c.y_m, c.r_m, c.z_min_m, c.z_max_m) for c in spec.circles])
            return cls(parts, circles, explicit_circles=True)
        return cls(parts, derive_circles(parts))

    def posed_parts(self, pose: tuple[float, float, float], reuse: bool = False) -> np.ndarray:
        """The parts' footprints at a world pose (x, y, yaw): an array of shapely polygons, in part order.

        ``reuse``: move the same polygons (one array per model, its coordinates overwritten in place) instead
        of making new ones, for the ground truth of each step; don't keep what it returns."""
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        px, py = self._coords[:, 0], self._coords[:, 1]
        xy = np.empty_like(self._coords)
        xy[:, 0] = c * px - s * py + x
        xy[:, 1] = s * px + c * py + y
        if reuse and self._scratch is not None:
            return shapely.set_coordinates(self._scratch, xy)
        parts = shapely.polygons(shapely.linearrings(xy, indices=self._ring_index))
        if reuse:
            self._scratch = parts
        return parts

    def width_m(self, height_m: float) -> float:
        """Left–right extent of the model at a height (what the paper calls L_r facing forward)."""
        c = self.circles.at_height(height_m)
        return float(np.max(c.xy[:, 1] + c.r) - np.min(c.xy[:, 1] - c.r)) if len(c) else 0.0
