"""Each equation of the paper against values computed by hand (docs/method.md §5–§7)."""

import itertools
import math

import numpy as np
import pytest

from playground import fpm, kernels

PHI = fpm.direction_grid(math.radians(1.0))
DEG = np.degrees(PHI)


def at(deg: float) -> int:
    return int(np.argmin(np.abs(DEG - deg)))


# ---- eqs. (1)-(2): the goal triangle


def test_goal_heights_far_and_near():
    assert fpm.goal_heights(2.0, 0.5, 0.3) == (1.0, pytest.approx(0.3))
    g_a, g_b = fpm.goal_heights(0.25, 0.5, 0.3)
    assert g_a == pytest.approx(0.5) and g_b == pytest.approx(0.15)


def test_goal_pmf_is_a_triangle_peaked_at_the_goal():
    mu = fpm.mu_goal(PHI, 0.0, 2.0, 0.5, 0.3)
    assert mu[at(0)] == pytest.approx(1.0)
    assert mu[at(90)] == pytest.approx(1.0 - 0.7 * 0.5)
    assert mu[at(-90)] == pytest.approx(0.65)
    assert mu[at(-180)] == pytest.approx(0.3)
    near = fpm.mu_goal(PHI, math.radians(30), 0.25, 0.5, 0.3)  # g_a = 0.5, g_b = 0.15
    assert near[at(30)] == pytest.approx(0.5)
    assert near[at(120)] == pytest.approx(0.5 - 0.35 * 0.5)
    assert near.argmax() == at(30)


# ---- the obstacle PMF: a single point's notch against the closed form


def test_single_point_notch_width_and_depth():
    d_s, d_inf, r = 0.2, 2.0, 0.3
    p = np.array([[2.0, 0.0]])
    mu = fpm.mu_obstacle(p, np.zeros((1, 2)), np.array([r]), PHI, 2 * math.pi, d_s, d_inf)
    depth = (d_inf - (2.0 - r)) / (d_inf - d_s)  # 1/6
    half_width = math.degrees(math.asin((r + d_s) / 2.0))  # 14.48 deg
    inside = np.abs(DEG) <= half_width
    assert np.allclose(mu[inside], 1.0 - depth)
    assert np.allclose(mu[~inside], 1.0)
    assert inside.sum() == 2 * math.floor(half_width) + 1


def test_notch_of_an_offset_circle_is_centred_on_it():
    # a point straight left of a circle centred at (0.5, 0): blocked directions centred at 90 deg from it
    p = np.array([[0.5, 1.5]])
    mu = fpm.mu_obstacle(p, np.array([[0.5, 0.0]]), np.array([0.2]), PHI, 2 * math.pi, 0.2, 2.0)
    blocked = DEG[mu < 1]
    half = math.degrees(math.asin(0.4 / 1.5))
    assert blocked.min() == pytest.approx(90 - math.floor(half))
    assert blocked.max() == pytest.approx(90 + math.floor(half))
    assert mu.min() == pytest.approx(1 - (2.0 - 1.3) / 1.8)


def test_point_within_d_s_blocks_a_half_plane_completely():
    p = np.array([[0.0, -0.45]])  # 0.15 m from a 0.3 m circle: inside d_s
    mu = fpm.mu_obstacle(p, np.zeros((1, 2)), np.array([0.3]), PHI, 2 * math.pi, 0.2, 2.0)
    assert np.all(mu[(DEG >= -180) & (DEG <= 0)] == 0.0)
    assert np.all(mu[(DEG > 0) & (DEG < 180)] == 1.0)


def test_outside_the_field_of_view_is_not_free():
    mu = fpm.mu_obstacle(np.empty((0, 2)), np.zeros((1, 2)), np.array([0.3]), PHI, math.radians(240), 0.2, 2.0)
    assert np.all(mu[np.abs(DEG) <= 120 + 1e-6] == 1.0)
    assert np.all(mu[np.abs(DEG) > 120 + 1e-6] == 0.0)
    assert (mu == 1.0).sum() == 241


def test_multi_circle_notch_is_the_union_of_the_circles_notches():
    rng = np.random.default_rng(3)
    pts = rng.uniform(-3, 3, (40, 2))
    xy = np.array([[0.0, 0.0], [0.35, 0.4], [0.35, -0.4]])
    r = np.array([0.3, 0.2, 0.2])
    both = fpm.mu_obstacle(pts, xy, r, PHI, 2 * math.pi, 0.2, 2.0)
    # brute force over (point, circle, direction) straight from the definition in docs/method.md §5.3
    q = pts[:, None, :] - xy[None]
    rho = np.hypot(q[..., 0], q[..., 1])
    depth = np.clip((2.0 - (rho - r).min(axis=1)) / 1.8, 0, 1)
    w = np.arcsin(np.minimum(1, (r + 0.2) / rho))
    beta = np.arctan2(q[..., 1], q[..., 0])
    blocked = (np.abs(fpm.wrap(PHI[None, None, :] - beta[..., None])) <= w[..., None] + 1e-9).any(axis=1)
    brute = (1 - depth[:, None] * blocked).min(axis=0)
    assert np.allclose(both, brute)


def brute_force_bins(pts, xy, r, d_s, d_inf, k):
    """tμ_o of one height straight from the definition of the grid's bins (docs/method.md §5.3): bin j is blocked
    by (p, c) iff u_j·q >= sqrt(max(0, ρ² − R²)) − NOTCH_TOLERANCE·ρ, and a point on a centre blocks the front."""
    ux, uy = fpm.direction_vectors(k)
    q = pts[:, None, :] - xy[None]
    rho2 = q[..., 0] * q[..., 0] + q[..., 1] * q[..., 1]
    rho = np.sqrt(rho2)
    depth = np.clip((d_inf - (rho - r).min(axis=1)) / (d_inf - d_s), 0, 1)
    reach = r + d_s
    limit = np.sqrt(np.maximum(0.0, rho2 - reach * reach)) - fpm.NOTCH_TOLERANCE * rho
    qx = np.where(rho2 == 0.0, 1.0, q[..., 0])
    dots = ux[None, None, :] * qx[..., None] + uy[None, None, :] * q[..., 1][..., None]
    blocked = (dots >= limit[..., None]).any(axis=1)  # (P, K)
    return (1 - depth[:, None] * blocked).min(axis=0, initial=1.0)


@pytest.mark.parametrize("k", [90, 360, 720])
def test_notch_bins_are_their_definition(k):
    rng = np.random.default_rng(k)
    phi = fpm.direction_grid(2 * math.pi / k)
    for _ in range(20):
        n_c = int(rng.integers(1, 7))
        xy, r = rng.uniform(-0.5, 0.5, (n_c, 2)), rng.uniform(0.01, 0.35, n_c)
        pts = rng.uniform(-3, 3, (int(rng.integers(1, 80)), 2))
        pts[0] = xy[0]  # one point right on a centre
        d_s = float(rng.uniform(0.01, 0.4))
        got = fpm.mu_obstacle(pts, xy, r, phi, 2 * math.pi, d_s, 2.5)
        assert np.array_equal(got, brute_force_bins(pts, xy, r, d_s, 2.5, k))


def test_a_notch_edge_on_a_grid_direction_is_blocked():
    # R = 0.5 at ρ = 1: w = 30 deg exactly, so both edges fall on grid directions; they count as blocked
    for mode, bearing in itertools.product(("numpy", "compiled"), (0.0, 17.0, -90.0, 180.0)):
        b = math.radians(bearing)
        p = np.array([[math.cos(b), math.sin(b)]])
        with kernels.using(mode):
            mu = fpm.mu_obstacle(p, np.zeros((1, 2)), np.array([0.3]), PHI, 2 * math.pi, 0.2, 2.0)
        off = np.abs(fpm.wrap(PHI - b))
        assert (mu < 1).sum() == 61, bearing
        assert np.all(mu[off <= math.radians(30) + 1e-9] < 1) and np.all(mu[off > math.radians(30) + 1e-9] == 1)


def test_direction_vectors_are_exactly_mirror_symmetric():
    for k in (90, 359, 360, 720):
        ux, uy = fpm.direction_vectors(k)
        m = (k - np.arange(k)) % k
        assert np.array_equal(ux, ux[m]) and np.array_equal(uy, -uy[m])
        assert np.allclose(ux, np.cos(fpm.direction_grid(2 * math.pi / k)), atol=1e-15)
        assert np.allclose(uy, np.sin(fpm.direction_grid(2 * math.pi / k)), atol=1e-15)


def test_a_mirrored_scene_paints_the_mirrored_pmf_bit_for_bit():
    rng = np.random.default_rng(5)
    xy = np.array([[0.0, 0.0], [0.3, 0.35], [0.3, -0.35]])
    r = np.array([0.3, 0.15, 0.15])
    pts = rng.uniform(-3, 3, (300, 2))
    mirror = (360 - np.arange(360)) % 360
    for mode in ("numpy", "compiled"):
        with kernels.using(mode):
            mu = fpm.mu_obstacle(pts, xy, r, PHI, 2 * math.pi, 0.2, 2.0)
            mu_m = fpm.mu_obstacle(pts * [1, -1], xy * [1, -1], r, PHI, 2 * math.pi, 0.2, 2.0)
        assert np.array_equal(mu_m, mu[mirror]), mode


def test_paint_max_equals_brute_force():
    rng = np.random.default_rng(0)
    k = 360
    lo = rng.integers(-90, 400, 300)
    hi = lo + rng.integers(0, 180, 300)
    val = rng.uniform(0, 1, 300)
    got = fpm.paint_max(lo, hi, val, k)[0]
    want = np.zeros(k)
    for a, b, v in zip(lo, hi, val):
        idx = np.arange(a, b + 1) % k
        want[idx] = np.maximum(want[idx], v)
    assert np.array_equal(got, want)


def test_paint_max_by_rows_equals_brute_force():
    rng = np.random.default_rng(1)
    k, n_rows, n = 360, 3, 500
    span = rng.integers(0, 360, n)  # up to a whole turn less one bin
    lo = rng.integers(-360, 720 - span)  # unwrapped, in [-k, 2k) at both ends
    hi = lo + span
    val = rng.uniform(0, 1, n)
    row = rng.integers(0, n_rows, n)
    got = fpm.paint_max(lo, hi, val, k, row, n_rows)
    want = np.zeros((n_rows, k))
    for a, b, v, r in zip(lo, hi, val, row):
        idx = np.arange(a, b + 1) % k
        want[r, idx] = np.maximum(want[r, idx], v)
    assert np.array_equal(got, want)


# ---- eq. (3), eq. (4)


def test_logical_product_is_the_pointwise_minimum():
    a, b = np.array([0.2, 0.9, 0.5]), np.array([0.4, 0.1, 0.5])
    assert np.array_equal(fpm.integrate([a, b]), [0.2, 0.1, 0.5])


def test_defuzzification_and_eq4_speed():
    mix = np.full(360, 0.2)
    mix[at(40)] = 0.7
    phi_out, v, k = fpm.defuzzify_translation(mix, PHI, 0.0, 0.5, 0.1)
    assert k == at(40) and phi_out == pytest.approx(math.radians(40))
    assert v == pytest.approx(0.7 * (0.5 - 0.1) + 0.1)


def test_defuzzification_ties_go_to_the_goal_then_to_the_previous_direction():
    mix = np.zeros(360)
    mix[[at(-30), at(20)]] = 0.6
    assert fpm.defuzzify_translation(mix, PHI, 0.0, 0.5, 0.0)[2] == at(20)
    assert fpm.defuzzify_translation(mix, PHI, math.radians(-25), 0.5, 0.0)[2] == at(-30)
    mix[at(-30)] = 0.598  # a near-tie: within 1 % it follows where the robot went last
    assert fpm.defuzzify_translation(mix, PHI, 0.0, 0.5, 0.0, 0.01, math.radians(-35))[2] == at(-30)
    assert fpm.defuzzify_translation(mix, PHI, 0.0, 0.5, 0.0, 0.0, math.radians(-35))[2] == at(20)


# ---- L_a, L_r, eq. (5), eq. (6)


def test_movable_width_next_to_obstacle_1():
    # the paper's Fig. 6 geometry: wall at +1.15, obstacle 1's face at -0.3, goal straight ahead
    pts = np.array([[1.0, 1.15], [1.5, 1.15], [1.8, -0.3], [2.5, -0.3], [-0.5, 0.1], [3.0, 0.05]])
    la, left, right = fpm.movable_width(pts, 0.0, 2.0, 4.0)
    assert (la, left, right) == (pytest.approx(1.45), pytest.approx(1.15), pytest.approx(0.3))
    assert fpm.movable_width(pts[:2], 0.0, 2.0, 4.0)[0] == pytest.approx(1.15 + 4.0)  # a side with no point: α


def test_movable_width_follows_the_goal_direction():
    pts = np.array([[-1.15, 1.0], [0.3, 1.5]])  # goal to the left: lateral axis is -x
    la, left, right = fpm.movable_width(pts, math.pi / 2, 2.0, 4.0)
    assert (left, right) == (pytest.approx(1.15), pytest.approx(0.3))


@pytest.mark.parametrize("mode", kernels.MODES)
@pytest.mark.parametrize("phi_goal", [-math.pi / 4 + 1e-9, 3 * math.pi / 4 - 1e-9])
def test_padding_points_never_count_for_the_movable_width(mode, phi_goal):
    """A goal bearing 1e-9 rad off the diagonal puts the pads at (FAR_M, FAR_M) 1.4 m along it, within the
    look-ahead, and 1.4e9 m to one side: they must still count on neither side, so a height padded or not has
    the same L_a (docs/method.md §6.2)."""
    c, s = math.cos(phi_goal), math.sin(phi_goal)
    assert 0 < fpm.FAR_M * c + fpm.FAR_M * s <= 2.0  # the case: a pad within the look-ahead
    pad_side = 1 if fpm.FAR_M * c - fpm.FAR_M * s > 0 else 2  # where a pad would count: 1 left, 2 right
    lat = -0.5 if pad_side == 1 else 0.5  # one real point, 1 m along the goal, 0.5 m on the other side
    real = np.array([[1.0 * c - lat * s, 1.0 * s + lat * c]])
    padded = fpm.stack_points([real, np.zeros((3, 2))])[:1]  # the first height padded with two far points
    assert padded.shape == (1, 3, 2) and (padded[0, 1:] == fpm.FAR_M).all()
    with kernels.using(mode):
        bare = fpm.movable_widths(real.reshape(1, 1, 2), phi_goal, 2.0, np.array([4.0]))
        with_pads = fpm.movable_widths(np.ascontiguousarray(padded), phi_goal, 2.0, np.array([4.0]))
    for a, b in zip(bare, with_pads):
        np.testing.assert_array_equal(b, a)
    assert with_pads[pad_side][0] == 4.0 and with_pads[3 - pad_side][0] == pytest.approx(0.5)  # α: nothing there


def test_robot_width_turns_with_the_model():
    xy, r = np.array([[0.0, 0.4], [0.0, -0.4]]), np.array([0.2, 0.2])
    lr = fpm.robot_width(xy, r, np.array([0.0, math.pi / 2, math.pi / 4]), 0.0)
    assert lr == pytest.approx([1.2, 0.4, 0.4 + 0.8 * math.cos(math.pi / 4)])
    # facing a goal to the left, the same width across that direction
    assert fpm.robot_width(xy, r, math.pi / 2, math.pi / 2)[0] == pytest.approx(1.2)


def test_eq5_rotation_decision_matches_the_paper():
    assert fpm.needs_rotation(1.45, 1.2, 0.2, 0.2)  # situations B, C at obstacle 1
    assert not fpm.needs_rotation(1.45, 0.8, 0.2, 0.2)  # situation D: 1.45 > 1.4
    assert not fpm.needs_rotation(2.3, 1.1, 0.2, 0.2)  # the paper's L_a^{h1} check, 2.3 > 1.7


def test_eq6_rotational_obstacle_pmf():
    lr = np.array([1.2, 0.87, 0.9, 1.0])
    assert fpm.mu_obstacle_rot(1.45, lr, 0.2, 0.2) == pytest.approx([0.0, 0.9, 0.75, 0.25])
    assert list(fpm.mu_obstacle_rot(1.45, lr, 0.2, 0.0)) == [0.0, 1.0, 1.0, 1.0]  # d_r = 0: a step


# ---- eq. (7), eq. (8)


def test_h_integrates_over_plus_minus_zeta():
    step = 2 * math.pi / 360
    assert fpm.orientation_score(np.ones(360), math.radians(10)) == pytest.approx(np.full(360, 21 * step))
    spike = np.zeros(360)
    spike[at(0)] = 1.0
    h = fpm.orientation_score(spike, math.radians(10))
    assert np.flatnonzero(h).tolist() == list(range(at(-10), at(10) + 1))
    wrap = np.zeros(360)
    wrap[0] = 1.0  # -180 deg: the window wraps round to +170..179
    assert np.flatnonzero(fpm.orientation_score(wrap, math.radians(10))).tolist() == list(range(0, 11)) + list(
        range(350, 360)
    )


def test_eq8_angular_speed_signs_and_size():
    grid = math.radians(1.0)
    assert fpm.angular_speed(math.pi / 2, 1.0, 0.1, grid) == pytest.approx(0.5 * 0.9 + 0.1)
    assert fpm.angular_speed(-math.pi / 2, 1.0, 0.1, grid) == pytest.approx(-(0.5 * 0.9 + 0.1))
    assert fpm.angular_speed(math.radians(0.4), 1.0, 0.1, grid) == 0.0
    assert fpm.angular_speed(-math.pi, 1.0, 0.0, grid) == pytest.approx(-1.0)


# ---- the turning limit


def test_turn_limit_stops_a_swing_into_a_point():
    # baggage circle at the front-left; a point just behind where it would swing to
    xy, r = np.array([[0.0, 0.0], [0.35, 0.4]]), np.array([0.3, 0.2])
    ang = math.radians(25)
    swung = np.array([0.35 * math.cos(ang) - 0.4 * math.sin(ang), 0.35 * math.sin(ang) + 0.4 * math.cos(ang)])
    point = swung * (np.hypot(*swung) + 0.2) / np.hypot(*swung)  # right at the circle's edge after 25 deg
    pts = point[None]
    f = fpm.turn_limit_factor(xy, r, pts, math.radians(50), 0.0)
    assert 0.0 < f < 0.55  # it may turn part of the way, not into the point
    assert fpm.turn_limit_factor(xy, r, pts, -math.radians(50), 0.0) == 1.0  # turning away is free
    assert fpm.turn_limit_factor(xy, r, np.empty((0, 2)), math.radians(50), 0.2) == 1.0


def test_robot_width_facing_the_goal_is_the_models_own_width():
    rng = np.random.default_rng(2)
    xy, r = rng.uniform(-0.5, 0.5, (5, 2)), rng.uniform(0.05, 0.3, 5)
    own = np.max(xy[:, 1] + r) - np.min(xy[:, 1] - r)
    for phi_g in rng.uniform(-math.pi, math.pi, 10):
        assert fpm.robot_width(xy, r, phi_g, phi_g)[0] == pytest.approx(own)


def test_each_field_of_the_control_record_holds_its_own_stage():
    """ControlRecord is built positionally every step (a class called with keywords costs a dict of them): each
    field holds the stage it is named for, as the equations relate them, at the steps of a paper scene that
    turns (a field shifted by one would hold its neighbour's)."""
    from playground.resources import find_scene
    from playground.scene import load_scene
    from playground.sim import Simulator

    sim = Simulator(load_scene(find_scene("paper_situation_c")))
    c, p = sim.controller, sim.scene.controller
    lim = sim.scene.robot.limits
    seen_rotation = False
    for _ in range(400):
        gx, gy = sim.goal_in_robot_frame(sim.pose)
        r = sim.step().control
        assert r.phi_rad is c.phi and r.heights_m == c.heights_m and r.model == p.model
        assert len(r.points_h) == len(r.heights_m) and all(q.shape[1] == 2 for q in r.points_h)
        assert r.phi_goal_rad == math.atan2(gy, gx) and r.goal_distance_m == math.hypot(gx, gy)
        assert r.mu_obstacle_h.shape == (len(r.heights_m), len(c.phi))
        assert np.array_equal(r.mu_obstacle, r.mu_obstacle_h.min(axis=0))
        assert np.array_equal(r.mu_goal, fpm.mu_goal(c.phi, r.phi_goal_rad, r.goal_distance_m, p.epsilon, p.eta))
        assert np.array_equal(r.mu_mix, np.minimum(r.mu_goal, r.mu_obstacle))
        k = int(np.flatnonzero(c.phi == r.phi_out_rad)[0])
        assert r.v == r.mu_mix[k] * (lim.v_max - lim.v_min) + lim.v_min
        assert r.movable_width_h.shape == r.robot_width_h.shape == r.rotation_needed_h.shape == (2,)
        assert np.array_equal(r.robot_width_h, c._width_facing_arr) and r.rotation_needed_h.dtype == bool
        assert r.rot_mu_obstacle_h.shape == (2, len(c.phi))
        assert np.array_equal(r.rot_mu_obstacle, r.rot_mu_obstacle_h.min(axis=0))
        assert np.array_equal(r.rot_mu_mix, np.minimum(r.rot_mu_goal, r.rot_mu_obstacle))
        assert r.h.shape == (len(c.phi),) and r.psi_ori_rad in c.phi
        assert 0.0 <= r.turn_factor <= 1.0 and abs(r.omega) <= abs(r.omega_unlimited) * r.turn_factor + 1e-12 + (
            lim.alpha_max * sim.scene.sim.dt
        )
        assert r.travel_weight is None or r.travel_weight.shape == (len(c.phi),)
        assert isinstance(r.stuck, bool) and isinstance(r.recovery, str) and isinstance(r.recovery_started, bool)
        assert 0.0 <= r.v_cmd <= lim.v_max and -math.pi <= r.phi_cmd_rad <= math.pi
        assert r.moving_h == () and len(r.forgotten_h) == 2
        seen_rotation |= bool(r.rotation_needed_h.any())
    assert seen_rotation
