"""The compiled kernels (playground/_kernels_nb.py) against the numpy reference they replace (docs/method.md §13):
hypothesis on random inputs, bit for bit where the reference is numpy, and whole scenes on both paths.

Each test runs the reference under ``kernels.using("numpy")`` and the kernel under ``kernels.using("compiled")``.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import shapely
from conftest import SCENES
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from playground import fpm, kernels
from playground.memory import PointMemory
from playground.scene import load_scene, loads_scene
from playground.sensors import Lrf, LrfArray, Scan
from playground.sim import Simulator
from playground.specs import SensorSpec
from playground.world import World

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    kernels.get()  # compile (or load) once, outside any hypothesis deadline


def both(f, *args, **kw):
    with kernels.using("numpy"):
        ref = f(*args, **kw)
    with kernels.using("compiled"):
        new = f(*args, **kw)
    return ref, new


def assert_same(ref, new):
    if isinstance(ref, tuple):
        assert len(ref) == len(new)
        for r, n in zip(ref, new):
            assert_same(r, n)
    else:
        np.testing.assert_array_equal(np.asarray(new), np.asarray(ref))


seeds = st.integers(0, 2**32 - 1)


def random_circles(rng, n_heights):
    centres, radii = [], []
    for _ in range(n_heights):
        n = int(rng.choice([0, 1, 1, 3, 6]))
        centres.append(rng.uniform(-0.5, 0.5, (n, 2)))
        radii.append(rng.uniform(0.02, 0.35, n))
    return fpm.CircleRows(centres, radii)


def random_points(rng, n_heights):
    pts = []
    for _ in range(n_heights):
        n = int(rng.integers(0, 120))
        p = rng.uniform(-4, 4, (n, 2))
        if n and rng.random() < 0.3:  # some right on a circle centre, some at the same place
            p[0] = 0.0
            p[-1] = p[0]
        pts.append(p)
    return pts


# ---------------------------------------------------------------------------------------------
# the obstacle PMF


@SETTINGS
@given(seeds, st.integers(1, 4), st.sampled_from([90, 360, 720]), st.sampled_from([math.radians(240), 2 * math.pi]))
def test_obstacle_pmf_is_the_reference_bit_for_bit(seed, n_heights, k, fov):
    rng = np.random.default_rng(seed)
    circles = random_circles(rng, n_heights)
    phi = fpm.direction_grid(2 * math.pi / k)
    outside = np.array([fpm.fov_mask(phi, fov)] * n_heights)
    d_s, influence = float(rng.uniform(0.05, 0.4)), float(rng.uniform(0.5, 3.0))
    stacked = fpm.stack_points(random_points(rng, n_heights))
    within = influence + 0.9
    near_ref, near_new = both(fpm.near_points, stacked, within)
    assert_same(near_ref, near_new)
    ref, new = both(fpm.mu_obstacle_heights, near_ref, circles, phi, outside, d_s, influence)
    assert_same(ref, new)
    ref, new = both(fpm.mu_obstacle_heights, stacked, circles, phi, outside, d_s, influence)  # far points kept
    assert_same(ref, new)


def test_a_notch_narrower_than_a_bin_and_a_point_on_a_centre():
    phi = fpm.direction_grid(math.radians(1.0))
    for pts, c, r in [
        ([[3.9, 0.0013]], [[0.0, 0.0]], [0.001]),
        ([[0.0, 0.0]], [[0.0, 0.0]], [0.3]),
        ([[0.2, 0.1]], [[0.2, 0.1]], [0.1]),
    ]:
        ref, new = both(fpm.mu_obstacle, np.array(pts), np.array(c), np.array(r), phi, math.radians(240), 0.01, 4.0)
        assert_same(ref, new)


# ---------------------------------------------------------------------------------------------
# rotation: L_a, L_r, eq. (6), h(ψ), the turning limit; the goal PMF


@SETTINGS
@given(seeds, st.integers(1, 3))
def test_movable_widths_are_the_reference(seed, n):
    rng = np.random.default_rng(seed)
    stacked = fpm.stack_points(random_points(rng, n))
    phi_g = float(rng.uniform(-math.pi, math.pi))
    for alpha in (4.0, rng.uniform(1, 5, n)):
        assert_same(*both(fpm.movable_widths, stacked, phi_g, float(rng.uniform(0.5, 3)), alpha))


@SETTINGS
@given(seeds)
def test_turn_limit_is_the_reference(seed):
    rng = np.random.default_rng(seed)
    c = rng.uniform(-0.5, 0.5, (int(rng.integers(1, 7)), 2))
    r = rng.uniform(0.02, 0.35, len(c))
    pts = rng.uniform(-1.5, 1.5, (int(rng.integers(0, 200)), 2))
    for sweep in (0.0, float(rng.uniform(-1, 1)), float(rng.uniform(-0.05, 0.05))):
        for keep in (0.0, 0.2):
            assert_same(*both(fpm.turn_limit_factor, c, r, pts, sweep, keep))


@SETTINGS
@given(seeds, st.sampled_from([90, 360]))
def test_small_pmfs_are_the_reference(seed, k):
    rng = np.random.default_rng(seed)
    phi = fpm.direction_grid(2 * math.pi / k)
    cs = (np.cos(phi), np.sin(phi))
    g = float(rng.uniform(-math.pi, math.pi))
    assert_same(*both(fpm.mu_goal, phi, g, float(rng.uniform(0, 5)), 0.5, 0.3))
    mu = rng.uniform(0, 1, k)
    for zeta in (0.0, math.radians(10), math.radians(50), 1.5 * math.pi, 2.0 * math.pi):  # up to n = K
        assert_same(*both(fpm.orientation_score, mu, zeta))
    c = rng.uniform(-0.5, 0.5, (int(rng.integers(1, 7)), 2))
    r = rng.uniform(0.02, 0.35, len(c))
    widths_ref, widths_new = both(fpm.robot_width, c, r, phi, g, cs)
    assert_same(widths_ref, widths_new)
    for d_r in (0.0, 0.2):
        assert_same(*both(fpm.mu_obstacle_rot, float(rng.uniform(0, 3)), widths_ref, 0.2, d_r))


@SETTINGS
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=50))
def test_wrap_is_numpys_floored_modulo(xs):
    from playground.angles import wrap

    a = np.array(xs, dtype=float)
    with np.errstate(invalid="ignore"):
        ref = (a + math.pi) % (2 * math.pi) - math.pi
        with kernels.using("compiled"):
            np.testing.assert_array_equal(wrap(a), ref)
            assert all(np.array_equal(wrap(float(x)), r, equal_nan=True) for x, r in zip(a, ref))


@SETTINGS
@given(seeds)
def test_the_memory_is_the_reference(seed):
    rng = np.random.default_rng(seed)

    def scan(n):
        pts = rng.uniform(-3, 3, (n, 2))
        return Scan("s", 0.5, 4.0, math.radians(240), np.zeros(1), np.zeros(1), np.zeros(1, bool), pts)

    steps = [
        (
            [scan(int(rng.integers(0, 80))), scan(int(rng.integers(0, 80)))],
            (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(-3, 3))),
            0.05 * i,
        )
        for i in range(6)
    ]
    out = {}
    for m in kernels.MODES:
        with kernels.using(m):
            mem = PointMemory(0.12, 2.5)
            out[m] = [mem.update(s, pose, t) for s, pose, t in steps]
    assert_same(tuple(out["numpy"]), tuple(out["compiled"]))


# ---------------------------------------------------------------------------------------------
# the LRFs and the ground truth on random worlds


def random_world(rng, n=12) -> World:
    lines = []
    for i in range(n):
        kind = rng.integers(0, 3)
        x, y = rng.uniform(-4, 4, 2)
        z = float(rng.choice([0.0, 0.0, 0.5]))
        if kind == 0:
            sx, sy = rng.uniform(0.05, 2.0, 2)
            lines.append(
                f"  - {{name: o{i}, box: [{sx}, {sy}, {rng.uniform(0.2, 1.5)}], x: {x}, y: {y}, z_min: {z}, "
                f"yaw_deg: {rng.uniform(-180, 180)}}}"
            )
        elif kind == 1:
            lines.append(f"  - {{name: o{i}, cylinder: [{rng.uniform(0.05, 0.6)}, 1.0], x: {x}, y: {y}, z_min: {z}}}")
        else:
            lines.append(
                f"  - {{name: o{i}, polygon: [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], holes: "
                f"[[[0.2, 0.2], [0.6, 0.2], [0.6, 0.6], [0.2, 0.6]]], height: 1.0, x: {x}, y: {y}, "
                f"yaw_deg: {rng.uniform(-180, 180)}}}"
            )
    text = f"""
name: random world
robot:
  start: {{x: 100.0, y: 100.0, yaw_deg: 0.0}}
  goal: {{x: 110.0, y: 100.0}}
  body: {{radius: 0.3, height: 1.2}}
  arms: {{angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}}
  baggage: {{length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}}
sensors:
  - {{name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.01}}
  - {{name: arms, height: 0.60, range: 3.0, fov_deg: 360, resolution_deg: 1.0}}
obstacles:
{chr(10).join(lines)}
"""
    return loads_scene(text)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seeds)
def test_lrf_scans_are_the_reference(seed):
    rng = np.random.default_rng(seed)
    sc = random_world(rng)
    world = World.from_scene(sc)
    sections = [world.section(s.height_m) for s in sc.sensors]
    noisy = LrfArray([Lrf(s) for s in sc.sensors], sections)  # cast, noise, hits: two compiled calls
    quiet = LrfArray([Lrf(replace(s, noise_std_m=0.0)) for s in sc.sensors], sections)  # one call (lrf_scan)
    assert noisy.noisy and not quiet.noisy
    for arr in (noisy, quiet):
        for _ in range(10):
            pose = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), float(rng.uniform(-4, 4)))
            s_ref, s_new = both(lambda p=pose, a=arr: a.scan(p, np.random.default_rng(seed)))
            for a, b in zip(s_ref, s_new):
                assert_same((a.ranges_m, a.hit, a.points_m), (b.ranges_m, b.hit, b.points_m))


def test_lrf_scans_with_the_grid_index_are_the_reference():
    rng = np.random.default_rng(5)
    segs = rng.uniform(-30, 30, (3000, 2))
    segs = np.hstack([segs, segs + rng.uniform(-0.5, 0.5, (3000, 2))])
    from playground.world import Section

    sec = Section(0.3, segs, np.zeros(len(segs), dtype=int), np.zeros(len(segs)))
    arr = LrfArray([Lrf(SensorSpec("s", 0.3, 4.0, math.radians(240), math.radians(0.5), 0.0))], [sec])
    assert arr.cell_index is not None
    for _ in range(20):
        pose = (float(rng.uniform(-30, 30)), float(rng.uniform(-30, 30)), float(rng.uniform(-4, 4)))
        a, b = (s[0] for s in both(arr.scan, pose, None))
        assert_same((a.ranges_m, a.hit, a.points_m), (b.ranges_m, b.hit, b.points_m))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seeds)
def test_ground_truth_is_shapely_distance(seed):
    """The compiled polygon distance against shapely (GEOS) at random poses, touching and overlapping ones
    included: the same distance to 1e-12, the same part and obstacle where the nearest pair is unique."""
    rng = np.random.default_rng(seed)
    sc = random_world(rng)
    world = World.from_scene(sc)
    from playground.robot import RobotModel

    robot = RobotModel.from_spec(sc.robot)
    for _ in range(20):
        pose = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), float(rng.uniform(-4, 4)))
        (d0, p0, o0), (d1, p1, o1) = both(world.clearance, robot, pose)
        assert d1 == pytest.approx(d0, abs=1e-12)
        if d0 > 0:
            # unique nearest pair: the names agree
            fresh = robot.posed_parts(pose)
            dists = sorted(
                float(shapely.distance(fresh[i], g))
                for (z0, z1), idx in robot.parts_by_slab
                for i in idx
                for g in world.slab(z0, z1).geoms
            )
            if len(dists) > 1 and dists[1] - dists[0] > 1e-9:
                assert (p1, o1) == (p0, o0)


def test_ground_truth_inside_an_obstacle_and_around_one():
    """Contained either way is distance 0: the robot inside a big box, a thin post inside the robot's body,
    the robot in a polygon's hole (not 0)."""
    sc = loads_scene("""
name: containment
robot: {start: {x: 50, y: 0}, goal: {x: 55, y: 0}, body: {radius: 0.3, height: 1.2}}
sensors: [{name: s, height: 0.5, range: 4.0, fov_deg: 240, resolution_deg: 1.0}]
obstacles:
  - {name: big, box: [3, 3, 1], x: 10, y: 0}
  - {name: post, cylinder: [0.02, 1.0], x: -10, y: 0}
  - {name: ring, polygon: [[-2, -2], [2, -2], [2, 2], [-2, 2]], holes: [[[-1, -1], [1, -1], [1, 1], [-1, 1]]],
     height: 1.0, x: 0, y: 10}
""")
    world = World.from_scene(sc)
    from playground.robot import RobotModel

    robot = RobotModel.from_spec(sc.robot)
    for pose in [(10, 0, 0.3), (-10, 0, 0), (-10.1, 0.05, 1.0), (0, 10, 0), (0.69, 10, 0), (0.75, 10, 0)]:
        ref, new = both(world.clearance, robot, pose)
        assert new[0] == pytest.approx(ref[0], abs=1e-12) and new[2] == ref[2]


# ---------------------------------------------------------------------------------------------
# whole scenes: the same trajectory on both paths (every scene: benchmarks/compare_kernels.py)


@pytest.mark.parametrize(
    "name",
    [
        "paper_situation_c.yaml",
        "paper_situation_a.yaml",
        "turn_swing.yaml",
        "suite/mesh_table_across.yaml",
        "suite/clutter_b.yaml",
        "suite/door_100.yaml",
    ],
)
def test_whole_scenes_end_the_same_with_the_same_trajectory(name):
    eps = {}
    for m in kernels.MODES:
        with kernels.using(m):
            ep = Simulator(load_scene(SCENES / name)).run()
            eps[m] = (ep.status, ep.collided_with, ep.collided_part, ep.trajectory, ep.metrics()["min_clearance_m"])
    a, b = eps["numpy"], eps["compiled"]
    assert a[:3] == b[:3]
    np.testing.assert_array_equal(b[3], a[3])
    assert b[4] == a[4]


def test_the_environment_variable_selects_the_reference(tmp_path):
    code = "from playground import kernels; print(kernels.mode())"
    env = dict(os.environ, FPM_PLAYGROUND_KERNELS="numpy")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "numpy"


def test_the_cache_is_in_the_users_cache_folder_unless_numba_cache_dir_is_set(tmp_path):
    code = "from playground import kernels; print(kernels.cache_dir())"
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == str(tmp_path / "cache" / "fpm-playground" / "numba")
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == str(tmp_path / "mine")


def test_a_missing_kernel_compiles_with_one_line_and_a_warm_cache_says_nothing(tmp_path):
    """A copy of this session's cache with one kernel's entries removed: the first use compiles that one (into
    NUMBA_CACHE_DIR) and says so in one line on stderr; the next loads everything silently."""
    import shutil

    import numba.core.config as nb_config

    cache = tmp_path / "numba"
    shutil.copytree(nb_config.CACHE_DIR, cache)
    gone = [f for f in cache.rglob("*mu_obstacle_rot*")]
    assert gone, "the session's cache holds the kernels"
    for f in gone:
        f.unlink()
    code = (
        "from playground import kernels; kernels.get(); import numba.core.config as c; print(c.CACHE_DIR); "
        "from playground import fpm; import numpy as np; print(fpm.mu_obstacle_rot(1.0, np.ones(3), 0.1, 0.2))"
    )
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    env.pop("FPM_PLAYGROUND_KERNELS", None)
    first = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert first.stdout.splitlines()[0] == str(cache)
    lines = [ln for ln in first.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "compiling" in lines[0], first.stderr
    assert list(cache.rglob("*mu_obstacle_rot*"))
    second = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert second.stderr.strip() == ""


@SETTINGS
@given(seeds, st.sampled_from(["circle", "footprint", "by_height"]))
def test_the_rotation_step_is_the_reference(seed, model):
    """_kernels_nb.rotation_step against Controller._rotation (L_a, eq. 5, eq. 6, h, ψ_ori's tie rules and the
    turn's state), on random points, goal PMFs with ties and every state of the turn."""
    rng = np.random.default_rng(seed)
    scene = load_scene("paper_situation_c").with_params(
        controller={"model": model, "tie_tolerance": float(rng.choice([0.0, 0.05, 0.3]))}
    )
    sim = Simulator(scene)
    ctrl = sim.controller
    sim.step()  # the per-scene caches
    n_h = len(scene.sensors)
    phi_g = float(rng.uniform(-math.pi, math.pi))
    pts = []
    for _ in range(n_h):  # a passage along φ_g, 0.9-2 m wide (turning needed, or not, or no way), and clutter
        along = rng.uniform(-2.0, 2.0, 40)
        side = rng.choice([-1.0, 1.0], 40) * rng.uniform(0.45, 1.0) + rng.normal(0.0, 0.02, 40)
        p = np.column_stack(
            (along * math.cos(phi_g) - side * math.sin(phi_g), along * math.sin(phi_g) + side * math.cos(phi_g))
        )
        pts.append(
            np.concatenate((p, rng.uniform(-3.0, 3.0, (int(rng.integers(0, 20)), 2))))[: int(rng.integers(0, 61))]
        )
    stacked = fpm.stack_points(pts)
    groups = stacked.reshape(1, -1, 2) if model == "footprint" else stacked
    alpha = ctrl._alpha_g  # each group's sensor range, as the step passes it
    rmu_g = np.round(rng.uniform(0, 1, len(ctrl.phi)) * 4) / 4  # ties
    yaw = float(rng.uniform(-math.pi, math.pi))
    target = None if rng.random() < 0.4 else float(rng.uniform(-math.pi, math.pi))
    side = None if rng.random() < 0.4 else float(rng.choice([-1.0, 1.0]))
    out = {}
    for m, f in (("numpy", ctrl._rotation), ("compiled", ctrl._rotation_compiled)):
        ctrl._target_yaw, ctrl._turn_side = target, side
        with kernels.using(m):
            res = f(groups, alpha, phi_g, rmu_g, yaw)
        out[m] = (*res, ctrl._target_yaw, ctrl._turn_side)
    ref, new = out["numpy"], out["compiled"]
    for r, n in zip(ref[:8], new[:8]):
        np.testing.assert_array_equal(np.asarray(n), np.asarray(r))
    assert ref[8:] == new[8:]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seeds, st.sampled_from(["circle", "footprint", "by_height"]))
def test_a_whole_control_step_is_the_reference(seed, model):
    """Controller.step compiled (memory, _kernels_nb.control_step: the translation with the stuck recovery's
    start, the rotation, ω and the turning limit) against the numpy reference, from one random state of the
    hysteresis, the recovery and the turn, at a random pose in the paper's corridor: every field of the record
    and the state after it (the stuck trail included: a recovery that starts clears it)."""
    import copy

    rng = np.random.default_rng(seed)
    scene = load_scene("paper_situation_c").with_params(
        controller={"model": model, "travel_tie_tolerance": float(rng.choice([0.0, 0.01]))}
    )
    sim = Simulator(scene)
    for _ in range(int(rng.integers(1, 4))):
        sim.step()
    ctrl = sim.controller
    t = sim.t_s
    pose = (float(rng.uniform(0.5, 9.0)), float(rng.uniform(-0.6, 0.6)), float(rng.uniform(-math.pi, math.pi)))
    pick = lambda p, v: v if rng.random() < p else None  # noqa: E731
    ctrl._hold_yaw = pick(0.8, float(rng.uniform(-math.pi, math.pi)))
    ctrl._travel_yaw = pick(0.7, float(rng.uniform(-math.pi, math.pi)))
    ctrl._stuck_yaw = pick(0.5, float(rng.uniform(-math.pi, math.pi)))
    ctrl._target_yaw = pick(0.5, float(rng.uniform(-math.pi, math.pi)))
    ctrl._turn_side = pick(0.5, float(rng.choice([-1.0, 1.0])))
    ctrl._recovery_until = t + 1.0 if rng.random() < 0.3 else -math.inf
    ctrl._vel = tuple(float(v) for v in rng.normal(0.0, 0.3, 2))  # the last command: the acceleration limits
    ctrl._omega = float(rng.normal(0.0, 0.5))
    if rng.random() < 0.4:  # stuck: no progress over the whole window
        ctrl._trail.clear()
        ctrl._trail.append((t - 10.0, pose[0], pose[1]))
    scans = list(sim.lrf_array.scan(pose, np.random.default_rng(0), None))
    goal = sim.goal_in_robot_frame(pose)
    out = {}
    for m in kernels.MODES:
        c = copy.deepcopy(ctrl)
        with kernels.using(m):
            rec = c.step(scans, goal, pose, t + 0.05)
        state = (
            c._hold_yaw, c._travel_yaw, c._stuck_yaw, c._target_yaw, c._turn_side, c._recovery_until, c._vel,
            c._omega, c._t_prev, tuple(c._trail),
        )  # fmt: skip
        out[m] = (rec, state)
    (ref, s_ref), (new, s_new) = out["numpy"], out["compiled"]
    assert s_new == s_ref
    for f in ref.__dataclass_fields__:
        a, b = getattr(ref, f), getattr(new, f)
        if isinstance(a, tuple) and a and isinstance(a[0], np.ndarray):
            assert len(a) == len(b)
            for x, y in zip(a, b):
                np.testing.assert_array_equal(y, x)
        elif isinstance(a, np.ndarray) or a is None or isinstance(b, np.ndarray):
            np.testing.assert_array_equal(np.asarray(b), np.asarray(a), err_msg=f)
        else:
            assert a == b, f


def test_the_guessed_arctangent_is_well_inside_the_margin_that_trusts_it():
    """The obstacle PMF and the memory take a polynomial arctangent's guess as exact where it lies more than
    GUESS_MARGIN_RAD from a bin (docs/method.md §13): a run's end is the difference of two guesses, so the margin
    must exceed twice the guess's largest error, here with a factor of three to spare, measured on 4 million
    angles all round (every octant, both signs) and on the ratios of atan's own range."""
    from numba import njit

    from playground import _kernels_nb as nb

    @njit(cache=False)
    def worst(ys, xs):
        m = 0.0
        for i in range(len(ys)):
            d = abs(nb._atan2_guess(ys[i], xs[i]) - math.atan2(ys[i], xs[i]))
            m = max(m, min(d, 2 * math.pi - d))  # (−0.0 on the branch cut: π and −π are one direction)
        return m

    a = np.linspace(-math.pi, math.pi, 3_000_001)
    r = np.random.default_rng(3).uniform(0.01, 10.0, len(a))
    t = np.linspace(0.0, 1.0, 1_000_001)
    err = max(worst(r * np.sin(a), r * np.cos(a)), worst(t, np.ones_like(t)))
    assert 0 < err < 1.7e-6
    assert 3 * 2 * err <= nb.GUESS_MARGIN_RAD


def test_packed_constants_come_back_as_the_arrays_they_were():
    """kernels.pack and the kernels' views of it (_kernels_nb._view1, _view2): every array, of each kind and
    shape (empty ones included), comes back equal, with its dtype and shape, in the order it was given."""
    kn = kernels.get()
    rng = np.random.default_rng(7)
    arrays = [
        rng.normal(size=(5, 2)),
        np.arange(4, dtype=np.int64),
        rng.random(6) < 0.5,
        np.empty((0, 360)),
        rng.normal(size=7),
        np.array([[0, 1], [1, 7]], dtype=np.int64),
        rng.random((2, 3)) < 0.5,
        np.empty(0, dtype=np.int64),
        rng.normal(size=(3, 4)),
    ]
    fp, ip, bp = kernels.pack(arrays)
    assert fp.dtype == np.float64 and ip.dtype == np.int64 and bp.dtype == np.bool_
    buffers = {"f": fp, "i": ip, "b": bp}
    views = {1: kn._view1, 2: kn._view2}
    for j, a in enumerate(arrays):
        view = views[a.ndim](buffers[a.dtype.kind], ip, j)
        assert view.dtype == a.dtype and view.shape == a.shape and np.array_equal(view, a), j


def test_packing_refuses_what_it_cannot_hold():
    with pytest.raises(ValueError, match="array 1 has 3 dimensions"):
        kernels.pack([np.zeros(2), np.zeros((2, 2, 2))])
    with pytest.raises(ValueError, match="array 0 is of dtype complex128"):
        kernels.pack([np.zeros(2, dtype=complex)])


def test_the_compiled_hypot_is_pythons_bit_for_bit():
    """_kernels_nb.py_hypot against math.hypot (CPython's own algorithm, which libm's hypot, numba's math.hypot,
    differs from in the last bit for about 1 pair in 170): random pairs over many scales, zeros, subnormals,
    infinities and nan."""
    from numba import njit

    hypot = kernels.get().py_hypot

    @njit
    def many(x, y):
        out = np.empty(len(x))
        for i in range(len(x)):
            out[i] = hypot(x[i], y[i])
        return out

    rng = np.random.default_rng(7)
    x = np.concatenate([rng.normal(0, s, 20000) for s in (1e-300, 1e-3, 1.0, 1e3, 1e300)])
    with np.errstate(over="ignore"):  # (1e300 · 1e9 is inf: one more edge)
        y = x[::-1] * rng.choice([1.0, 1e-9, 1e9], len(x))
    edge = [0.0, -0.0, 5e-324, 1e-310, 3.0, 4.0, -2.0, 1.7e308, math.inf, -math.inf]
    x = np.concatenate([x, np.repeat(edge, len(edge)), [math.nan, 1.0]])
    y = np.concatenate([y, np.tile(edge, len(edge)), [1.0, math.nan]])
    got = many(x, y)
    want = np.array([math.hypot(a, b) for a, b in zip(x.tolist(), y.tolist())])
    assert np.array_equal(got, want, equal_nan=True)
    libm = np.hypot(x[:100000], y[:100000])  # the case for it: libm's differs
    assert (libm != want[:100000]).sum() > 10


@SETTINGS
@given(seeds)
def test_the_acceleration_limits_are_the_reference(seed):
    """_kernels_nb.accelerate against Controller._accelerate: speed up, slow down and turn by at most the limits,
    brake at once toward an obstacle, the turning limit's ω kept, no time step (the first), limits off."""
    rng = np.random.default_rng(seed)
    sim = Simulator(load_scene("paper_situation_c"))
    ctrl = sim.controller
    lim = ctrl.limits
    phi = ctrl.phi
    for _ in range(20):
        dt = float(rng.choice([0.0, 0.05, rng.uniform(0.01, 0.3)]))
        accel, alpha = (float(rng.choice([0.0, lim.accel_max])), float(rng.choice([0.0, lim.alpha_max])))
        ctrl.limits = replace(lim, accel_max=accel, alpha_max=alpha)
        vel, omega_prev = tuple(float(v) for v in rng.normal(0, 0.4, 2)), float(rng.normal(0, 0.6))
        v = float(rng.choice([0.0, rng.uniform(0, lim.v_max)]))
        k = int(rng.integers(len(phi)))
        omega = float(rng.normal(0, 0.8))
        limited = bool(rng.random() < 0.3)
        mu_o = np.where(rng.random(len(phi)) < 0.2, 0.0, rng.random(len(phi)))
        yaw, t_prev = float(rng.uniform(-4, 4)), 1.0
        ctrl.dt_s, ctrl._t_prev, ctrl._vel, ctrl._omega = None, (t_prev if dt > 0 else None), vel, omega_prev
        want = ctrl._accelerate(v, float(phi[k]), omega, limited, mu_o, yaw, t_prev + dt)
        dt = (t_prev + dt) - t_prev if dt > 0 else 0.0  # the time step as the controller works it out
        got = kernels.get().accelerate(
            v, float(phi[k]), omega, limited, mu_o, yaw, dt, *vel, omega_prev, accel, alpha, float(lim.v_max),
            float(lim.v_min), float(phi[0]), ctrl.step_rad, len(phi),
        )  # fmt: skip
        assert got[:3] == want and (got[3], got[4]) == ctrl._vel and got[2] == ctrl._omega
