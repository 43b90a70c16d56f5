"""People who walk: movers' positions over time, what the LRFs see of them, and the robot's clearance to them.

A mover is a vertical cylinder (docs/scene-format.md, ``movers[i]``). Its position is a function of time
alone, computed in closed form, so a step, a replayed step and the page's timeline all agree:

- along a ``path`` at ``speed`` after ``start_delay``: ``once`` (it stops at the last point), ``loop`` (back to
  the first point along the closing segment, and round again) or ``back_and_forth``;
- a random walk in a ``region`` box: from a seeded random point it walks straight at ``speed``, reflecting off
  the box's sides, and draws a new heading every ``turn_every`` seconds (seeded by the mover's ``seed``).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from .specs import MoverSpec


def _fold(u: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Unfolded coordinates folded back into [lo, hi] as by specular reflection off both ends."""
    w = hi - lo
    d = np.mod(np.asarray(u) - lo, 2 * w)
    return lo + np.where(d <= w, d, 2 * w - d)


class MoverTrack:
    """One mover's position as a function of time."""

    def __init__(self, spec: MoverSpec, horizon_s: float = 600.0):
        self.spec = spec
        if spec.region is not None:
            x0, y0, x1, y1 = spec.region
            rng = np.random.default_rng(spec.seed)
            n = int(math.ceil(horizon_s / spec.turn_every_s)) + 1
            heading = rng.uniform(-math.pi, math.pi, n)
            start = (rng.uniform(x0, x1), rng.uniform(y0, y1))
            legs = np.empty((n, 2))  # where each leg starts (already folded into the box)
            legs[0] = start
            vel = spec.speed_mps * np.column_stack([np.cos(heading), np.sin(heading)])
            for k in range(1, n):  # one short loop per leg, once per scene: not per step
                end = legs[k - 1] + vel[k - 1] * spec.turn_every_s
                legs[k] = (_fold(end[0], x0, x1), _fold(end[1], y0, y1))
            self._legs, self._vel = legs, vel
        else:
            pts = np.asarray(spec.path, dtype=float).reshape(-1, 2)
            if spec.mode == "loop" and len(pts) > 1:
                pts = np.vstack([pts, pts[:1]])
            self._pts = pts
            seg = np.hypot(*np.diff(pts, axis=0).T) if len(pts) > 1 else np.zeros(0)
            self._cum = np.concatenate([[0.0], np.cumsum(seg)])
            self.length_m = float(self._cum[-1])

    def position(self, t_s: float) -> tuple[float, float]:
        s = self.spec
        walked = s.speed_mps * max(0.0, t_s - s.start_delay_s)
        if s.region is not None:
            t = max(0.0, t_s - s.start_delay_s)
            k = min(int(t // s.turn_every_s), len(self._legs) - 1)
            u = self._legs[k] + self._vel[k] * (t - k * s.turn_every_s)
            x0, y0, x1, y1 = s.region
            return float(_fold(u[0], x0, x1)), float(_fold(u[1], y0, y1))
        if self.length_m == 0.0:
            return float(self._pts[0, 0]), float(self._pts[0, 1])
        if s.mode == "once":
            d = min(walked, self.length_m)
        elif s.mode == "loop":
            d = walked % self.length_m
        else:  # back_and_forth
            d = walked % (2 * self.length_m)
            d = d if d <= self.length_m else 2 * self.length_m - d
        k = int(np.clip(np.searchsorted(self._cum, d, side="right") - 1, 0, len(self._cum) - 2))
        f = (d - self._cum[k]) / (self._cum[k + 1] - self._cum[k]) if self._cum[k + 1] > self._cum[k] else 0.0
        p = self._pts[k] + f * (self._pts[k + 1] - self._pts[k])
        return float(p[0]), float(p[1])


class Movers:
    """Every mover of a scene: positions at a time, casting, clearance."""

    def __init__(self, specs: tuple[MoverSpec, ...], horizon_s: float = 600.0):
        self.specs = specs
        self.names = tuple(m.name for m in specs)
        self.tracks = [MoverTrack(m, horizon_s) for m in specs]
        self.radius_m = np.array([m.radius_m for m in specs], dtype=float)
        self.height_m = np.array([m.height_m for m in specs], dtype=float)

    def __len__(self) -> int:
        return len(self.specs)

    def positions(self, t_s: float) -> np.ndarray:
        """(M, 2) world positions at time ``t_s``."""
        return np.array([tr.position(t_s) for tr in self.tracks], dtype=float).reshape(-1, 2)

    def clearance(
        self, robot, pose: tuple[float, float, float], xy: np.ndarray
    ) -> tuple[float, str | None, str | None]:
        """The smallest distance between a robot part and a mover whose height it overlaps, with the part's and
        the mover's names (0 or less: they touch)."""
        if not len(self.specs):
            return math.inf, None, None
        parts = robot.posed_parts(pose)
        points = shapely.points(xy)
        dist = shapely.distance(parts[:, None], points[None, :]) - self.radius_m[None, :]
        z0 = np.array([p.z_min_m for p in robot.parts])
        overlap = z0[:, None] < self.height_m[None, :]  # movers stand on the floor
        dist = np.where(overlap, dist, np.inf)
        i, j = np.unravel_index(int(np.argmin(dist)), dist.shape)
        d = float(dist[i, j])
        if not math.isfinite(d):
            return math.inf, None, None
        return d, robot.parts[i].name, self.names[j]


def cast_circles(
    origin_xy: tuple[float, float],
    angles_rad: np.ndarray,
    centres: np.ndarray,
    radii: np.ndarray,
) -> np.ndarray:
    """Range along each beam (world angles ``angles_rad`` from ``origin_xy``) to the nearest of the circles,
    +inf where a beam meets none. A beam starting inside a circle has range 0."""
    if not len(radii):
        return np.full(len(angles_rad), np.inf)
    ux, uy = np.cos(angles_rad)[:, None], np.sin(angles_rad)[:, None]
    dx = centres[None, :, 0] - origin_xy[0]
    dy = centres[None, :, 1] - origin_xy[1]
    proj = dx * ux + dy * uy
    perp2 = dx * dx + dy * dy - proj * proj
    r2 = (radii * radii)[None, :]
    half = np.sqrt(np.maximum(r2 - perp2, 0.0))
    inside = dx * dx + dy * dy <= r2
    t = np.where(inside, 0.0, proj - half)
    t = np.where((perp2 <= r2) & ((proj + half) >= 0) & (t >= 0), t, np.inf)
    return t.min(axis=1)
