"""The short-term memory and its motion test (docs/method.md §7.5): what walked out of view is not remembered,
what stands still is, and the compiled path is the numpy reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from playground import kernels
from playground.memory import PointMemory, frame_change, moving_points, seen_free
from playground.scene import load_scene
from playground.sensors import Scan
from playground.sim import Simulator

FOV = math.radians(240.0)
RES = math.radians(0.5)
RANGE = 4.0
ANGLES = -FOV / 2 + np.arange(int(round(FOV / RES)) + 1) * RES


def synthetic_scan(pose, circles=(), walls=()) -> Scan:
    """An exact LRF scan (240°, 0.5°, 4 m) from ``pose`` of circles (x, y, r) and wall segments, world frame."""
    return _scan_of(pose, circles, walls, FOV, RES, RANGE, 0.5, name="s")


def remembered(mem: PointMemory, scan: Scan, pose, t) -> np.ndarray:
    used = mem.update([scan], pose, t)[0]
    return used[len(scan.points_m) :]


@pytest.mark.parametrize("mode", kernels.MODES)
def test_a_person_who_walked_out_of_view_is_not_remembered_a_post_is(mode):
    """The robot drives along +x at 0.5 m/s; a person (r 0.25 m) walks the other way at 1 m/s along y = 1 and
    passes it, and a post at (0.8, −0.8) falls behind it: after 3 s both are out of the ±120° view (bearings
    146° and −131°), the person since 0.6 s."""
    wall = (-3.0, -2.0, 5.0, -2.0)
    out = {}
    dropped = 0
    with kernels.using(mode):
        for window in (0.0, 0.25):
            mem = PointMemory(2.0, 3.0, motion_window_s=window)
            for k in range(61):
                t = 0.05 * k
                pose = (0.5 * t, 0.0, 0.0)
                scan = synthetic_scan(pose, circles=[(3.0 - 1.0 * t, 1.0, 0.25), (0.8, -0.8, 0.1)], walls=[wall])
                old = remembered(mem, scan, pose, t) + [pose[0], 0.0]  # world frame (yaw 0)
                dropped += sum(len(d) for d in mem.dropped_h) if window else 0
            out[window] = old
    assert dropped >= 5  # the person's points that left the view were forgotten for moving, as they left
    near_person = lambda p: np.hypot(p[:, 0] - 0.9, p[:, 1] - 1.0) < 1.0  # noqa: E731 - where it left the view
    near_post = lambda p: np.hypot(p[:, 0] - 0.8, p[:, 1] + 0.8) < 0.2  # noqa: E731
    # without the motion test the person's last seen points stay behind as a wall
    assert near_person(out[0.0]).sum() >= 5
    # with it, none of them; the post, out of view now, is remembered either way
    assert near_person(out[0.25]).sum() == 0
    assert near_post(out[0.25]).sum() >= 3
    assert near_post(out[0.25]).sum() == near_post(out[0.0]).sum()


def test_a_person_standing_still_is_remembered_like_a_wall():
    mem = PointMemory(2.0, 3.0, motion_window_s=0.25, explain=True)
    for k in range(41):
        t = 0.05 * k
        yaw = min(t, 1.5) * 2.0  # turns left by 3 rad, the person ends behind
        scan = synthetic_scan((0.0, 0.0, yaw), circles=[(1.5, 0.0, 0.25)])
        old = remembered(mem, scan, (0.0, 0.0, yaw), t)
        assert not mem.moving_h[0].any() and not len(mem.dropped_h[0])
    assert len(old) >= 10


def test_seen_free_is_exact_for_a_static_wall_seen_from_two_poses():
    """A static surface is never seen free, even at grazing incidence: seen from another pose, each of its
    points lies no farther than the nearer beam either side (up to µm)."""
    wall = [(-3.0, 0.4, 4.0, 0.4), (2.0, -3.0, 2.0, 3.0)]
    a, b = (0.0, 0.0, 0.1), (0.3, -0.2, -0.4)
    sa, sb = synthetic_scan(a, walls=wall), synthetic_scan(b, walls=wall)
    free = seen_free(sb.points_m, *frame_change(b, a), sa.ranges_m, ANGLES[0], RES, False, 1e-3)
    assert not free.any()
    assert not moving_points(sb, sa.ranges_m, frame_change(b, a), frame_change(a, b), 0.05, 0.5).any()


def test_an_approaching_person_is_moving_and_the_wall_behind_is_not():
    wall = (3.5, -3.0, 3.5, 3.0)
    a, b = (0.0, 0.0, 0.0), (0.05, 0.0, 0.02)
    sa = synthetic_scan(a, circles=[(2.5, 0.3, 0.25)], walls=[wall])
    sb = synthetic_scan(b, circles=[(2.3, 0.3, 0.25)], walls=[wall])  # 0.2 m nearer in 0.25 s
    m = moving_points(sb, sa.ranges_m, frame_change(b, a), frame_change(a, b), 0.05, 0.5)
    on_person = sb.ranges_m[sb.hit] < 3.0
    assert m[on_person].all()
    # the wall farther than spread from the person stays static
    pw = sb.points_m
    far = np.hypot(pw[:, 0] + b[0] - 2.3, pw[:, 1] + b[1] - 0.3) > 0.25 + 0.5 + 0.1
    assert far.sum() > 50 and not m[far].any()


SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_the_compiled_motion_test_is_the_reference(seed):
    rng = np.random.default_rng(seed)
    kernels.get()
    circles = [(*rng.uniform(-3, 3, 2), rng.uniform(0.02, 0.5)) for _ in range(int(rng.integers(0, 8)))]
    walls = [tuple(rng.uniform(-4, 4, 4)) for _ in range(int(rng.integers(0, 4)))]
    steps = []
    pose = np.zeros(3)
    for k in range(12):
        pose = pose + rng.normal(0, [0.05, 0.05, 0.1])
        moved = [(x + rng.normal(0, 0.05), y + rng.normal(0, 0.05), r) for x, y, r in circles]
        circles = moved if rng.random() < 0.7 else circles
        steps.append((synthetic_scan(tuple(pose), circles, walls), tuple(float(v) for v in pose), 0.05 * k))
    spread = float(rng.uniform(0.0, 0.8))
    spacing = float(rng.choice([0.0, rng.uniform(0.005, 0.15)]))  # thinning (memory.thin) off or on
    travel = float(rng.choice([0.0, rng.uniform(0.0, 1.0)]))
    out = {}
    for m in kernels.MODES:
        with kernels.using(m):
            for explain in (False, True):
                mem = PointMemory(
                    0.5, 3.0, motion_window_s=0.1, motion_spread_m=spread, explain=explain, spacing_m=spacing,
                    memory_travel_m=travel,
                )  # fmt: skip
                out[m, explain] = [
                    (mem.update([s], p, t)[0], mem.moving_h[0] if explain else None, mem.dropped_h[0])
                    for s, p, t in steps
                ]
    for key in out:  # the points used and those forgotten for moving: the same on both paths, explained or not
        for (u_ref, _, d_ref), (u, _, d) in zip(out["numpy", False], out[key]):
            np.testing.assert_array_equal(u, u_ref)
            np.testing.assert_array_equal(d, d_ref)
    for (_, m_ref, _), (_, m_new, _) in zip(out["numpy", True], out["compiled", True]):
        np.testing.assert_array_equal(m_new, m_ref)


def _ghosts(sim: Simulator, ep) -> int:
    """Remembered points more than 5 cm from every obstacle and every mover where they are now."""
    radii = np.array([m.radius_m for m in sim.scene.movers])
    n = 0
    for r in ep.records:
        x, y, yaw = r.pose
        for i, scan in enumerate(r.scans):
            old = r.control.points_h[i][len(scan.points_m) :]
            if not len(old):
                continue
            p = np.column_stack((x + np.cos(yaw) * old[:, 0] - np.sin(yaw) * old[:, 1],
                                 y + np.sin(yaw) * old[:, 0] + np.cos(yaw) * old[:, 1]))  # fmt: skip
            seg = sim.sections[i].segments
            a, e = seg[None, :, :2], seg[None, :, 2:] - seg[None, :, :2]
            t = np.clip(((p[:, None] - a) * e).sum(-1) / (e * e).sum(-1), 0, 1)
            d = np.linalg.norm(p[:, None] - (a + t[..., None] * e), axis=-1).min(1)
            dm = (np.linalg.norm(p[:, None] - r.mover_xy[None], axis=-1) - radii).min(1)
            n += int((np.minimum(d, dm) > 0.05).sum())
    return n


def test_the_overtaking_scene_leaves_no_ghost_with_the_motion_test():
    """movers_overtaking: a person passes the robot and walks out of its view. Without the motion test the
    memory keeps where it was last seen (ghosts: remembered, but free now); with it, none."""
    counts = {}
    for window in (0.0, 0.25):
        sim = Simulator(load_scene("movers_overtaking").with_params(controller={"motion_window_s": window}))
        counts[window] = _ghosts(sim, sim.run(keep_records=True))
    assert counts[0.0] > 100
    assert counts[0.25] == 0


@pytest.mark.parametrize("mode", kernels.MODES)
def test_memory_travel_keeps_what_a_robot_that_stands_still_has_beside_it(mode):
    """A post seen ahead, then behind the robot (it turned in its first 0.5 s) while the robot only dithers
    (±1 mm a step) for 3 s: by time alone (memory 2 s) it is forgotten; with memory_travel 1 m it is still there; after
    1.5 m of travel it is forgotten too."""
    post = [(1.0, 0.0, 0.1)]

    def run(travel, steps, drive_from=None):
        mem = PointMemory(2.0, 3.0, motion_window_s=0.25, memory_travel_m=travel)
        for k in range(steps):
            t = 0.05 * k
            yaw = math.pi * min(1.0, t / 0.5)
            x = 0.001 * (-1) ** k if drive_from is None or k < drive_from else 0.05 * (k - drive_from)
            pose = (x, 0.0, yaw)
            old = remembered(mem, synthetic_scan(pose, circles=post), pose, t)
        near = np.hypot(old[:, 0] - (1.0 - pose[0]) * -1, old[:, 1]) < 0.2  # the post, robot frame (yaw π)
        return int(near.sum()), mem.travel_m

    with kernels.using(mode):
        by_time, _ = run(0.0, 70)  # 3.5 s: last seen at 0.5 s
        by_travel, travelled = run(1.0, 70)
        moved_on, far = run(1.0, 100, drive_from=60)  # 40 steps of 5 cm: 2 m along +x
    assert by_time == 0
    assert by_travel >= 3 and travelled < 1.0
    assert moved_on == 0 and far > 1.5


def _drive_past_wall(spacing: float, mode: str):
    """The robot drives along +x at 0.5 m/s (2.5 cm a step) for 4 s beside a wall at y = −1: what it remembers."""
    wall = [(-3.0, -1.0, 5.0, -1.0)]
    with kernels.using(mode):
        mem = PointMemory(2.0, 3.0, motion_window_s=0.25, memory_travel_m=1.0, spacing_m=spacing)
        for k in range(81):
            pose = (0.025 * k, 0.0, 0.0)
            old = remembered(mem, synthetic_scan(pose, walls=wall), pose, 0.05 * k)
    return old + np.array(pose[:2])  # world frame (yaw 0)


@pytest.mark.parametrize("mode", kernels.MODES)
def test_a_thinned_memory_keeps_a_wall_passed_slowly_covered(mode):
    """One remembered point per 3 cm, and no hole in the wall: the robot advances 2.5 cm a step, less than the
    spacing, so a rule that let each new sighting replace the one before would slide the wall's remembered part
    along with the robot and keep only its newest sliver (the first version did)."""
    full = _drive_past_wall(0.0, mode)
    thin = _drive_past_wall(0.03, mode)
    for pts in (full, thin):
        assert np.allclose(pts[:, 1], -1.0, atol=1e-9)  # on the wall
    xs = np.sort(thin[:, 0])
    span = xs[-1] - xs[0]
    assert abs(span - (full[:, 0].max() - full[:, 0].min())) < 0.06  # the same stretch of wall
    assert span > 1.0  # behind the view's edge to the memory's radius
    assert np.diff(xs).max() < 2 * 0.03  # no hole
    assert np.diff(xs).min() >= 0.03 - 1e-12  # one point per spacing
    assert len(thin) < len(full) / 2


@pytest.mark.parametrize("mode", kernels.MODES)
def test_thinning_bounds_what_a_dithering_robot_remembers(mode):
    """Paper situation C with the enclosing-circle model, remembering by travel: the robot dithers in front of
    obstacle 1 until the time-out, and every small motion adds the sliver of wall that just left the view.
    Unthinned that piled up to thousands of points; thinned, the memory holds one point per place."""
    counts = {}
    with kernels.using(mode):
        for spacing in (0.0, 0.03):
            scene = load_scene("paper_situation_c").with_params(
                controller={"model": "circle", "memory_travel_m": 1.0, "memory_spacing_m": spacing}
            )
            sim = Simulator(scene)
            n = []
            while not sim.done:
                r = sim.step()
                n.append(sum(len(p) - len(s.points_m) for p, s in zip(r.control.points_h, r.scans)))
            assert sim.status == "timeout"
            counts[spacing] = n
    assert max(counts[0.0]) > 3000
    assert max(counts[0.03]) < 300
    assert np.mean(counts[0.03]) > 20  # it still remembers


def _scan_of(pose, circles, walls, fov_rad, res_rad, range_m, height_m, name=None) -> Scan:
    """An exact scan from ``pose`` of circles (x, y, r) and wall segments (world frame) by an LRF of the given
    field of view, resolution, range and height."""
    full = fov_rad >= 2 * math.pi - 1e-9
    angles = -fov_rad / 2 + np.arange(int(round(fov_rad / res_rad)) + (0 if full else 1)) * res_rad
    x, y, yaw = pose
    dx, dy = np.cos(angles + yaw), np.sin(angles + yaw)
    r = np.full(len(angles), np.inf)
    for cx, cy, cr in circles:
        ox, oy = x - cx, y - cy
        b = ox * dx + oy * dy
        disc = b * b - (ox * ox + oy * oy - cr * cr)
        t = -b - np.sqrt(np.maximum(disc, 0.0))
        r = np.where((disc >= 0) & (t > 0), np.minimum(r, t), r)
    for ax, ay, bx, by in walls:
        ex, ey = bx - ax, by - ay
        den = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = ((ax - x) * ey - (ay - y) * ex) / den
            u = ((ax - x) * dy - (ay - y) * dx) / den
        r = np.where((np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1), np.minimum(r, t), r)
    hit = r <= range_m
    ranges = np.where(hit, r, range_m)
    pts = np.column_stack((ranges * np.cos(angles), ranges * np.sin(angles)))[hit]
    name = f"h{height_m}" if name is None else name
    return Scan(name, height_m, range_m, fov_rad, angles, ranges, hit, np.ascontiguousarray(pts))


def _as_scan_set(scans: list[Scan]):
    """The scans as an LrfArray hands them over (sensors.ScanSet): views of arrays that run over every LRF."""
    from playground.sensors import ScanSet

    pts = np.concatenate([s.points_m for s in scans])
    ranges = np.concatenate([s.ranges_m for s in scans])
    cut = np.cumsum([0] + [len(s.points_m) for s in scans], dtype=np.int64)
    beams = np.cumsum([0] + [len(s.ranges_m) for s in scans])
    views = [
        Scan(s.name, s.height_m, s.range_m, s.fov_rad, s.angles_rad, ranges[beams[i] : beams[i + 1]], s.hit,
             pts[cut[i] : cut[i + 1]])
        for i, s in enumerate(scans)
    ]  # fmt: skip
    return ScanSet.of(views, ranges, pts, cut)


@pytest.mark.parametrize("seed", range(6))
def test_every_height_in_one_compiled_call_is_the_reference_whatever_the_path_did_before(seed):
    """The compiled memory updates every height in one call (_kernels_nb.remember_all), its state kept in arrays.
    Three LRFs of different fields of view, resolutions and ranges (one a full circle) among moving and standing
    circles: the points used, the points forgotten for moving and the stacked points (each row the height's
    points, then padding far away) are the numpy reference's, whether the scans come as a sensors.ScanSet (the
    scans' arrays end to end) or as plain scans, and when the path changes between updates (the state turned
    from arrays into lists and back)."""
    from playground.fpm import FAR_M

    rng = np.random.default_rng(5000 + seed)
    kernels.get()
    lrfs = [(math.radians(240.0), math.radians(0.5), 4.0, 0.3), (2 * math.pi, math.radians(1.0), 3.0, 0.9),
            (math.radians(180.0), math.radians(0.75), 5.0, 1.2)]  # fmt: skip
    circles = [(*rng.uniform(-3, 3, 2), rng.uniform(0.05, 0.5)) for _ in range(int(rng.integers(2, 8)))]
    walls = [tuple(rng.uniform(-4, 4, 4)) for _ in range(int(rng.integers(1, 4)))]
    steps, pose = [], np.zeros(3)
    for k in range(16):
        pose = pose + rng.normal(0, [0.06, 0.06, 0.15])
        circles = [(x + rng.normal(0, 0.06), y + rng.normal(0, 0.06), r) if i % 2 else (x, y, r)
                   for i, (x, y, r) in enumerate(circles)]  # fmt: skip
        scans = [_scan_of(tuple(pose), circles, walls, *lrf) for lrf in lrfs]
        steps.append((scans, tuple(float(v) for v in pose), 0.05 * k))
    spacing = float(rng.choice([0.0, 0.03]))

    def run(paths, as_set):
        mem = PointMemory(0.6, 3.5, motion_window_s=0.1, spacing_m=spacing, memory_travel_m=0.2)
        out = []
        for (scans, p, t), path in zip(steps, paths):
            scans = _as_scan_set(scans) if as_set else scans
            with kernels.using(path):
                used = mem.update(scans, p, t)
                stacked = mem.take_stacked()
            out.append((used, mem.dropped_h, stacked))
        return out

    n = len(steps)
    ref = run(["numpy"] * n, False)
    assert sum(len(u) for used, _, _ in ref for u in used) > sum(len(s.points_m) for sc, _, _ in steps for s in sc)
    switching = (["compiled", "compiled", "numpy"] * 6, True), (["numpy", "compiled"] * 8, False)
    for paths, as_set in ((["compiled"] * n, False), (["compiled"] * n, True), *switching):
        got = run(paths[:n], as_set)
        for (u_ref, d_ref, _), (u, d, stacked), path in zip(ref, got, paths):
            for a, b in zip(u_ref, u):
                np.testing.assert_array_equal(b, a)
            for a, b in zip(d_ref, d):
                np.testing.assert_array_equal(b.reshape(-1, 2), a.reshape(-1, 2))
            if path == "compiled":  # each row: the height's points, then the padding
                assert stacked.shape[0] == 3 and stacked.shape[1] == max(1, max(len(x) for x in u))
                for i, x in enumerate(u):
                    np.testing.assert_array_equal(stacked[i, : len(x)], x)
                    assert (stacked[i, len(x) :] == FAR_M).all()
            else:
                assert stacked is None


@pytest.mark.parametrize("seed", range(3))
def test_a_number_of_the_memory_set_between_updates_is_the_one_the_compiled_update_uses(seed):
    """The compiled update takes the memory's numbers from a pack it makes once (PointMemory._beam_block); setting
    one again between two updates drops that pack, so the compiled path follows the new value as the reference
    does (and the new values do change what is used, so a pack left stale would show)."""
    rng = np.random.default_rng(7000 + seed)
    kernels.get()
    lrfs = [(math.radians(240.0), math.radians(0.5), 4.0, 0.3), (2 * math.pi, math.radians(1.0), 3.0, 0.9)]
    circles = [(*rng.uniform(-3, 3, 2), rng.uniform(0.05, 0.5)) for _ in range(int(rng.integers(3, 8)))]
    walls = [tuple(rng.uniform(-4, 4, 4)) for _ in range(int(rng.integers(1, 4)))]
    steps, pose = [], np.zeros(3)
    for k in range(16):
        pose = pose + rng.normal(0, [0.06, 0.06, 0.25])
        scans = [_scan_of(tuple(pose), circles, walls, *lrf) for lrf in lrfs]
        steps.append((scans, tuple(float(v) for v in pose), 0.05 * k))

    def run(path, change):
        mem = PointMemory(0.6, 3.5, motion_window_s=0.1, spacing_m=0.03, memory_travel_m=0.2)
        out = []
        for k, (scans, p, t) in enumerate(steps):
            if change and k == 6:
                mem.memory_s, mem.memory_travel_m, mem.keep_radius_m, mem.spacing_m = 0.1, 0.0, 1.5, 0.0
            with kernels.using(path):
                out.append([u.copy() for u in mem.update(_as_scan_set(scans), p, t)])
        return out

    ref, got, unchanged = run("numpy", True), run("compiled", True), run("numpy", False)
    for a, b in zip(ref, got):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(y, x)
    assert any(len(x) != len(y) for a, b in zip(ref, unchanged) for x, y in zip(a, b))
