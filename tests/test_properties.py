"""Properties that must hold for any input (hypothesis) and symmetries of the whole simulation."""

import copy
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from playground import Simulator, load_scene
from playground.controller import Controller
from playground.resources import bundled_scenes_dir
from playground.robot import RobotModel
from playground.scene import ControllerParams, Limits, read_scene_mapping, scene_from_mapping
from playground.sensors import Scan
from playground.transforms import rotate_mapping

SCENES = bundled_scenes_dir()
PAPER_C = load_scene(SCENES / "paper_situation_c.yaml")
ROBOT = RobotModel.from_spec(PAPER_C.robot)

coords = st.floats(-6.0, 6.0, allow_nan=False, allow_infinity=False)
point_sets = st.one_of(
    arrays(np.float64, st.tuples(st.integers(0, 60), st.just(2)), elements=coords),
    # points touching the robot: on, inside, or exactly at a circle's centre
    st.lists(
        st.sampled_from([(0.0, 0.0), (0.3, 0.0), (0.329, 0.383), (0.1, -0.05), (0.55, 0.0)]), min_size=1, max_size=5
    ).map(lambda v: np.array(v, dtype=float)),
)


def scan_of(points: np.ndarray, height: float, range_m: float = 4.0) -> Scan:
    d = np.hypot(points[:, 0], points[:, 1]) if len(points) else np.empty(0)
    pts = points[d < range_m] if len(points) else points.reshape(0, 2)  # beyond range: no hit
    return Scan("s", height, range_m, math.radians(240), np.empty(0), np.empty(0), np.empty(0, bool), pts)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    p0=point_sets,
    p1=point_sets,
    model=st.sampled_from(["circle", "footprint", "by_height"]),
    gx=coords,
    gy=coords,
    d_r=st.sampled_from([0.0, 0.2]),
)
def test_every_grade_is_finite_and_in_unit_interval(p0, p1, model, gx, gy, d_r):
    params = ControllerParams(model=model, d_r=d_r)
    ctrl = Controller(params, ROBOT, [0.23, 0.60], Limits())
    rec = ctrl.step([scan_of(p0, 0.23), scan_of(p1, 0.60)], (gx, gy))
    for name in (
        "mu_obstacle_h",
        "mu_obstacle",
        "mu_goal",
        "mu_mix",
        "rot_mu_obstacle_h",
        "rot_mu_obstacle",
        "rot_mu_goal",
        "rot_mu_mix",
    ):
        a = getattr(rec, name)
        assert np.all(np.isfinite(a)) and a.min() >= 0.0 and a.max() <= 1.0, name
    assert np.all(np.isfinite(rec.h)) and rec.h.min() >= 0
    assert 0.0 <= rec.v <= 0.5 and abs(rec.omega) <= 1.0
    assert np.all(rec.mu_mix <= rec.mu_obstacle + 1e-12)  # logical product
    assert math.isfinite(rec.phi_out_rad) and -math.pi <= rec.phi_out_rad < math.pi


def test_empty_and_out_of_range_scans_leave_only_the_goal():
    ctrl = Controller(ControllerParams(), ROBOT, [0.23, 0.60], Limits())
    far = np.array([[5.0, 0.0], [0.0, -7.0]])
    rec = ctrl.step([scan_of(np.empty((0, 2)), 0.23), scan_of(far, 0.60)], (3.0, 0.0))
    assert rec.v == 0.5 and rec.phi_out_rad == 0.0 and rec.omega == 0.0
    assert not rec.rotation_needed_h.any()


def _episode(scene, steps=None):
    sim = Simulator(scene)
    ep = sim.run()
    return ep.trajectory


def test_same_scene_and_seed_same_trajectory_bit_for_bit():
    noisy = PAPER_C.with_params()
    from dataclasses import replace

    noisy = replace(noisy, sensors=tuple(replace(s, noise_std_m=0.01) for s in noisy.sensors))
    a, b = _episode(noisy), _episode(noisy)
    assert a.shape == b.shape and np.array_equal(a, b)
    other = replace(noisy, sim=replace(noisy.sim, seed=1))
    c = _episode(other)
    assert c.shape != a.shape or not np.array_equal(a, c)  # the seed matters once there is noise


def test_rotating_the_whole_scene_rotates_the_trajectory():
    base = _episode(PAPER_C)
    for angle in (90.0, 37.0):
        raw = rotate_mapping(copy.deepcopy(read_scene_mapping(SCENES / "paper_situation_c.yaml")), angle)
        traj = _episode(scene_from_mapping(raw, "rotated", SCENES))
        assert traj.shape == base.shape
        a = math.radians(angle)
        x = base[:, 1] * math.cos(a) - base[:, 2] * math.sin(a)
        y = base[:, 1] * math.sin(a) + base[:, 2] * math.cos(a)
        assert np.allclose(traj[:, 1], x, atol=1e-6) and np.allclose(traj[:, 2], y, atol=1e-6)
        dyaw = (traj[:, 3] - base[:, 3] - a + math.pi) % (2 * math.pi) - math.pi
        assert np.allclose(dyaw, 0.0, atol=1e-6)
