"""The controller's short-term memory of what left its field of view, and of what in a scan moves.

The project's addition to the paper (docs/method.md §7.5). A turning or side-stepping robot otherwise forgets an
obstacle the moment it leaves the ±120° view, and can then drive its back or side into it. A walking person
is a different thing: where it was seen is not where it is, so its old positions must not stay behind as walls.
Each scan's points are therefore split into *static* ones, which the memory keeps, and *moving* ones, which are
used for the present step's PMFs but never remembered (:func:`moving_points`, docs/method.md §7.5).
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from . import kernels
from .angles import TWO_PI
from .sensors import Scan


def frame_change(pose_from, pose_to) -> tuple[float, float, float, float]:
    """(c, s, tx, ty) taking a point of the robot frame at ``pose_from`` into the robot frame at ``pose_to``:
    p_to = R(yaw_from − yaw_to) p + R(−yaw_to)(xy_from − xy_to)."""
    x0, y0, yaw0 = pose_from
    x, y, yaw = pose_to
    c, s = math.cos(yaw0 - yaw), math.sin(yaw0 - yaw)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return c, s, cy * (x0 - x) + sy * (y0 - y), cy * (y0 - y) - sy * (x0 - x)


def seen_free(points, c, s, tx, ty, ranges_m, first_rad, res_rad, full, tol_m) -> np.ndarray:
    """True for each point (moved into a scan's frame by (c, s, tx, ty)) that the scan's two beams on either
    side of its bearing both saw past, by more than ``tol_m``: the scan saw that place free.

    A point outside that scan's field of view, or beyond what its beams reached, is not seen free (unknown). For a
    static surface this is never true: between two beams a plane or a convex surface is no farther than the
    nearer of the two hits (up to a few µm), and a surface that was hidden behind something is farther."""
    n = len(ranges_m)
    if len(points) == 0 or n < 2:
        return np.zeros(len(points), dtype=bool)
    px, py = points[:, 0], points[:, 1]
    x = c * px - s * py + tx
    y = s * px + c * py + ty
    rho = np.sqrt(x * x + y * y)
    f = (np.arctan2(y, x) - first_rad) / res_rad
    k = np.floor(f)
    if full:
        j = k.astype(np.int64) % n
        j1 = (j + 1) % n
        inside = np.ones(len(points), dtype=bool)
    else:
        inside = (f >= 0.0) & (f <= n - 1.0)
        j = np.clip(k, 0.0, n - 2.0).astype(np.int64)
        j1 = j + 1
    return inside & (np.minimum(ranges_m[j], ranges_m[j1]) > rho + tol_m)


def moving_points(
    now: Scan, ref: Scan, now_to_ref, ref_to_now, tol_m, spread_m, min_evidence=2, reach_m=math.inf
) -> np.ndarray:
    """Which points of the scan ``now`` belong to something that moved since the scan ``ref`` (docs/method.md
    §7.5), as a bool mask over ``now.points_m``.

    Evidence of motion is a place that one scan saw occupied and the other saw free (:func:`seen_free`): a
    present point where the reference scan saw through (something came), or a reference point the present scan
    sees through (something left). A present point is moving when at least ``min_evidence`` such places lie
    within ``spread_m`` of it — a person is one thing, so its trailing side moves with its leading side, while a
    single flickering beam on a post thinner than the beam spacing is not enough. Both scans are of one LRF;
    the odometry poses give the frame changes. Only places within ``reach_m`` of the robot now are evidence
    (the memory keeps nothing beyond its radius, so nothing farther than that plus the spread can matter)."""
    pts, ref_pts = now.points_m, ref.points_m
    full = now.fov_rad >= TWO_PI - 1e-9
    first, res = float(now.angles_rad[0]), float(now.angles_rad[1] - now.angles_rad[0])
    c, s, tx, ty = ref_to_now
    ref_now = np.column_stack((c * ref_pts[:, 0] - s * ref_pts[:, 1] + tx, s * ref_pts[:, 0] + c * ref_pts[:, 1] + ty))
    r2 = reach_m * reach_m
    near = pts[:, 0] * pts[:, 0] + pts[:, 1] * pts[:, 1] <= r2
    near_ref = ref_now[:, 0] * ref_now[:, 0] + ref_now[:, 1] * ref_now[:, 1] <= r2
    came = np.zeros(len(pts), dtype=bool)
    left = np.zeros(len(ref_pts), dtype=bool)
    came[near] = seen_free(pts[near], *now_to_ref, ref.ranges_m, first, res, full, tol_m)
    left[near_ref] = seen_free(ref_pts[near_ref], *ref_to_now, now.ranges_m, first, res, full, tol_m)
    if came.sum() + left.sum() < min_evidence:
        return np.zeros(len(pts), dtype=bool)
    evidence = np.concatenate((pts[came], ref_now[left]))
    d2 = (pts[:, None, 0] - evidence[None, :, 0]) ** 2 + (pts[:, None, 1] - evidence[None, :, 1]) ** 2
    return (d2 <= spread_m * spread_m).sum(axis=1) >= min_evidence


class PointMemory:
    """Short-term memory of what left the field of view (docs/method.md §7.5).

    Per height, it holds the last scan's static points plus the remembered points that were out of view then,
    each with the time it was last seen, for ``memory_s`` seconds. A point that comes back into view is dropped
    (the new scan sees it, or sees something nearer in front of it), so each remembered point comes from the last
    scan that saw it. Points of something that moves (compared with the scan ``motion_window_s`` earlier) are
    never stored: a person who walked out of view is not remembered where it was; one who stands still is,
    like a wall. Odometry is exact in the simulator; nothing goes stale but by age."""

    def __init__(
        self,
        memory_s: float,
        keep_radius_m: float,
        motion_window_s: float = 0.0,
        motion_tolerance_m: float = 0.05,
        motion_spread_m: float = 0.5,
    ):
        self.memory_s = memory_s
        self.keep_radius_m = keep_radius_m  # beyond this a remembered point cannot touch any PMF: forget it
        self.motion_window_s = motion_window_s  # 0: no motion test, moving things are remembered like walls
        self.motion_tolerance_m = motion_tolerance_m
        self.motion_spread_m = motion_spread_m
        self._pts: list[np.ndarray] = []  # per height, robot frame at ``_pose`` (the previous step's)
        self._t: list[np.ndarray] = []
        self._pose: tuple[float, float, float] | None = None
        self._past: deque = deque()  # (t_s, pose, scans) of the last motion_window_s, for the motion test
        #: per height, the last update's moving points (a mask over that scan's points)
        self.moving_h: tuple[np.ndarray, ...] = ()

    def _reference(self, t_s: float):
        """The newest past (t, pose, scans) at least ``motion_window_s`` old, or None."""
        ref = None
        for past in self._past:
            if past[0] <= t_s - self.motion_window_s + 1e-9:
                ref = past
            else:
                break
        return ref

    def _moving(self, scans: list[Scan], pose, t_s: float) -> tuple[np.ndarray, ...]:
        ref = self._reference(t_s) if self.motion_window_s > 0 else None
        if ref is None:
            return tuple(np.zeros(len(s.points_m), dtype=bool) for s in scans)
        now_to_ref, ref_to_now = frame_change(pose, ref[1]), frame_change(ref[1], pose)
        compiled = kernels.get() if kernels.enabled() else None
        tol, spread = float(self.motion_tolerance_m), float(self.motion_spread_m)
        reach = float(self.keep_radius_m + spread)
        out = []
        for scan, past in zip(scans, ref[2]):
            if compiled is None:
                out.append(moving_points(scan, past, now_to_ref, ref_to_now, tol, spread, 2, reach))
                continue
            out.append(
                compiled.moving_points(  # the same, compiled (playground/_kernels_nb.py moving_points)
                    scan.points_m,
                    past.points_m,
                    scan.ranges_m,
                    past.ranges_m,
                    float(scan.angles_rad[0]),
                    float(scan.angles_rad[1] - scan.angles_rad[0]),
                    scan.fov_rad >= TWO_PI - 1e-9,
                    *now_to_ref,
                    *ref_to_now,
                    tol,
                    spread,
                    2,
                    reach,
                )
            )
        return tuple(out)

    def update(self, scans: list[Scan], pose: tuple[float, float, float], t_s: float) -> tuple[np.ndarray, ...]:
        """The points to use now, robot frame, per height: the scan plus what is remembered out of view."""
        if self._pose is None:
            self._pts = [np.empty((0, 2)) for _ in scans]
            self._t = [np.empty(0) for _ in scans]
            self._pose = pose
        self.moving_h = self._moving(scans, pose, t_s)
        if self.motion_window_s > 0:
            self._past.append((t_s, pose, scans))
            while len(self._past) > 1 and self._past[1][0] <= t_s - self.motion_window_s + 1e-9:
                self._past.popleft()
        # the previous robot frame in the present one
        c, s, tx, ty = frame_change(self._pose, pose)
        keep2 = self.keep_radius_m**2
        used = []
        compiled = kernels.get() if kernels.enabled() else None
        for i, scan in enumerate(scans):
            pts = scan.points_m
            if compiled is not None:  # the same, in one compiled call (playground/_kernels_nb.py remember)
                cand, t = compiled.remember(
                    self._pts[i],
                    self._t[i],
                    pts,
                    c,
                    s,
                    tx,
                    ty,
                    scan.range_m**2,
                    scan.fov_rad < TWO_PI,
                    math.cos(scan.fov_rad / 2),
                    keep2,
                    float(t_s),
                    float(self.memory_s),
                )
                if len(cand) == len(pts):
                    cand = pts
            else:
                stored = self._pts[i]
                px, py = stored[:, 0], stored[:, 1]
                rx, ry = c * px - s * py + tx, s * px + c * py + ty
                r2 = rx * rx + ry * ry
                # out of view: beyond the range, or |bearing| > fov/2, i.e. x < |p| cos(fov/2)
                out = r2 >= scan.range_m**2
                if scan.fov_rad < TWO_PI:
                    out |= rx < np.sqrt(r2) * math.cos(scan.fov_rad / 2)
                unseen = (out & (r2 <= keep2) & ((t_s - self._t[i]) <= self.memory_s)).nonzero()[0]
                if len(unseen):
                    cand = np.empty((len(pts) + len(unseen), 2))
                    cand[: len(pts)] = pts
                    cand[len(pts) :, 0] = rx.take(unseen)
                    cand[len(pts) :, 1] = ry.take(unseen)
                    t = np.empty(len(cand))
                    t[: len(pts)] = t_s
                    t[len(pts) :] = self._t[i].take(unseen)
                else:
                    cand = pts
                    t = np.full(len(pts), t_s)
            used.append(cand)
            moving = self.moving_h[i]
            if moving.any():  # used now, never stored
                keep = np.ones(len(cand), dtype=bool)
                keep[: len(pts)] = ~moving
                self._pts[i], self._t[i] = cand[keep], t[keep]
            else:
                self._pts[i], self._t[i] = cand, t
        self._pose = pose
        return tuple(used)
