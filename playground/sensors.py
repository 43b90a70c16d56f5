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
    """One 2-D laser range finder at a height, mounted at the robot centre, beams across its field of view."""

    def __init__(self, spec: SensorSpec):
        self.spec = spec
        full = spec.fov_rad >= TWO_PI - 1e-9
        n = int(round(spec.fov_rad / spec.resolution_rad)) + (0 if full else 1)
        self.angles_rad = -spec.fov_rad / 2 + np.arange(n) * spec.resolution_rad
        self.cos, self.sin = np.cos(self.angles_rad), np.sin(self.angles_rad)

    @property
    def n_beams(self) -> int:
        return len(self.angles_rad)

    def scan(self, section: Section, pose: tuple[float, float, float], rng: np.random.Generator | None) -> Scan:
        return LrfArray([self], [section]).scan(pose, rng)[0]


class LrfArray:
    """All the robot's LRFs against their sections, cast together in one vectorised pass.

    Segments of every height are stacked once per scene (with the sensor they belong to); each step, each
    segment is intersected only with the beams inside the angle it spans as seen from the sensor."""

    def __init__(self, lrfs: list[Lrf], sections: list[Section]):
        self.lrfs = lrfs
        counts = [lrf.n_beams for lrf in lrfs]
        self.offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self.n_total = int(self.offsets[-1])
        self.cos = np.concatenate([lrf.cos for lrf in lrfs])
        self.sin = np.concatenate([lrf.sin for lrf in lrfs])
        segs, sensor = [], []
        for i, sec in enumerate(sections):
            segs.append(sec.segments)
            sensor.append(np.full(len(sec.segments), i, dtype=np.int64))
        self.segments = np.vstack(segs) if segs else np.empty((0, 4))
        self.sensor = np.concatenate(sensor) if sensor else np.empty(0, dtype=np.int64)
        self.bounds = np.vstack([sec.bounds for sec in sections]) if sections else np.empty((0, 4))
        specs = [lrf.spec for lrf in lrfs]
        self.seg_lo = np.array([-sp.fov_rad / 2 for sp in specs])[self.sensor]  # first beam angle
        self.seg_res = np.array([sp.resolution_rad for sp in specs])[self.sensor]
        self.seg_n = np.array(counts, dtype=np.int64)[self.sensor]
        self.seg_off = self.offsets[:-1][self.sensor]
        self.seg_range = np.array([sp.range_m for sp in specs])[self.sensor]

    def scan(self, pose: tuple[float, float, float], rng: np.random.Generator | None) -> tuple[Scan, ...]:
        x, y, yaw = pose
        ranges = np.full(self.n_total, np.inf)
        if len(self.segments):
            b, alpha = self.bounds, self.seg_range
            near = np.flatnonzero((b[:, 0] <= x + alpha) & (b[:, 2] >= x - alpha)
                                  & (b[:, 1] <= y + alpha) & (b[:, 3] >= y - alpha))
            if len(near):
                self._cast(near, x, y, yaw, ranges)
        out = []
        for i, lrf in enumerate(self.lrfs):
            spec = lrf.spec
            r = ranges[self.offsets[i]: self.offsets[i + 1]]
            if rng is not None and spec.noise_std_m > 0:
                noise = rng.normal(0.0, spec.noise_std_m, len(r))  # every beam: same stream whatever is hit
                r = np.where(np.isfinite(r), np.maximum(r + noise, 0.0), r)
            hit = r < spec.range_m
            r = np.where(hit, r, spec.range_m)
            pts = np.column_stack([r[hit] * lrf.cos[hit], r[hit] * lrf.sin[hit]])
            out.append(Scan(spec.name, spec.height_m, spec.range_m, spec.fov_rad, lrf.angles_rad, r, hit, pts))
        return tuple(out)

    def _cast(self, near: np.ndarray, x: float, y: float, yaw: float, ranges: np.ndarray) -> None:
        seg = self.segments[near]
        res, first, n = self.seg_res[near], self.seg_lo[near], self.seg_n[near]
        ax, ay = seg[:, 0] - x, seg[:, 1] - y
        ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        # the angular interval each segment spans, relative to the sensor's front
        ta = (np.arctan2(ay, ax) - yaw + math.pi) % TWO_PI - math.pi
        tb = np.arctan2(ay + ey, ax + ex) - yaw
        span = (tb - ta + math.pi) % TWO_PI - math.pi
        lo = np.where(span < 0, ta + span, ta) - first
        width = np.abs(span)
        # an interval that runs past ±π also covers beams on the other side: add it shifted by ∓2π (rare)
        fwd = np.flatnonzero(lo + first + width > math.pi)
        back = np.flatnonzero(lo + first < -math.pi)
        seg_of = np.concatenate([np.arange(len(seg)), fwd, back])
        lo_all = np.concatenate([lo, lo[fwd] - TWO_PI, lo[back] + TWO_PI])
        res_all, n_all = res[seg_of], n[seg_of]
        i0 = np.maximum(np.floor(lo_all / res_all).astype(np.int64), 0)
        i1 = np.minimum(np.ceil((lo_all + width[seg_of]) / res_all).astype(np.int64), n_all - 1)
        cnt = np.maximum(i1 - i0 + 1, 0)
        total = int(cnt.sum())
        if total == 0:
            return
        s_idx = np.repeat(seg_of, cnt)
        b_idx = np.repeat(i0 - (np.cumsum(cnt) - cnt), cnt) + np.arange(total) + self.seg_off[near][s_idx]
        c, s = math.cos(yaw), math.sin(yaw)
        bc, bs = self.cos[b_idx], self.sin[b_idx]
        dx = c * bc - s * bs
        dy = s * bc + c * bs
        sax, say, sex, sey = ax[s_idx], ay[s_idx], ex[s_idx], ey[s_idx]
        denom = dx * sey - dy * sex
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / denom
            t = (sax * sey - say * sex) * inv
            u = (sax * dy - say * dx) * inv
        ok = (np.abs(denom) > 1e-12) & (t > 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
        np.minimum.at(ranges, b_idx[ok], t[ok])
