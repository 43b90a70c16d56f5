"""Laser range finders (docs/method.md §4): one 2-D LRF per sensor height, vectorised ray casting.

A beam returns the distance to the first crossing with the world's section at its height. Instead of testing
every beam against every segment, each segment is tested only against the beams inside the angle it spans as
seen from the sensor (a few beams per segment), so the cost grows with what is in view, not with the world.
The robot's own parts are not in the world, so they are never seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import kernels
from .angles import TWO_PI
from .specs import SensorSpec

if TYPE_CHECKING:  # the sensors read a world's sections; only the type is needed here
    from .world import Section

_SWAP = np.array([1, 0, 3, 2])  # (ax, ay, bx, by) -> (ay, ax, by, bx)
_SIGN = np.array([1.0, -1.0, 1.0, -1.0])
_NO_SEGMENTS = np.empty(0, dtype=np.int64)


@dataclass(slots=True)  # read-only by convention: frozen dataclasses cost 3x as much to build, every step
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


class ScanSet(tuple):
    """The scans of one LrfArray reading, LRF after LRF (a tuple of :class:`Scan`), with the arrays they are slices
    of: ``ranges_all`` (every beam's range), ``points_all`` (every hit point) and ``cut`` (int64, H + 1: where each
    LRF's points start in ``points_all``, then how many there are). The compiled memory takes these whole, one
    call for every height, instead of joining the scans' arrays again (memory.PointMemory.update)."""

    ranges_all: np.ndarray
    points_all: np.ndarray
    cut: np.ndarray

    @classmethod
    def of(cls, scans, ranges_all: np.ndarray, points_all: np.ndarray, cut: np.ndarray) -> ScanSet:
        out = cls(scans)
        out.ranges_all, out.points_all, out.cut = ranges_all, points_all, cut
        return out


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


INDEX_MIN_SEGMENTS = 2000  # from this many segments on, the LRFs look them up in a grid of cells


def _cell_key(ix, iy):
    """One integer per grid cell (cells within ±2^30 of the origin)."""
    return (np.asarray(ix, dtype=np.int64) + (1 << 30)) * (1 << 31) + (np.asarray(iy, dtype=np.int64) + (1 << 30))


class LrfArray:
    """All the robot's LRFs against their sections, cast together in one vectorised pass.

    Segments of every height are stacked once per scene (with the sensor they belong to); each step, each
    segment is intersected only with the beams inside the angle it spans as seen from the sensor."""

    def __init__(self, lrfs: list[Lrf], sections: list[Section]):
        self.lrfs = lrfs
        counts = [lrf.n_beams for lrf in lrfs]
        self.offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self._offsets_list = self.offsets.tolist()  # for slicing each step (list items, not numpy scalars)
        self.n_total = int(self.offsets[-1])
        self._n_cut = len(self.offsets)
        self.cos = np.concatenate([lrf.cos for lrf in lrfs])
        self.sin = np.concatenate([lrf.sin for lrf in lrfs])
        segs, sensor, sides = [], [], []
        for i, sec in enumerate(sections):
            segs.append(sec.segments)
            sensor.append(np.full(len(sec.segments), i, dtype=np.int64))
            sides.append(sec.side if sec.side is not None else np.zeros(len(sec.segments)))
        self.segments = np.vstack(segs) if segs else np.empty((0, 4))
        #: which side of each segment its solid is on (Section.side); 0: unknown, always cast
        self.seg_side = np.concatenate(sides) if sides else np.empty(0)
        self.seg_any_side = self.seg_side == 0
        self.sensor = np.concatenate(sensor) if sensor else np.empty(0, dtype=np.int64)
        self.bounds = np.vstack([sec.bounds for sec in sections]) if sections else np.empty((0, 4))
        specs = [lrf.spec for lrf in lrfs]
        self.seg_lo = np.array([-sp.fov_rad / 2 for sp in specs])[self.sensor]  # first beam angle
        self.seg_res = np.array([sp.resolution_rad for sp in specs])[self.sensor]
        self.seg_n = np.array(counts, dtype=np.int64)[self.sensor]
        self.seg_off = self.offsets[:-1][self.sensor]
        self.seg_range = np.array([sp.range_m for sp in specs])[self.sensor]
        #: where the sensor must be for a segment to be in range: its bounds grown by the range
        self.reach_x0, self.reach_y0 = self.bounds[:, 0] - self.seg_range, self.bounds[:, 1] - self.seg_range
        self.reach_x1, self.reach_y1 = self.bounds[:, 2] + self.seg_range, self.bounds[:, 3] + self.seg_range
        self.seg_ex = self.segments[:, 2] - self.segments[:, 0]
        self.seg_ey = self.segments[:, 3] - self.segments[:, 1]
        #: per segment: its sensor's first beam angle, resolution, number of beams, offset of its first beam
        self.seg_params = np.column_stack([self.seg_lo, self.seg_res, self.seg_n, self.seg_off]).astype(float)
        #: per beam: its sensor's range
        self.beam_range = np.repeat([sp.range_m for sp in specs], counts).astype(float)
        self.noisy = any(sp.noise_std_m > 0 for sp in specs)
        #: in a large world (an imported map), the segments whose reach covers each grid cell, so a step
        #: looks only at the segments near the robot: None below INDEX_MIN_SEGMENTS
        self.cell_m = float(max((sp.range_m for sp in specs), default=1.0))
        self.cell_index = self._build_index() if len(self.segments) >= INDEX_MIN_SEGMENTS else None
        # for the compiled cast (playground.kernels): contiguous float arrays, every segment a candidate
        self.segments = np.ascontiguousarray(self.segments, dtype=float)
        self.seg_side = np.ascontiguousarray(self.seg_side, dtype=float)
        self._reach = np.ascontiguousarray(
            np.column_stack([self.reach_x0, self.reach_y0, self.reach_x1, self.reach_y1]), dtype=float
        ).reshape(-1, 4)
        self._all_segments = np.arange(len(self.segments), dtype=np.int64)
        #: the compiled kernels' constant arrays in one pack (kernels.pack, in the order of _kernels_nb.LRF_ARRAYS;
        #: no booleans among them: the float and int buffers)
        self._packed = kernels.pack(
            (
                self.segments, self.seg_ex, self.seg_ey, self.seg_side, self._reach, self.seg_params, self.cos,
                self.sin, self.beam_range, self.offsets,
            )
        )[:2]  # fmt: skip

    def _build_index(self) -> dict[int, np.ndarray]:
        """Cell key -> the (ascending) indices of the segments whose reach box overlaps that cell."""
        c = self.cell_m
        ix0, ix1 = np.floor(self.reach_x0 / c).astype(np.int64), np.floor(self.reach_x1 / c).astype(np.int64)
        iy0, iy1 = np.floor(self.reach_y0 / c).astype(np.int64), np.floor(self.reach_y1 / c).astype(np.int64)
        ny = iy1 - iy0 + 1
        cnt = (ix1 - ix0 + 1) * ny
        seg = np.repeat(np.arange(len(cnt)), cnt)
        local = np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        keys = _cell_key(ix0[seg] + local // ny[seg], iy0[seg] + local % ny[seg])
        order = np.argsort(keys, kind="stable")  # within a cell, segments stay in ascending order
        keys, seg = keys[order], seg[order]
        starts = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
        return dict(zip(keys[starts].tolist(), np.split(seg, starts[1:])))

    def scan(
        self,
        pose: tuple[float, float, float],
        rng: np.random.Generator | None,
        movers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> ScanSet:
        """Every LRF's scan at a pose. ``movers``: (centres (M, 2), radii (M,), heights (M,)) of the people
        walking now (``playground.movers``), seen by each LRF below their height."""
        if kernels.enabled():
            return self._scan_compiled(pose, rng, movers)
        x, y, yaw = pose
        ranges = np.full(self.n_total, np.inf)
        if self.cell_index is not None:
            cand = self.cell_index.get(int(_cell_key(math.floor(x / self.cell_m), math.floor(y / self.cell_m))))
            if cand is not None:
                rel = self.segments.take(cand, axis=0) - np.array([x, y, x, y])
                cross = rel[:, 0] * self.seg_ey.take(cand) - rel[:, 1] * self.seg_ex.take(cand)
                side = self.seg_side.take(cand)
                ok = (
                    (self.reach_x0.take(cand) <= x)
                    & (self.reach_x1.take(cand) >= x)
                    & (self.reach_y0.take(cand) <= y)
                    & (self.reach_y1.take(cand) >= y)
                    & ((cross * side < 0) | (side == 0))
                ).nonzero()[0]
                if len(ok):
                    self._cast(cand.take(ok), rel.take(ok, axis=0), cross.take(ok), yaw, ranges)
        elif len(self.segments):
            rel = self.segments - np.array([x, y, x, y])
            # a ray from outside enters a closed solid through a segment that faces it: skip the others
            # (a × e > 0 with the solid on the left: the sensor is behind the segment)
            cross = rel[:, 0] * self.seg_ey - rel[:, 1] * self.seg_ex
            near = (
                (self.reach_x0 <= x)
                & (self.reach_x1 >= x)
                & (self.reach_y0 <= y)
                & (self.reach_y1 >= y)
                & ((cross * self.seg_side < 0) | self.seg_any_side)
            ).nonzero()[0]
            if len(near):
                self._cast(near, rel.take(near, axis=0), cross.take(near), yaw, ranges)
        self._movers(ranges, x, y, yaw, movers)
        self._noise(ranges, rng)
        hit = ranges < self.beam_range
        ranges = np.where(hit, ranges, self.beam_range)
        beam = hit.nonzero()[0]
        r = ranges.take(beam)
        pts = np.empty((len(beam), 2))
        pts[:, 0], pts[:, 1] = r * self.cos.take(beam), r * self.sin.take(beam)
        cut = beam.searchsorted(self.offsets)  # each sensor's hits: pts[cut[i]:cut[i + 1]]
        return self._scans(ranges, hit, pts, cut)

    def _movers(
        self,
        ranges: np.ndarray,
        x: float,
        y: float,
        yaw: float,
        movers: tuple[np.ndarray, np.ndarray, np.ndarray] | None,
    ) -> None:
        """The people walking now (playground.movers), cast into ``ranges`` by each LRF below their height."""
        if movers is not None and len(movers[1]):
            from .movers import cast_circles

            centres, radii, heights = movers
            for i, lrf in enumerate(self.lrfs):
                seen = heights >= lrf.spec.height_m
                if seen.any():
                    r = ranges[self.offsets[i] : self.offsets[i + 1]]
                    np.minimum(r, cast_circles((x, y), yaw + lrf.angles_rad, centres[seen], radii[seen]), out=r)

    def _noise(self, ranges: np.ndarray, rng: np.random.Generator | None) -> None:
        if rng is not None and self.noisy:
            for i, lrf in enumerate(self.lrfs):
                if lrf.spec.noise_std_m > 0:
                    r = ranges[self.offsets[i] : self.offsets[i + 1]]
                    noise = rng.normal(0.0, lrf.spec.noise_std_m, len(r))  # every beam: same stream whatever is hit
                    r[:] = np.where(np.isfinite(r), np.maximum(r + noise, 0.0), r)

    def _scan_compiled(
        self,
        pose: tuple[float, float, float],
        rng: np.random.Generator | None,
        movers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> tuple[Scan, ...]:
        """:meth:`scan` through the compiled kernels (the same numbers): one call casts and makes the hits
        (_kernels_nb.lrf_scan), or, with people walking or noise to add to the ranges in between, one call casts
        and one makes the hits."""
        x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
        kn = kernels.get()
        if self.cell_index is not None:
            cand = self.cell_index.get(int(_cell_key(math.floor(x / self.cell_m), math.floor(y / self.cell_m))))
        else:
            cand = self._all_segments
        if cand is None:
            cand = _NO_SEGMENTS
        fp, ip = self._packed
        if not self.noisy and (movers is None or not len(movers[1])):  # nothing to add between cast and hits
            n = self.n_total  # the kernel writes into these four: none handed back
            ranges, hit, pts = np.empty(n), np.empty(n, dtype=np.bool_), np.empty((n, 2))
            cut = np.empty(self._n_cut, dtype=np.int64)
            n_hit = kn.lrf_scan(x, y, yaw, cand, fp, ip, ranges, hit, pts, cut)
            return self._scans(ranges, hit, pts[:n_hit], cut)
        ranges = np.full(self.n_total, np.inf)
        if len(cand):
            kn.lrf_cast(x, y, yaw, cand, fp, ip, ranges)
        self._movers(ranges, x, y, yaw, movers)
        self._noise(ranges, rng)
        ranges, hit, pts, cut = kn.lrf_finish(ranges, fp, ip)
        return self._scans(ranges, hit, pts, cut)

    def _scans(self, ranges, hit, pts, cut_arr) -> ScanSet:
        out = []
        offsets, cut = self._offsets_list, cut_arr.tolist()
        for i, lrf in enumerate(self.lrfs):
            spec = lrf.spec
            a, e = offsets[i], offsets[i + 1]
            out.append(
                Scan(
                    spec.name,
                    spec.height_m,
                    spec.range_m,
                    spec.fov_rad,
                    lrf.angles_rad,
                    ranges[a:e],
                    hit[a:e],
                    pts[cut[i] : cut[i + 1]],
                )
            )
        return ScanSet.of(out, ranges, pts, cut_arr)

    def _cast(self, near: np.ndarray, rel: np.ndarray, cross: np.ndarray, yaw: float, ranges: np.ndarray) -> None:
        """Cast against segments ``near`` (indices), given relative to the sensor (a - p, b - p), with their
        cross products (a - p) × e (the same in every frame)."""
        c, s = math.cos(yaw), math.sin(yaw)
        # the segments in the robot frame: a' = R(-yaw)(a - p), b' likewise, as rows (a'x, a'y, b'x, b'y)
        seg = c * rel + (s * rel.take(_SWAP, axis=1)) * _SIGN
        # the angular interval each segment spans, relative to the sensor's front
        ang = np.arctan2(seg[:, 1::2], seg[:, 0::2])  # (n, 2): the bearings of a' and b'
        n_seg = len(near)
        ta = ang[:, 0]
        span = (ang[:, 1] - ta + math.pi) % TWO_PI - math.pi
        start = np.where(span < 0, ta + span, ta)
        width = np.abs(span)
        params = self.seg_params.take(near, axis=0)  # first beam angle, resolution, beams
        first, res, n_beams = params[:, 0], params[:, 1], params[:, 2]
        offset = self.seg_off.take(near)
        # an interval that runs past ±π also covers beams on the other side: add it shifted by ∓2π (rare)
        fwd = (start + width > math.pi).nonzero()[0]
        back = (start < -math.pi).nonzero()[0]
        lo = start - first
        if len(fwd) or len(back):
            seg_of = np.concatenate([np.arange(n_seg), fwd, back])
            lo = np.concatenate([lo, lo[fwd] - TWO_PI, lo[back] + TWO_PI])
            res, n_beams, width, offset = res[seg_of], n_beams[seg_of], width[seg_of], offset[seg_of]
        else:
            seg_of = None
        i0 = np.maximum(np.floor(lo / res), 0.0)
        i1 = np.minimum(np.ceil((lo + width) / res), n_beams - 1)
        cnt = np.maximum(i1 - i0 + 1, 0).astype(np.int64)
        total = int(np.add.reduce(cnt))
        if total == 0:
            return
        # per segment: a'x, a'y, e'x, e'y and a' × e'; repeated once per beam it is tested with
        per_seg = np.empty((n_seg, 5))
        per_seg[:, 0:2] = seg[:, 0:2]
        per_seg[:, 2:4] = seg[:, 2:4] - seg[:, 0:2]
        per_seg[:, 4] = cross
        if seg_of is not None:
            per_seg = per_seg.take(seg_of, axis=0)
        b_idx = (i0.astype(np.int64) + offset - (cnt.cumsum() - cnt)).repeat(cnt) + np.arange(total)
        sp = per_seg.repeat(cnt, axis=0)
        bc, bs = self.cos.take(b_idx), self.sin.take(b_idx)
        denom = bc * sp[:, 3] - bs * sp[:, 2]  # d × e'
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / denom
            t = sp[:, 4] * inv  # (a' × e') / (d × e'): the distance along the beam
            u = (sp[:, 0] * bs - sp[:, 1] * bc) * inv  # (a' × d) / (d × e'): where on the segment
        ok = (np.abs(denom) > 1e-12) & (t > 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
        np.minimum.at(ranges, b_idx, np.where(ok, t, np.inf))
