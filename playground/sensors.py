"""Laser range finders (SPEC §4): one 2-D LRF per sensor height, vectorised ray casting.

A beam returns the distance to the first crossing with the world's section at its height. Instead of testing
every beam against every segment, each segment is tested only against the beams inside the angle it spans as
seen from the sensor (a few beams per segment), so the cost grows with what is in view, not with the world.
The robot's own parts are not in the world, so they are never seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .scene import SensorSpec
from .world import Section

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Scan:
    """One LRF reading, robot frame. ``points_m`` are the hits only (N, 2)."""

    name: str
    height_m: float
    range_m: float
    fov_rad: float
    angles_rad: np.ndarray  # (B,)
    ranges_m: np.ndarray  # (B,); ``range_m`` where nothing was hit
    hit: np.ndarray  # (B,) bool
    points_m: np.ndarray  # (N, 2)


class Lrf:
    def __init__(self, spec: SensorSpec):
        self.spec = spec
        full = spec.fov_rad >= TWO_PI - 1e-9
        n = int(round(spec.fov_rad / spec.resolution_rad)) + (0 if full else 1)
        self.angles_rad = -spec.fov_rad / 2 + np.arange(n) * spec.resolution_rad
        self.cos, self.sin = np.cos(self.angles_rad), np.sin(self.angles_rad)
        self._lo = -spec.fov_rad / 2

    @property
    def n_beams(self) -> int:
        return len(self.angles_rad)

    def scan(self, section: Section, pose: tuple[float, float, float], rng: np.random.Generator | None) -> Scan:
        x, y, yaw = pose
        spec = self.spec
        alpha = spec.range_m
        n = self.n_beams
        ranges = np.full(n, np.inf)
        seg = section.segments
        if len(seg):
            b = section.bounds
            near = (b[:, 0] <= x + alpha) & (b[:, 2] >= x - alpha) & (b[:, 1] <= y + alpha) & (b[:, 3] >= y - alpha)
            seg = seg[near]
        if len(seg):
            self._cast(seg, x, y, yaw, ranges)
        if rng is not None and spec.noise_std_m > 0:
            noise = rng.normal(0.0, spec.noise_std_m, n)  # drawn for every beam: same stream whatever is hit
            ranges = np.where(np.isfinite(ranges), np.maximum(ranges + noise, 0.0), ranges)
        hit = ranges < alpha
        ranges = np.where(hit, ranges, alpha)
        pts = np.column_stack([ranges[hit] * self.cos[hit], ranges[hit] * self.sin[hit]])
        return Scan(spec.name, spec.height_m, alpha, spec.fov_rad, self.angles_rad, ranges, hit, pts)

    def _cast(self, seg: np.ndarray, x: float, y: float, yaw: float, ranges: np.ndarray) -> None:
        res = self.spec.resolution_rad
        n = len(ranges)
        ax, ay = seg[:, 0] - x, seg[:, 1] - y
        ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        # the angular interval each segment spans, relative to the sensor's front
        ta = np.arctan2(ay, ax) - yaw
        tb = np.arctan2(ay + ey, ax + ex) - yaw
        ta = (ta + math.pi) % TWO_PI - math.pi
        span = (tb - ta + math.pi) % TWO_PI - math.pi
        lo = np.where(span < 0, ta + span, ta)
        width = np.abs(span)
        segs, beams = [], []
        for shift in (0.0, -TWO_PI, TWO_PI):
            i0 = np.floor((lo + shift - self._lo) / res).astype(np.int64)
            i1 = np.ceil((lo + shift + width - self._lo) / res).astype(np.int64)
            i0 = np.maximum(i0, 0)
            i1 = np.minimum(i1, n - 1)
            cnt = np.maximum(i1 - i0 + 1, 0)
            total = int(cnt.sum())
            if total == 0:
                continue
            s_idx = np.repeat(np.arange(len(seg)), cnt)
            start = np.repeat(i0 - (np.cumsum(cnt) - cnt), cnt)
            segs.append(s_idx)
            beams.append(start + np.arange(total))
        if not segs:
            return
        s_idx = np.concatenate(segs)
        b_idx = np.concatenate(beams)
        c, s = math.cos(yaw), math.sin(yaw)
        dx = c * self.cos[b_idx] - s * self.sin[b_idx]
        dy = s * self.cos[b_idx] + c * self.sin[b_idx]
        sax, say, sex, sey = ax[s_idx], ay[s_idx], ex[s_idx], ey[s_idx]
        denom = dx * sey - dy * sex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (sax * sey - say * sex) / denom
            u = (sax * dy - say * dx) / denom
        ok = (np.abs(denom) > 1e-12) & (t > 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
        np.minimum.at(ranges, b_idx[ok], t[ok])
