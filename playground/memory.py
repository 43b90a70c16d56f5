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
from collections.abc import Sequence

import numpy as np

from . import kernels
from .angles import TWO_PI
from .fpm import FAR_M
from .sensors import Scan

_EMPTY = np.empty(0)
_NO_POSES = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the two scans' poses, unused where there is nothing to vet
_NO_POINTS = np.empty((0, 2))
MIN_EVIDENCE = 2  # the motion test's least number of places that saw through a point (moving_points)


class _Setting:
    """A number of the memory's, set at construction: setting it again also drops the compiled update's copy of
    the numbers (:meth:`PointMemory._beam_block` packs them once, not each step)."""

    def __set_name__(self, owner, name):
        self.key = "_" + name

    def __get__(self, obj, objtype=None):
        return self if obj is None else obj.__dict__[self.key]

    def __set__(self, obj, value):
        obj.__dict__[self.key] = value
        obj.__dict__["_beams"] = None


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
    now: Scan,
    ref_ranges_m: np.ndarray,
    now_to_ref,
    ref_to_now,
    tol_m,
    spread_m,
    min_evidence=MIN_EVIDENCE,
    reach_m=math.inf,
) -> np.ndarray:
    """Which points of the scan ``now`` belong to something that moved since the same LRF's earlier scan of
    ranges ``ref_ranges_m`` (docs/method.md §7.5), as a bool mask over ``now.points_m``.

    Evidence of motion is a place that one scan saw occupied and the other saw free (:func:`seen_free`): a
    present point where the reference scan saw through (something came), or a reference point the present scan
    sees through (something left). A present point is moving when at least ``min_evidence`` such places lie
    within ``spread_m`` of it — a person is one thing, so its trailing side moves with its leading side, while a
    single flickering beam on a post thinner than the beam spacing is not enough. Both scans are of one LRF;
    the odometry poses give the frame changes. Only places within ``reach_m`` of the robot now are evidence
    (the memory keeps nothing beyond its radius, so nothing farther than that plus the spread can matter)."""
    pts = now.points_m
    hit = ref_ranges_m < now.range_m  # the earlier scan's hits, and its points (r cos a, r sin a)
    ref_pts = np.column_stack(
        (ref_ranges_m[hit] * np.cos(now.angles_rad)[hit], ref_ranges_m[hit] * np.sin(now.angles_rad)[hit])
    )
    full = now.fov_rad >= TWO_PI - 1e-9
    first, res = float(now.angles_rad[0]), float(now.angles_rad[1] - now.angles_rad[0])
    c, s, tx, ty = ref_to_now
    ref_now = np.column_stack((c * ref_pts[:, 0] - s * ref_pts[:, 1] + tx, s * ref_pts[:, 0] + c * ref_pts[:, 1] + ty))
    r2 = reach_m * reach_m
    near = pts[:, 0] * pts[:, 0] + pts[:, 1] * pts[:, 1] <= r2
    near_ref = ref_now[:, 0] * ref_now[:, 0] + ref_now[:, 1] * ref_now[:, 1] <= r2
    came = np.zeros(len(pts), dtype=bool)
    left = np.zeros(len(ref_pts), dtype=bool)
    came[near] = seen_free(pts[near], *now_to_ref, ref_ranges_m, first, res, full, tol_m)
    left[near_ref] = seen_free(ref_pts[near_ref], *ref_to_now, now.ranges_m, first, res, full, tol_m)
    if came.sum() + left.sum() < min_evidence:
        return np.zeros(len(pts), dtype=bool)
    evidence = np.concatenate((pts[came], ref_now[left]))
    d2 = (pts[:, None, 0] - evidence[None, :, 0]) ** 2 + (pts[:, None, 1] - evidence[None, :, 1]) ** 2
    return (d2 <= spread_m * spread_m).sum(axis=1) >= min_evidence


def thin(rx, ry, kept: np.ndarray, n_fresh: int, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The remembered points thinned to one per ``spacing_m`` (docs/method.md §7.5). ``kept`` (ascending indices
    into rx, ry) are the points to remember, the first ``n_fresh`` indices the last scan's, the rest remembered
    before. A newly remembered point closer than ``spacing_m`` to an older remembered one is dropped, and the
    older one counts as seen again (the place is kept where it was first remembered, so a wall passed slowly
    does not shrink into its newest sighting). Of the others, nearest to the robot first (a mirrored scene makes
    the mirrored choice), each closer than ``spacing_m`` to one taken before it is dropped. The older ones are
    already that far apart, so what is kept stays so: at most one point per place however long the robot
    dithers. Returns (the indices kept, ascending; the older ones seen again)."""
    sp2 = spacing_m * spacing_m
    new, old = kept[kept < n_fresh], kept[kept >= n_fresh]
    if not len(new):
        return kept, new
    dx = rx[old][None, :] - rx[new][:, None]
    dy = ry[old][None, :] - ry[new][:, None]
    close = dx * dx + dy * dy < sp2  # (new, old)
    again = old[close.any(axis=0)]
    new = new[~close.any(axis=1)]
    new = new[np.argsort(rx[new] * rx[new] + ry[new] * ry[new], kind="stable")]
    acc: list[int] = []
    for i in new:  # greedy (a few dozen points leave the view at a step)
        if acc:
            a = np.array(acc)
            ax, ay = rx[a] - rx[i], ry[a] - ry[i]
            if (ax * ax + ay * ay < sp2).any():
                continue
        acc.append(int(i))
    return np.concatenate((np.sort(np.array(acc, dtype=np.int64)), old)), again


class PointMemory:
    """Short-term memory of what left the field of view (docs/method.md §7.5).

    Per height, it holds the last scan's points plus the remembered points that were out of view then, each
    with the time (and odometry path length) at which it was last seen, for ``memory_s`` seconds (or
    ``memory_travel_m`` of travel). A point that comes back into view is dropped (the new scan sees it, or sees
    something nearer in front of it), so each remembered point comes from the last scan that saw it. A point of
    the last scan that leaves the view is vetted before it is remembered: if it belonged to something that
    moved (that scan against the one ``motion_window_s`` before it, :func:`moving_points`) it is not kept, so a
    person who walked out of view is not remembered where it was; one who stands still is, like a wall. Only
    those few points are vetted, not every scan: what matters is what would be remembered (``explain`` also
    judges every scan whole, for the record). What is remembered is thinned to one point per ``spacing_m``
    (:func:`thin`), so a robot that dithers does not pile up copies of the same wall. Odometry is exact in the
    simulator."""

    memory_s = _Setting()
    keep_radius_m = _Setting()
    motion_tolerance_m = _Setting()
    motion_spread_m = _Setting()
    memory_travel_m = _Setting()
    spacing_m = _Setting()

    def __init__(
        self,
        memory_s: float,
        keep_radius_m: float,
        motion_window_s: float = 0.0,
        motion_tolerance_m: float = 0.05,
        motion_spread_m: float = 0.5,
        memory_travel_m: float = 0.0,
        explain: bool = False,
        spacing_m: float = 0.0,
    ):
        self.memory_s = memory_s
        self.keep_radius_m = keep_radius_m  # beyond this a remembered point cannot touch any PMF: forget it
        self.motion_window_s = motion_window_s  # 0: no motion test, moving things are remembered like walls
        self.motion_tolerance_m = motion_tolerance_m
        self.motion_spread_m = motion_spread_m
        self.memory_travel_m = memory_travel_m  # and kept while the robot has travelled less than this since
        self.explain = explain
        self.spacing_m = spacing_m  # > 0: one remembered point per this much (thin)
        self.travel_m = 0.0  # the odometry path length so far
        self._pts: list[np.ndarray] = []  # per height, robot frame at ``_pose`` (the previous step's)
        self._t: list[np.ndarray] = []
        self._s: list[np.ndarray] = []  # per point, the odometry path length when it was last seen
        self._fresh: list[int] = []  # per height, how many of the stored points (the first) are the last scan's
        #: the same state on the compiled path, every height in arrays (_kernels_nb.remember_all's): the block
        #: (2H + 1, M, 2: the points stacked, their times and path lengths, the points forgotten for moving), the
        #: counts (2H + 1: the first H how many points each height holds) and the last scan's cut (H + 1: the
        #: first of each height's points are its);
        #: None where the lists above hold the state (the numpy path; :meth:`_state_as_lists` turns one into the
        #: other if the path changes between two updates)
        self._block: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._pose: tuple[float, float, float] | None = None
        #: (t_s, pose, ranges per height, every beam's range end to end) of recent scans, for the motion test
        self._past: deque = deque()
        self._cos_sin: list[tuple[np.ndarray, np.ndarray]] = []  # per height, of the beam angles
        #: the compiled update's LRF constants (see :meth:`_beam_block`): how many LRFs, and the float and int
        #: buffers of their pack (kernels.pack; None: not made yet)
        self._beams: tuple[int, np.ndarray, np.ndarray] | None = None
        #: per height, the points of the last scan that left the view at this update and were not remembered
        #: because they moved (robot frame now)
        self.dropped_h: tuple[np.ndarray, ...] = ()
        #: ``explain``: per height, which points of this update's scan move (a mask over its points); else ()
        self.moving_h: tuple[np.ndarray, ...] = ()
        #: compiled path: the last update's points of every height as fpm.stack_points stacks them (None: not made,
        #: or taken by :meth:`take_stacked`: not part of the memory's state)
        self.stacked: np.ndarray | None = None

    def _reference(self, t_s: float):
        """The newest past (t, pose, ranges per height) at least ``motion_window_s`` older than ``t_s``, or None."""
        ref = None
        for past in self._past:
            if past[0] <= t_s - self.motion_window_s + 1e-9:
                ref = past
            else:
                break
        return ref

    def _test_args(self, scans):
        """(tol, spread, reach) of the motion test; the beams' cos and sin cached per height."""
        if len(self._cos_sin) != len(scans):
            self._cos_sin = [(np.cos(s.angles_rad), np.sin(s.angles_rad)) for s in scans]
        tol, spread = float(self.motion_tolerance_m), float(self.motion_spread_m)
        return tol, spread, float(self.keep_radius_m + spread)

    def _moving_whole(self, scans: Sequence[Scan], pose, t_s: float) -> tuple[np.ndarray, ...]:
        """``explain``: every point of these scans judged (the record's ``moving_h``)."""
        ref = self._reference(t_s) if self.motion_window_s > 0 else None
        if ref is None:
            return tuple(np.zeros(len(s.points_m), dtype=bool) for s in scans)
        tol, spread, reach = self._test_args(scans)
        now_to_ref, ref_to_now = frame_change(pose, ref[1]), frame_change(ref[1], pose)
        return tuple(
            self._vet(scan, scan.points_m, scan.ranges_m, past, cs, now_to_ref, ref_to_now, tol, spread, reach, None)
            for scan, past, cs in zip(scans, ref[2], self._cos_sin)
        )

    @staticmethod
    def _vet(scan, pts, ranges, ref_ranges, cos_sin, to_ref, to_now, tol, spread, reach, cand) -> np.ndarray:
        """Which of the points ``pts`` of a scan (ranges ``ranges``; ``cand``: only these indices, None: all) move,
        against the earlier ranges ``ref_ranges`` of the same LRF. Compiled only for a whole scan (``explain``):
        the compiled vetting of candidates runs inside ``remember_all``."""
        if cand is None and kernels.enabled():
            return kernels.get().moving_points(  # the same, compiled (playground/_kernels_nb.py)
                pts, np.arange(len(pts), dtype=np.int64), ranges, ref_ranges, cos_sin[0], cos_sin[1],
                float(scan.range_m), float(scan.angles_rad[0]), float(scan.angles_rad[1] - scan.angles_rad[0]),
                scan.fov_rad >= TWO_PI - 1e-9, *to_ref, *to_now, tol, spread, MIN_EVIDENCE, reach, True,
            )  # fmt: skip
        # the reference: the whole scan judged, the candidates read off it
        like = Scan(scan.name, scan.height_m, scan.range_m, scan.fov_rad, scan.angles_rad, ranges, None, pts)
        whole = moving_points(like, ref_ranges, to_ref, to_now, tol, spread, MIN_EVIDENCE, reach)
        return whole if cand is None else whole[cand]

    def take_stacked(self) -> np.ndarray | None:
        """The last update's stacked points (compiled path; None otherwise), handed over once: the memory keeps no
        reference to them, so a snapshot of its state does not carry them."""
        stacked, self.stacked = self.stacked, None
        return stacked

    def update(self, scans: Sequence[Scan], pose: tuple[float, float, float], t_s: float) -> tuple[np.ndarray, ...]:
        """The points to use now, robot frame, per height: the scan plus what is remembered out of view."""
        if self._pose is None:
            self._pts = [np.empty((0, 2)) for _ in scans]
            self._t = [np.empty(0) for _ in scans]
            self._s = [np.empty(0) for _ in scans]
            self._fresh = [0 for _ in scans]
            self._block = None
            self._pose = pose
        # the last scan and the one motion_window_s before it, to vet the last scan's points that leave the view
        last = self._past[-1] if self._past else None
        ref = self._reference(last[0]) if last is not None and self.motion_window_s > 0 else None
        self.moving_h = self._moving_whole(scans, pose, t_s) if self.explain else ()
        self.travel_m += math.hypot(pose[0] - self._pose[0], pose[1] - self._pose[1])
        s_now, t_s = float(self.travel_m), float(t_s)
        self.stacked = None
        ranges_all = getattr(scans, "ranges_all", None)  # sensors.ScanSet: the scans' arrays end to end
        if kernels.enabled():  # every height in one compiled call (_kernels_nb.remember_all)
            if ranges_all is None:  # scans made by hand: join their arrays
                ranges_all = np.concatenate([sc.ranges_m for sc in scans]) if scans else _EMPTY
                points_all = np.concatenate([sc.points_m for sc in scans]) if scans else _NO_POINTS
                cut = np.cumsum([0] + [len(sc.points_m) for sc in scans], dtype=np.int64)
            else:
                points_all, cut = scans.points_all, scans.cut
            beams = self._beams
            if beams is None or beams[0] != len(scans):
                beams = self._beam_block(scans)
            block = self._block if self._block is not None and len(self._block[2]) == len(scans) + 1 else None
            stored, counts_prev, cut_prev = block if block is not None else self._state_as_block(len(scans))
            if ref is not None:  # the frame changes are the kernel's to work out, from the poses
                r_last, r_ref, poses = last[3], ref[3], (*last[1], *ref[1])
            else:  # nothing to vet: the beams and the poses go unused
                r_last = r_ref = _EMPTY
                poses = _NO_POSES
            n_h = len(scans)
            counts = np.empty(2 * n_h + 1, dtype=np.int64)
            block = kernels.get().remember_all(
                stored, counts_prev, cut_prev, points_all, cut, r_last, r_ref, beams[1], beams[2], ref is not None,
                *self._pose, *pose, t_s, s_now, *poses, counts,
            )  # fmt: skip
            cl = counts.tolist()
            used = tuple([block[i, : cl[i]] for i in range(n_h)])
            if cl[2 * n_h]:
                gone = block[2 * n_h]
                self.dropped_h = tuple([gone[cl[n_h + i] : cl[n_h + i + 1]] for i in range(n_h)])
            else:  # (nothing forgotten, the usual case)
                self.dropped_h = tuple([_NO_POINTS] * n_h)
            self._block = (block, counts, cut)
            self._pts = None  # the state is the block's (_state_as_lists makes the lists again)
            self.stacked = block[:n_h]  # padded far away by the kernel, as fpm.stack_points pads
        else:
            if self._pts is None:
                self._state_as_lists()
            vet = None  # the motion test's frame changes and numbers (tol, spread, reach)
            if ref is not None:
                vet = (frame_change(last[1], ref[1]), frame_change(ref[1], last[1]), self._test_args(scans))
            c, s, tx, ty = frame_change(self._pose, pose)  # the previous robot frame in the present one
            keep2, travel, spacing = self.keep_radius_m**2, float(self.memory_travel_m), float(self.spacing_m)
            used = self._update_reference(scans, ref, last, vet, c, s, tx, ty, keep2, t_s, s_now, travel, spacing)
        if self.motion_window_s > 0:
            if ranges_all is None:
                ranges_all = np.concatenate([sc.ranges_m for sc in scans]) if scans else _EMPTY
            self._past.append((t_s, pose, tuple([sc.ranges_m for sc in scans]), ranges_all))
            while len(self._past) > 1 and self._past[1][0] <= t_s - self.motion_window_s + 1e-9:
                self._past.popleft()
        self._pose = pose
        return used

    def _update_reference(self, scans, ref, last, vet, c, s, tx, ty, keep2, t_s, s_now, travel, spacing):
        """The numpy reference of :meth:`update`'s compiled call, height by height, on the lists' state; ``vet``:
        (last scan → reference frame change, its inverse, (tol, spread, reach)), None without a reference scan."""
        used, dropped = [], []
        for i, scan in enumerate(scans):
            pts = scan.points_m
            stored, t_st, s_st = self._pts[i], self._t[i], self._s[i]
            n_fresh = self._fresh[i]
            if vet is not None and n_fresh > 0:
                # the last scan's points that would be remembered now: vetted, the moving ones forgotten
                gone = self._forget(i, scan, stored, c, s, tx, ty, keep2, last, ref, *vet)
                if len(gone):
                    gx, gy = stored[gone, 0], stored[gone, 1]
                    dropped.append(np.column_stack((c * gx - s * gy + tx, s * gx + c * gy + ty)))
                    keep = np.ones(len(stored), dtype=bool)
                    keep[gone] = False
                    stored, t_st, s_st = stored[keep], t_st[keep], s_st[keep]
                    n_fresh -= len(gone)
            if len(dropped) < i + 1:
                dropped.append(np.empty((0, 2)))
            px, py = stored[:, 0], stored[:, 1]
            rx, ry = c * px - s * py + tx, s * px + c * py + ty
            r2 = rx * rx + ry * ry
            young = ((t_s - t_st) <= self.memory_s) | ((s_now - s_st) <= travel)
            unseen = (self._out_of_view(rx, ry, scan) & (r2 <= keep2) & young).nonzero()[0]
            if spacing > 0 and len(unseen):
                unseen, again = thin(rx, ry, unseen, n_fresh, spacing)
                if len(again):  # those places were seen again by the last scan
                    t_st, s_st = t_st.copy(), s_st.copy()
                    t_st[again], s_st[again] = t_st[0], s_st[0]
            if len(unseen):
                cand_pts = np.empty((len(pts) + len(unseen), 2))
                cand_pts[: len(pts)] = pts
                cand_pts[len(pts) :, 0] = rx.take(unseen)
                cand_pts[len(pts) :, 1] = ry.take(unseen)
                t = np.empty(len(cand_pts))
                t[: len(pts)] = t_s
                t[len(pts) :] = t_st.take(unseen)
                sv = np.empty(len(cand_pts))
                sv[: len(pts)] = s_now
                sv[len(pts) :] = s_st.take(unseen)
            else:
                cand_pts = pts
                t = np.full(len(pts), t_s)
                sv = np.full(len(pts), s_now)
            used.append(cand_pts)
            self._pts[i], self._t[i], self._s[i], self._fresh[i] = cand_pts, t, sv, len(pts)
        self.dropped_h = tuple(dropped)
        return tuple(used)

    def _beam_block(self, scans):
        """The compiled update's LRF constants (:attr:`_beams`; they do not change within an episode): per LRF its
        range², whether its field of view is limited, cos of half of it, its range, first beam angle, resolution
        and whether it sees the full circle; where each LRF's beams start; every beam's cos and sin."""
        lrf = np.array(
            [
                [
                    s.range_m**2,
                    s.fov_rad < TWO_PI,
                    math.cos(s.fov_rad / 2),
                    s.range_m,
                    s.angles_rad[0] if len(s.angles_rad) > 1 else 0.0,
                    s.angles_rad[1] - s.angles_rad[0] if len(s.angles_rad) > 1 else 1.0,
                    s.fov_rad >= TWO_PI - 1e-9,
                ]
                for s in scans
            ],
            dtype=float,
        ).reshape(len(scans), 7)
        beam_cut = np.cumsum([0] + [len(sc.angles_rad) for sc in scans], dtype=np.int64)
        angles = np.concatenate([sc.angles_rad for sc in scans]) if scans else _EMPTY
        tol, spread, reach = self._test_args(scans)
        numbers = np.array(  # _kernels_nb.remember_all's, in its order
            [
                self.keep_radius_m**2, float(self.memory_s), float(self.memory_travel_m), float(self.spacing_m), tol,
                spread, float(MIN_EVIDENCE), reach,
            ]
        )  # fmt: skip
        self._beams = (len(scans), *kernels.pack((lrf, beam_cut, np.cos(angles), np.sin(angles), numbers))[:2])
        return self._beams

    def _state_as_block(self, n_h: int):
        """The lists' state (or none) as the compiled update's state (:attr:`_block`: the block, as
        _kernels_nb.remember_all lays it out, the counts and the last scan's cut)."""
        lists = self._pts if self._pts is not None and len(self._pts) == n_h else None
        n = [len(p) for p in lists] if lists is not None else [0] * n_h
        m = max([1, *n])
        stored = np.full((2 * n_h + 1, m, 2), FAR_M)
        stored[n_h : 2 * n_h] = 0.0
        for i in range(n_h):
            if n[i]:
                stored[i, : n[i]] = self._pts[i]
                stored[n_h + i, : n[i], 0] = self._t[i]
                stored[n_h + i, : n[i], 1] = self._s[i]
        counts = np.zeros(2 * n_h + 1, dtype=np.int64)
        counts[:n_h] = n
        fresh = self._fresh if lists is not None else [0] * n_h
        return stored, counts, np.cumsum([0, *fresh], dtype=np.int64)

    def _state_as_lists(self) -> None:
        """The compiled update's state as the lists' state (the numpy path after the compiled one)."""
        stored, counts, cut = self._block
        n_h = len(cut) - 1
        n = counts[:n_h].tolist()
        self._pts = [stored[i, : n[i]] for i in range(n_h)]
        self._t = [stored[n_h + i, : n[i], 0].copy() for i in range(n_h)]
        self._s = [stored[n_h + i, : n[i], 1].copy() for i in range(n_h)]
        self._fresh = [int(cut[i + 1] - cut[i]) for i in range(n_h)]
        self._block = None

    def _forget(self, i, scan, stored, c, s, tx, ty, keep2, last, ref, to_ref, to_last, test) -> np.ndarray:
        """Indices of the last scan's stored points (the first ``_fresh[i]``) that leave the view now and moved
        (the numpy reference of the vetting in _kernels_nb.remember_all); ``test``: (tol, spread, reach)."""
        tol, spread, reach = test
        n = self._fresh[i]
        px, py = stored[:n, 0], stored[:n, 1]
        rx, ry = c * px - s * py + tx, s * px + c * py + ty
        cand = np.flatnonzero(self._out_of_view(rx, ry, scan) & (rx * rx + ry * ry <= keep2))
        if not len(cand):
            return cand
        moving = self._vet(scan, stored[:n], last[2][i], ref[2][i], None, to_ref, to_last, tol, spread, reach, cand)
        return cand[moving]

    @staticmethod
    def _out_of_view(rx: np.ndarray, ry: np.ndarray, scan: Scan) -> np.ndarray:
        """Beyond the range, or |bearing| > fov/2, i.e. x < |p| cos(fov/2) (the compiled remember's test)."""
        r2 = rx * rx + ry * ry
        out = r2 >= scan.range_m**2
        if scan.fov_rad < TWO_PI:
            out |= rx < np.sqrt(r2) * math.cos(scan.fov_rad / 2)
        return out
