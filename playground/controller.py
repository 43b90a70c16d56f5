"""The FPM controller: scans per height → every PMF stage → (v, φ_out, ω), all kept in a record.

The record is the one source the web panels, the metrics and the tests read; nothing recomputes the
controller on the side. Model modes (docs/method.md §3.5): ``circle`` (one enclosing circle, translation only),
``footprint`` (all circles against all scans), ``by_height`` (each height's circles against its own scan).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import fpm, kernels
from .angles import TWO_PI, wrap_angle  # wrap_angle: one float, the same numbers as fpm.wrap
from .memory import PointMemory
from .robot import Circles, RobotModel
from .sensors import Scan
from .specs import ControllerParams, Limits


@dataclass(frozen=True)
class Command:
    v: float  # m/s
    phi_out_rad: float  # travel direction, robot frame
    omega: float  # rad/s


@dataclass(slots=True)  # read-only by convention: frozen dataclasses cost 3x as much to build, every step
class ControlRecord:
    """Every stage of one control step. Arrays over ``phi_rad`` (the direction grid); ``*_h`` are per height
    (one row per sensor, in the scene's order)."""

    phi_rad: np.ndarray  # (K,)
    heights_m: tuple[float, ...]
    points_h: tuple[np.ndarray, ...]  # per height, the points used (robot frame): the scan + remembered ones
    phi_goal_rad: float
    goal_distance_m: float
    # translational (§3.1)
    mu_obstacle_h: np.ndarray  # (H, K) tμ_o^{hi}
    mu_obstacle: np.ndarray  # (K,) tμ_o, eq. (3)
    mu_goal: np.ndarray  # (K,) tμ_g, eqs. (1)-(2)
    mu_mix: np.ndarray  # (K,) tμ_mix
    phi_out_rad: float
    v: float  # eq. (4)
    # rotational (§3.2)
    movable_width_h: np.ndarray  # (H,) L_a^{hi}
    robot_width_h: np.ndarray  # (H,) L_r^{hi}(φ_g)
    rotation_needed_h: np.ndarray  # (H,) bool, eq. (5)
    rot_mu_obstacle_h: np.ndarray  # (H, K) rμ_o^{hi}, eq. (6)
    rot_mu_obstacle: np.ndarray  # (K,) rμ_o
    rot_mu_goal: np.ndarray  # (K,) rμ_g
    rot_mu_mix: np.ndarray  # (K,) rμ_mix
    h: np.ndarray  # (K,) h(ψ), eq. (7)
    psi_ori_rad: float
    omega_unlimited: float  # eq. (8), before the turning limit
    turn_factor: float  # 1 = the turning limit did not act
    omega: float
    model: str
    # travel hysteresis, stuck recovery, acceleration limits (docs/method.md §7.9)
    travel_weight: np.ndarray | None = None  # (K,) the weight φ_out was chosen with (None: plain argmax)
    stuck: bool = False  # less than stuck_progress_m net motion over the last stuck_window_s
    recovery: str = ""  # "" | "switch": travelling to the other side, away from where it got stuck
    recovery_started: bool = False  # a recovery started at this step
    v_cmd: float = 0.0  # the commanded speed: v and φ_out after the acceleration limit (§7.9)
    phi_cmd_rad: float = 0.0  # the commanded travel direction, robot frame
    #: per height, which of the scan's points (the first ones of ``points_h``) move (§7.5); only when the
    #: controller explains (the page's), else ()
    moving_h: tuple[np.ndarray, ...] = ()
    #: per height, the points of the previous scan that left the view at this step and were not remembered
    #: because they moved (robot frame)
    forgotten_h: tuple[np.ndarray, ...] = ()

    @property
    def turn_limited(self) -> bool:
        return self.turn_factor < 1.0

    @property
    def command(self) -> Command:
        return Command(self.v_cmd, self.phi_cmd_rad, self.omega)


def _per_height(n_h: int, la_g, lr_g, need_g, rmu_o_g) -> tuple:
    """The footprint mode's one rotation group reported at every height: L_a, L_r, the need and rμ_o repeated
    n_h times."""
    return np.repeat(la_g, n_h), np.repeat(lr_g, n_h), np.repeat(need_g, n_h), np.repeat(rmu_o_g, n_h, axis=0)


class Controller:
    """FPM with translational and rotational motion by heights. Holds only the orientation memory."""

    def __init__(
        self,
        params: ControllerParams,
        robot: RobotModel,
        heights_m: list[float],
        limits: Limits,
        dt_s: float | None = None,
        explain: bool = False,
    ):
        self.p = params
        self.explain = explain  # also judge every scan whole for the record's moving_h (docs/method.md §7.5)
        self.limits = limits
        self.dt_s = dt_s  # the control period, for the acceleration limits (None: from the step times)
        self.heights_m = tuple(heights_m)
        self.phi = fpm.direction_grid(params.grid_rad)
        self._phi_list = self.phi.tolist()  # the same floats, for picking one a step (a list index, not numpy's)
        self.step_rad = TWO_PI / len(self.phi)
        self.set_model(robot)
        self.reset()

    def __getstate__(self) -> dict:
        """A copy (a timeline's checkpoint, a pickle) leaves out :meth:`_derived`'s cache: it is remade on the next
        step, and its arrays (the turning limit's table among them) would ride in every copy."""
        state = self.__dict__.copy()
        state["_derived_of"] = None
        return state

    def set_model(self, robot: RobotModel) -> None:
        """Per-height circles for the chosen mode (scene-dependent: computed once, not per step)."""
        mode = self.p.model
        if mode == "circle":
            per_height = [robot.enclosing for _ in self.heights_m]
        elif mode == "footprint":
            per_height = [robot.circles for _ in self.heights_m]
        else:
            per_height = [robot.circles.at_height(h) for h in self.heights_m]
        self.circles_h: list[Circles] = per_height
        self._circle_rows = fpm.CircleRows([c.xy for c in per_height], [c.r for c in per_height])
        self._outside_fov: np.ndarray | None = None
        self._derived_of: tuple | None = None  # the (params, limits, values) of _derived()
        self.all_circles = robot.enclosing if mode == "circle" else robot.circles
        c = self.all_circles
        self._model_reach = float(np.max(np.hypot(c.xy[:, 0], c.xy[:, 1]) + c.r))  # the farthest model edge
        #: rotation is evaluated per height (by_height, circle) or once for all scans together (footprint)
        self._rot_circles = [self.all_circles] if mode == "footprint" else per_height
        self._rot_multi = [mode != "circle" and c.is_multi for c in self._rot_circles]
        # L_r facing the goal is the model's own left-right width: n·R(φ_g)o = o_y (scene-only, cached)
        self._width_facing = [
            float(np.max(c.xy[:, 1] + c.r) - np.min(c.xy[:, 1] - c.r)) if len(c) else 0.0 for c in self._rot_circles
        ]
        # a single centred circle sweeps nothing when it turns: no turning limit to check there
        self._turn_matters = [c.is_multi for c in self._rot_circles]
        self._turn_matters_arr = np.array(self._turn_matters, dtype=bool)
        # the rotation groups' circles end to end, for the compiled rotation step (_kernels_nb.rotation_step)
        sizes = [len(c) for c in self._rot_circles]
        ends = np.cumsum([0, *sizes])
        self._rot_blocks = np.ascontiguousarray(np.column_stack((ends[:-1], ends[1:])), dtype=np.int64)
        self._rot_xy = np.ascontiguousarray(
            np.concatenate([c.xy for c in self._rot_circles]).reshape(-1, 2), dtype=float
        )
        self._rot_r = np.ascontiguousarray(np.concatenate([c.r for c in self._rot_circles]), dtype=float)
        self._width_facing_arr = np.array(self._width_facing)
        self._rot_multi_arr = np.array(self._rot_multi, dtype=bool)
        self._cs_phi = (np.cos(self.phi), np.sin(self.phi))
        self._unit_phi = fpm.direction_vectors(len(self.phi))  # the obstacle PMF's exact unit vectors (§5.3)
        # how long the compiled obstacle PMF's workspace must be (the workspace itself is the last array of _derived's
        # pack, which a snapshot of the controller does not carry)
        self._paint_size = fpm.paint_workspace_size(self._circle_rows.n_heights, len(self.phi))

    def reset(self) -> None:
        self._memory = PointMemory(
            self.p.memory_s,
            self.p.influence + self._model_reach,
            self.p.motion_window_s,
            self.p.motion_tolerance_m,
            self.p.motion_spread_m,
            self.p.memory_travel_m,
            self.explain,
            self.p.memory_spacing_m,
        )
        self._target_yaw: float | None = None  # world yaw chosen at the previous step while turning
        self._travel_yaw: float | None = None  # world direction of the previous step's travel
        self._turn_side: float | None = None  # +1: front turned left of the goal, -1: right, for this turn
        self._hold_yaw: float | None = None  # world direction of the last travel (v > 0), for the hysteresis
        self._trail: deque = deque()  # (t, x, y) over the stuck window
        self._recovery_until = -math.inf
        self._stuck_yaw: float | None = None  # world direction it travelled when it got stuck
        self._vel = (0.0, 0.0)  # the last commanded velocity, world frame
        self._omega = 0.0  # the last commanded ω
        self._t_prev: float | None = None

    # -----------------------------------------------------------------------------------------
    def step(
        self,
        scans: Sequence[Scan],
        goal_robot_m: tuple[float, float],
        pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
        t_s: float = 0.0,
    ) -> ControlRecord:
        """One control step from the scans (robot frame), the goal in the robot frame and the robot's
        odometry pose (used only by the short-term memory of what left the field of view)."""
        p, lim, phi = self.p, self.limits, self.phi
        n_h = len(scans)
        yaw_rad = pose[2]
        points_h = self._memory.update(scans, pose, t_s) if p.memory_s > 0 else tuple(s.points_m for s in scans)
        gx, gy = goal_robot_m
        dist = math.hypot(gx, gy)
        phi_g = math.atan2(gy, gx)

        # --- translation: tμ_o^{hi} per height, eq. (3), tμ_g, tμ_mix, eq. (4)
        if self._outside_fov is None:
            self._outside_fov = np.array([fpm.fov_mask(phi, s.fov_rad) for s in scans])
            self._range_h = np.array([s.range_m for s in scans])
            taper = np.array([fpm.fov_taper(phi, s.fov_rad, p.fov_margin_rad) for s in scans])
            self._fov_taper = taper if (taper < 1.0).any() and p.fov_margin_rad > 0 else None
            rng = [self._range_h.max(initial=0.0)] if p.model == "footprint" else self._range_h
            self._alpha_g = np.ascontiguousarray(rng, dtype=float)  # the sensor range per rotation group
            self._outside_fov = np.ascontiguousarray(self._outside_fov, dtype=np.bool_)
            if self._fov_taper is not None:
                self._fov_taper = np.ascontiguousarray(self._fov_taper, dtype=float)
            self._no_taper = np.empty((0, len(phi)))
        stacked = self._memory.take_stacked() if p.memory_s > 0 else None  # the compiled memory stacks them itself
        if stacked is None:
            stacked = fpm.stack_points(points_h)  # (H, P, 2), padded far away
        stuck = self._stuck(pose, t_s, dist)
        prev = (
            None
            if (self._travel_yaw is None or p.travel_tie_tolerance <= 0)
            else wrap_angle(self._travel_yaw - yaw_rad)
        )
        rotated = None  # the compiled control step's (rμ_g, rotation, ω, turning-limit factor, command or None)
        rotation_compiles, keep, packed = self._derived()
        may_start = stuck and t_s >= self._recovery_until and self._hold_yaw is not None  # a stuck recovery
        compiled = None
        if kernels.enabled():
            # one compiled call from the notches to φ_out, and on from there to ω and the turning limit where the
            # rotation can be compiled too (_kernels_nb.control_step); None: the reference's step
            if rotation_compiles:
                compiled = self._control_compiled(
                    stacked, phi_g, dist, yaw_rad, t_s, may_start, prev, packed, points_h, stuck
                )  # fmt: skip
                if type(compiled) is ControlRecord:  # the whole step, the record made from the kernel's rows
                    return compiled
            else:
                compiled = self._translation_compiled(stacked, phi_g, dist, yaw_rad, t_s, may_start, prev, packed)
        if compiled is not None:
            mu_o_h, mu_o, mu_g, mu_mix, weight, phi_out, v, recovery, started, rotated = compiled
        else:
            near = fpm.near_points(stacked, p.influence + self._model_reach)
            mu_o_h = fpm.mu_obstacle_heights(near, self._circle_rows, phi, self._outside_fov, p.d_s, p.influence)
            if self._fov_taper is not None:
                mu_o_h *= self._fov_taper  # travel along the FOV edge sweeps the model through the unseen
            mu_o = mu_o_h.min(axis=0)  # eq. (3), fpm.integrate
            mu_g = fpm.mu_goal(phi, phi_g, dist, p.epsilon, p.eta)
            mu_mix = np.minimum(mu_g, mu_o)
            recovery, started, weight = self._travel_hysteresis(mu_mix, stuck, phi_g, yaw_rad, t_s)
            phi_out, v, _ = fpm.defuzzify_translation(
                mu_mix, phi, phi_g, lim.v_max, lim.v_min, p.travel_tie_tolerance, prev, weight
            )
        self._travel_yaw = yaw_rad + phi_out if v > 0 else None
        if v > 0:
            self._hold_yaw = yaw_rad + phi_out

        # --- rotation: L_a, L_r, eq. (5), eq. (6) per height (footprint: one group for all scans)
        if rotated is not None:
            rmu_g, (la_g, left_g, right_g, need_g, rmu_o_g, rmu_o, rmu_mix, h, k), omega0, factor, _ = rotated
        else:
            groups = stacked.reshape(1, -1, 2) if p.model == "footprint" else stacked
            alpha = self._alpha_g  # each group's sensor range (footprint: the longest)
            peak = phi_out if p.rot_goal == "travel" else phi_g
            rmu_g = mu_g if peak == phi_g else fpm.mu_goal(phi, peak, dist, p.epsilon, p.eta)
            if kernels.enabled() and rotation_compiles:
                la_g, left_g, right_g, need_g, rmu_o_g, rmu_o, rmu_mix, h, k = self._rotation_compiled(
                    groups, alpha, phi_g, rmu_g, yaw_rad
                )
            else:
                la_g, left_g, right_g, need_g, rmu_o_g, rmu_o, rmu_mix, h, k = self._rotation(
                    groups, alpha, phi_g, rmu_g, yaw_rad
                )
            omega0 = fpm.angular_speed(float(phi[k]), lim.omega_max, lim.omega_min, self.step_rad)
            # --- the turning limit (docs/method.md §7.4): the swept model must keep clearance at every height
            factor = 1.0
            if omega0 != 0.0 and p.turn_horizon_s > 0:
                sweep = omega0 * p.turn_horizon_s
                for pts, circ, matters in zip(groups, self._rot_circles, self._turn_matters):
                    if factor == 0.0:
                        break
                    if not matters:
                        continue
                    factor = min(factor, fpm.turn_limit_factor(circ.xy, circ.r, pts, sweep, keep))
        lr_g = self._width_facing_arr
        if len(la_g) == n_h:
            la_h, lr_h, need_h, rmu_o_h = la_g, lr_g, need_g, rmu_o_g
        else:  # footprint: every height reports the one evaluation of all scans together
            la_h, lr_h, need_h, rmu_o_h = _per_height(n_h, la_g, lr_g, need_g, rmu_o_g)
        psi_ori = self._phi_list[k]
        omega = omega0 * factor
        if rotated is not None and rotated[4] is not None:  # applied by the compiled step (_kernels_nb.accelerate)
            v_cmd, phi_cmd, omega, vx, vy = rotated[4]
            self._t_prev, self._vel, self._omega = t_s, (vx, vy), omega
        else:
            v_cmd, phi_cmd, omega = self._accelerate(v, phi_out, omega, factor < 1.0, mu_o, yaw_rad, t_s)
        # positional, in the fields' order (a class called with keywords builds a dict of them: 1.4 µs a step)
        return ControlRecord(
            phi,  # phi_rad
            self.heights_m,  # heights_m
            points_h,  # points_h
            phi_g,  # phi_goal_rad
            dist,  # goal_distance_m
            mu_o_h,  # mu_obstacle_h
            mu_o,  # mu_obstacle
            mu_g,  # mu_goal
            mu_mix,  # mu_mix
            phi_out,  # phi_out_rad
            v,  # v
            la_h,  # movable_width_h
            lr_h,  # robot_width_h
            need_h,  # rotation_needed_h
            rmu_o_h,  # rot_mu_obstacle_h
            rmu_o,  # rot_mu_obstacle
            rmu_g,  # rot_mu_goal
            rmu_mix,  # rot_mu_mix
            h,  # h
            psi_ori,  # psi_ori_rad
            omega0,  # omega_unlimited
            factor,  # turn_factor
            omega,  # omega
            p.model,  # model
            weight,  # travel_weight
            stuck,  # stuck
            recovery,  # recovery
            started,  # recovery_started
            v_cmd,  # v_cmd
            phi_cmd,  # phi_cmd_rad
            self._memory.moving_h if p.memory_s > 0 else (),  # moving_h
            self._memory.dropped_h if p.memory_s > 0 else (),  # forgotten_h
        )

    def _rotation(self, groups, alpha, phi_g: float, rmu_g: np.ndarray, yaw_rad: float):
        """The rotational decision (docs/method.md §6): L_a per group, eq. (5), rμ_o per group (eq. 6) and their
        logical product, rμ_mix, h (eq. 7) and ψ_ori's index (:meth:`_choose_orientation`). The reference of
        _kernels_nb.rotation_step."""
        p, phi = self.p, self.phi
        la_g, left_g, right_g = fpm.movable_widths(groups, phi_g, p.lookahead, alpha)
        lr_g = self._width_facing_arr
        need_g = self._rot_multi_arr & (la_g < lr_g + 2.0 * p.d_s + p.d_r)  # eq. (5), fpm.needs_rotation
        rmu_o_g = np.ones((len(la_g), len(phi)))
        for i in need_g.nonzero()[0]:
            circ = self._rot_circles[i]
            rmu_o_g[i] = fpm.mu_obstacle_rot(
                float(la_g[i]), fpm.robot_width(circ.xy, circ.r, phi, phi_g, self._cs_phi), p.d_s, p.d_r
            )
        rmu_o = rmu_o_g.min(axis=0)  # rμ_o, the same logical product (fpm.integrate)
        rmu_mix = np.minimum(rmu_g, rmu_o)
        h = fpm.orientation_score(rmu_mix, p.zeta_rad)
        if need_g.any() and not rmu_o.any():
            # no orientation keeps d_s (an obstacle right on the path): rotation cannot help, hold the
            # orientation and let the translational PMF find the way round
            self._target_yaw = None
            k = int(np.abs(phi).argmin())
        else:
            k = self._choose_orientation(h, phi_g, need_g, la_g, lr_g, (left_g, right_g), yaw_rad)
        return la_g, left_g, right_g, need_g, rmu_o_g, rmu_o, rmu_mix, h, k

    def _rotation_compiled(self, groups, alpha, phi_g: float, rmu_g: np.ndarray, yaw_rad: float):
        """:meth:`_rotation` in one compiled call (_kernels_nb.rotation_step)."""
        p = self.p
        g_out, need_g, rmu_o_g, pmf, k, target, side = kernels.get().rotation_step(
            np.ascontiguousarray(groups, dtype=float), math.cos(phi_g), math.sin(phi_g), float(p.lookahead),
            alpha,
            self._width_facing_arr, self._rot_multi_arr, float(p.d_s), float(p.d_r), self._rot_xy, self._rot_r,
            self._rot_blocks, self._cs_phi[0], self._cs_phi[1], self.phi, float(phi_g), rmu_g,
            int(round(p.zeta_rad / self.step_rad)),
            self.step_rad, float(p.tie_tolerance),
            np.nan if self._target_yaw is None else float(self._target_yaw),
            0.0 if self._turn_side is None else float(self._turn_side), float(yaw_rad),
        )  # fmt: skip
        self._target_yaw = None if target != target else float(target)
        self._turn_side = None if side == 0.0 else float(side)
        return g_out[0], g_out[1], g_out[2], need_g, rmu_o_g, pmf[0], pmf[1], pmf[2], int(k)

    def _accelerate(
        self, v: float, phi_out: float, omega: float, turn_limited: bool, mu_o: np.ndarray, yaw: float, t_s: float
    ) -> tuple[float, float, float]:
        """The acceleration limits of the base (docs/method.md §7.9): the commanded velocity vector moves toward
        the FPM's (v, φ_out) by at most ``accel_max``·dt, ω toward its target by at most ``alpha_max``·dt.
        Braking for safety is never limited: the command's speed stays within eq. (4) of the obstacle grade
        in the direction it actually goes, v ≤ tμ_o(φ_cmd)(v_max − v_min) + v_min, and 0 where tμ_o is 0 (so
        nothing moves where the sensors and the memory do not see: tμ_o is 0 there), and a turn the turning
        limit cut is never faster than the cut ω."""
        lim = self.limits
        dt = self._dt(t_s)
        self._t_prev = t_s
        ax, ay = v * math.cos(yaw + phi_out), v * math.sin(yaw + phi_out)
        if lim.accel_max > 0 and dt > 0:
            px, py = self._vel
            dx, dy = ax - px, ay - py
            step = math.hypot(dx, dy)
            room = lim.accel_max * dt
            if step > room:
                ax, ay = px + dx * room / step, py + dy * room / step
        speed = math.hypot(ax, ay)
        if speed > 1e-9:
            phi_cmd = wrap_angle(math.atan2(ay, ax) - yaw)
            k = int(round((phi_cmd - self._phi_list[0]) / self.step_rad)) % len(self._phi_list)
            grade = float(mu_o[k])
            cap = grade * (lim.v_max - lim.v_min) + lim.v_min if grade > 0 else 0.0
            if speed > cap:  # brake at once: toward an obstacle, or toward the unseen
                ax, ay = ax * cap / speed, ay * cap / speed
                speed = cap
        else:
            phi_cmd, speed, ax, ay = phi_out, 0.0, 0.0, 0.0
        self._vel = (ax, ay)
        w = omega
        if lim.alpha_max > 0 and dt > 0:
            room = lim.alpha_max * dt
            w = min(max(omega, self._omega - room), self._omega + room)
            if turn_limited and (w * omega < 0 or abs(w) > abs(omega)):
                w = omega  # the turning limit cut ω for clearance: that binds over the acceleration
        self._omega = w
        return speed, phi_cmd, w

    def _dt(self, t_s: float) -> float:
        """The time since the last command, for the acceleration limits (0 before the first)."""
        return self.dt_s if self.dt_s is not None else (t_s - self._t_prev if self._t_prev is not None else 0.0)

    def _stuck(self, pose: tuple[float, float, float], t_s: float, dist: float) -> bool:
        """Stuck: less than ``stuck_progress_m`` net motion over the last ``stuck_window_s`` (and not at the
        goal), from the trail of odometry poses (docs/method.md §7.9)."""
        p = self.p
        if p.stuck_window_s <= 0:
            return False
        trail = self._trail
        trail.append((t_s, pose[0], pose[1]))
        while len(trail) > 1 and trail[1][0] <= t_s - p.stuck_window_s + 1e-9:
            trail.popleft()
        t0, x0, y0 = trail[0]
        return (
            t_s - t0 >= p.stuck_window_s - 1e-9
            and dist > 0.05
            and math.hypot(pose[0] - x0, pose[1] - y0) < p.stuck_progress_m
        )

    def _travel_hysteresis(
        self, mu_mix: np.ndarray, stuck: bool, phi_g: float, yaw: float, t_s: float
    ) -> tuple[str, bool, np.ndarray | None]:
        """The travel hysteresis and the stuck recovery (docs/method.md §7.9). Returns (recovery, recovery
        started, the weight for φ_out or None).

        Moving along φ_out lowers tμ_mix there (sideways motion turns the goal bearing away from it, nearing
        the obstacles on that side deepens their notches), so a plain argmax between two near-equal ways
        alternates every step. The weight favours the previous travel direction and penalises reversing.
        Stuck (:meth:`_stuck`): for ``recovery_s`` the robot deliberately takes the best way more than 90° from
        the one it got stuck on ("switch"). The 90° boundaries carry a 1e-9 rad margin: a direction exactly 90°
        off must count the same in a mirrored scene."""
        p = self.p
        recovery, started = "", False
        if stuck and t_s >= self._recovery_until and self._hold_yaw is not None:
            away = fpm.angular_distance(self.phi, wrap_angle(self._hold_yaw - yaw)) > 0.5 * math.pi + 1e-9
            cand = np.where(away, mu_mix, 0.0)
            k = fpm.best_direction(cand, self.phi, phi_g)
            if cand[k] > 0:  # a way out on the other side: take it
                self._stuck_yaw = self._hold_yaw
                self._hold_yaw = yaw + float(self.phi[k])
                self._recovery_until = t_s + p.recovery_s
                self._trail.clear()
                started = True
        if t_s < self._recovery_until:
            recovery = "switch"
        args = self._weight_args(yaw, recovery)
        if args is None:
            return recovery, started, None
        prev, back = args
        weight = fpm.travel_weight(self.phi, prev, p.travel_hold, p.travel_hold_rad, p.reverse_penalty)
        if back is not None:  # keep away from the way it got stuck on
            weight[fpm.angular_distance(self.phi, back) < 0.5 * math.pi - 1e-9] *= 0.5
        return recovery, started, weight

    def _weighted(self) -> bool:
        """Whether φ_out is chosen with the travel weight: a last travel direction, and a hold or a penalty."""
        p = self.p
        return self._hold_yaw is not None and (p.travel_hold > 0 or p.reverse_penalty > 0)

    def _weight_args(self, yaw: float, recovery: str) -> tuple[float, float | None] | None:
        """The travel weight's previous direction and, in a recovery, the direction it got stuck on (robot
        frame); None: no weight."""
        if not self._weighted():
            return None
        back = wrap_angle(self._stuck_yaw - yaw) if recovery and self._stuck_yaw is not None else None
        return wrap_angle(self._hold_yaw - yaw), back

    def _translation_args(self, stacked, phi_g: float, dist: float, yaw: float, t_s: float, may_start: bool, prev):
        """The per-step arguments of _kernels_nb.translation_step (the first ones of control_step too)."""
        hold, stuck = self._hold_yaw, self._stuck_yaw
        return (  # (the goal PMF's heights from the distance: _kernels_nb._goal_heights, fpm.goal_heights' operations)
            stacked, float(phi_g), float(dist), np.nan if hold is None else float(hold),
            np.nan if stuck is None else float(stuck), float(yaw), float(t_s), float(self._recovery_until),
            bool(may_start), float(phi_g if prev is None else prev),
        )  # fmt: skip

    def _translation_result(self, mu_o_h, out, j, k, state, phi_g: float, t_s: float, prev):
        """The compiled translation's results for :meth:`step`, its recovery state applied (as
        :meth:`_travel_hysteresis` does): (tμ_o^{hi}, tμ_o, tμ_g, tμ_mix, weight, φ_out, v, recovery, started);
        ``out[j:j + 4]`` holds (tμ_o, tμ_g, tμ_mix, weight)."""
        p, lim, phi = self.p, self.limits, self.phi
        started = state[3]
        if started:
            self._start_recovery(state)
        mu_mix = out[j + 2]  # (rows by index: unpacking a 2-D array iterates it, twice as slow)
        weight = out[j + 3] if self._weighted() else None
        if k < 0:  # a tie on both sides with the goal straight at the reference: the reference's rule
            k = fpm.best_direction(mu_mix if weight is None else mu_mix * weight, phi, phi_g if prev is None else prev,
                                   p.travel_tie_tolerance, phi_g)  # fmt: skip
        return (
            mu_o_h,
            out[j],
            out[j + 1],
            mu_mix,
            weight,
            self._phi_list[k],
            float(mu_mix[k]) * (lim.v_max - lim.v_min) + lim.v_min,  # (a float's arithmetic: the same as numpy's)
            "switch" if t_s < self._recovery_until else "",
            bool(started),
        )

    def _start_recovery(self, state) -> None:
        """A stuck recovery the compiled translation started (its state: hold_yaw, stuck_yaw, recovery_until,
        started): a way out on the other side, taken as :meth:`_travel_hysteresis` takes it."""
        hold_yaw, stuck_yaw, until, _ = state
        self._stuck_yaw, self._hold_yaw, self._recovery_until = float(stuck_yaw), float(hold_yaw), float(until)
        self._trail.clear()

    def _translation_compiled(
        self, stacked, phi_g: float, dist: float, yaw: float, t_s: float, may_start, prev, packed
    ):  # fmt: skip
        """The translation part of :meth:`step` from the points to φ_out and v, the stuck recovery's start
        included, in one compiled call (_kernels_nb.translation_step, which leaves out the points beyond reach
        as fpm.near_points does), with None for the rotation (made in Python); None where the recovery's choice
        needs the reference (nothing changed)."""
        mu_o_h, out, k, state = kernels.get().translation_step(
            *self._translation_args(stacked, phi_g, dist, yaw, t_s, may_start, prev), *packed
        )  # (the pack of _derived: its arrays and numbers)
        if k == -2:
            return None
        return (*self._translation_result(mu_o_h, out, 0, k, state, phi_g, t_s, prev), None)

    def _derived(self) -> tuple:
        """What follows from the parameters, the limits and the model alone (the simulator may replace the
        parameters or the limits between two steps): whether the rotation step compiles (not where ζ spans more
        than the grid, orientation_score's reference case), the turning limit's clearance, and on the compiled path
        the constant arguments of _kernels_nb.translation_step and control_step: their arrays and numbers in one pack
        (else None). Made on a step, after the field of view is known."""
        p, lim = self.p, self.limits
        of = self._derived_of
        if of is None or of[0] is not p or of[1] is not lim or (of[2][2] is None and kernels.enabled()):
            zeta_n = int(round(p.zeta_rad / self.step_rad))
            compiles = zeta_n <= len(self.phi)
            keep = p.d_s if p.turn_clearance_m is None else p.turn_clearance_m
            packed = None
            if kernels.enabled():
                kn = kernels.get()
                rows = self._circle_rows
                ux, uy = self._unit_phi
                omega_k, turn_cos, turn_sin, turn_off = fpm.turn_table(
                    self.phi, lim.omega_max, lim.omega_min, self.step_rad, p.turn_horizon_s
                )
                # the numbers and the arrays by name, packed in the kernels' own orders (CONTROL_SCALARS, as
                # float64 with True and False as 1 and 0; CONTROL_ARRAYS): a name left out is a KeyError, not a shift
                numbers = {
                    "within": p.influence + self._model_reach, "d_s": p.d_s, "influence": p.influence,
                    "tolerance": fpm.NOTCH_TOLERANCE, "recovery_s": p.recovery_s, "hold": p.travel_hold,
                    "hold_rad": p.travel_hold_rad, "penalty": p.reverse_penalty, "travel_tie": p.travel_tie_tolerance,
                    "footprint": p.model == "footprint", "lookahead": p.lookahead, "d_r": p.d_r,
                    "rot_travel": p.rot_goal == "travel", "zeta_n": zeta_n, "step": self.step_rad,
                    "tie_tolerance": p.tie_tolerance, "turn_on": p.turn_horizon_s > 0, "keep": keep,
                    "accel_max": lim.accel_max, "alpha_max": lim.alpha_max, "v_max": lim.v_max, "v_min": lim.v_min,
                    "epsilon": p.epsilon, "eta": p.eta,
                }  # fmt: skip
                arrays = {
                    "cxy": rows.xy, "cr": rows.r, "blocks": rows.block_rows, "ux": ux, "uy": uy,
                    "outside_fov": self._outside_fov,
                    "taper": self._fov_taper if self._fov_taper is not None else self._no_taper, "phi": self.phi,
                    "alpha": self._alpha_g, "width_facing": self._width_facing_arr, "rot_multi": self._rot_multi_arr,
                    "circ_xy": self._rot_xy, "circ_r": self._rot_r, "circ_blocks": self._rot_blocks,
                    "cos_phi": self._cs_phi[0], "sin_phi": self._cs_phi[1], "omega_k": omega_k, "turn_cos": turn_cos,
                    "turn_sin": turn_sin, "turn_off": turn_off, "turn_matters": self._turn_matters_arr,
                    "scalars": np.array([float(numbers[n]) for n in kn.CONTROL_SCALARS]),
                    "table": np.zeros(self._paint_size),  # the obstacle PMF's workspace, this controller's own
                }  # fmt: skip
                packed = kernels.pack([arrays[n] for n in kn.CONTROL_ARRAYS])
            self._derived_of = (p, lim, (compiles, keep, packed))
        return self._derived_of[2]

    def _control_compiled(
        self, stacked, phi_g: float, dist: float, yaw: float, t_s: float, may_start, prev, packed, points_h, stuck
    ):  # fmt: skip
        """:meth:`_translation_compiled`, the rotation (:meth:`_rotation_compiled`), ω and the turning limit in one
        compiled call (_kernels_nb.control_step), the acceleration limits too (:meth:`_accelerate`, compiled).
        Nearly always the whole step: returns its record, made as :meth:`step` makes it (:meth:`_record_compiled`).
        Else returns the translation's results and (rμ_g, the rotation's results, ω, the turning limit's factor,
        None: the translation left a tie to the reference, whose φ_out the command needs), or None for the second
        where the rotation needs that φ_out too (``rot_goal: travel``); None where the recovery's choice needs the
        reference (nothing changed)."""
        n_h = stacked.shape[0]
        n_g = 1 if self.p.model == "footprint" else n_h  # footprint: one group
        # every PMF of the step in one array's rows (_kernels_nb.control_step): one array made here instead of
        # seven handed back by the kernel (each costs a call into Python)
        rows = np.empty((n_h + n_g + 8, len(self.phi)))
        g_out = np.empty((3, n_g))  # (la, left, right) per group, and whether each needs rotation: written into
        need_g = np.empty(n_g, dtype=np.bool_)
        dt = self._dt(t_s)
        k, state, k_rot, target, side, omega0, factor, cmd = kernels.get().control_step(
            rows, g_out, need_g, *self._translation_args(stacked, phi_g, dist, yaw, t_s, may_start, prev),
            np.nan if self._target_yaw is None else float(self._target_yaw),
            0.0 if self._turn_side is None else float(self._turn_side), float(dt), *self._vel, float(self._omega),
            *packed,
        )  # fmt: skip
        if k == -2:
            return None
        if k >= 0 and k_rot >= 0:
            return self._record_compiled(
                rows, g_out, need_g, n_h, n_g, k, state, k_rot, target, side, omega0, factor, cmd, points_h, phi_g,
                dist, yaw, t_s, stuck,
            )  # fmt: skip
        translation = self._translation_result(rows[:n_h], rows, n_h, k, state, phi_g, t_s, prev)
        if k_rot < 0:
            return (*translation, None)
        self._target_yaw = None if target != target else float(target)
        self._turn_side = None if side == 0.0 else float(side)
        j = n_h + 5 + n_g  # rμ_o, rμ_mix, h
        rotation = (g_out[0], g_out[1], g_out[2], need_g, rows[n_h + 5 : j], rows[j], rows[j + 1], rows[j + 2],
                    int(k_rot))  # fmt: skip
        # the command after the acceleration limits, unless the translation left a tie to the reference (k < 0)
        return (*translation, (rows[n_h + 4], rotation, float(omega0), float(factor), cmd if k >= 0 else None))

    def _record_compiled(
        self, rows, g_out, need_g, n_h, n_g, k, state, k_rot, target, side, omega0, factor, cmd, points_h, phi_g,
        dist, yaw, t_s, stuck,
    ) -> ControlRecord:  # fmt: skip
        """The rest of :meth:`step` after a compiled control step that left nothing to the reference (k ≥ 0 and the
        rotation run): the state after it (as :meth:`_translation_result`, :meth:`_control_compiled` and
        :meth:`step` apply it, in the same order) and the record, its PMFs views of ``rows`` (the layout of
        _kernels_nb.control_step). Made in one place without the tuples the general path passes between them."""
        p, lim = self.p, self.limits
        started = state[3]
        if started:
            self._start_recovery(state)
        mu_mix = rows[n_h + 2]
        weight = rows[n_h + 3] if self._weighted() else None
        phi_out = self._phi_list[k]
        v = float(mu_mix[k]) * (lim.v_max - lim.v_min) + lim.v_min  # (a float's arithmetic: the same as numpy's)
        recovery = "switch" if t_s < self._recovery_until else ""
        self._target_yaw = None if target != target else float(target)
        self._turn_side = None if side == 0.0 else float(side)
        self._travel_yaw = yaw + phi_out if v > 0 else None
        if v > 0:
            self._hold_yaw = yaw + phi_out
        v_cmd, phi_cmd, omega, vx, vy = cmd
        self._t_prev, self._vel, self._omega = t_s, (vx, vy), omega
        j = n_h + 5 + n_g  # rμ_o, rμ_mix, h
        if n_g == n_h:
            la_h, lr_h, need_h, rmu_o_h = g_out[0], self._width_facing_arr, need_g, rows[n_h + 5 : j]
        else:  # footprint: every height reports the one evaluation of all scans together
            la_h, lr_h, need_h, rmu_o_h = _per_height(n_h, g_out[0], self._width_facing_arr, need_g, rows[n_h + 5 : j])
        memory = p.memory_s > 0
        return ControlRecord(  # positional, in the fields' order
            self.phi, self.heights_m, points_h, phi_g, dist, rows[:n_h], rows[n_h], rows[n_h + 1], mu_mix, phi_out, v,
            la_h, lr_h, need_h, rmu_o_h, rows[j], rows[n_h + 4], rows[j + 1], rows[j + 2], self._phi_list[k_rot],
            float(omega0), float(factor), omega, p.model, weight, stuck, recovery, bool(started), v_cmd, phi_cmd,
            self._memory.moving_h if memory else (), self._memory.dropped_h if memory else (),
        )  # fmt: skip

    def _choose_orientation(
        self,
        h: np.ndarray,
        phi_g: float,
        need_h: np.ndarray,
        la_h: np.ndarray,
        lr_h: np.ndarray,
        sides: tuple[np.ndarray, np.ndarray],
        yaw_rad: float,
    ) -> int:
        """ψ_ori = argmax h (eq. 7, grades higher-is-better). Near-ties (within ``tie_tolerance`` of the best)
        go to the orientation closest to the previous step's choice; the side of the goal direction the
        front turns to is fixed when the turn starts: toward the nearer side of the gap (docs/method.md §7.2), and kept
        while rotation is needed, so a turn that starts in a wide gap keeps its side as the gap narrows."""
        phi = self.phi
        best = float(np.maximum.reduce(h))
        if not need_h.any():
            self._target_yaw = None
            self._turn_side = None
            cand = np.flatnonzero(h >= best - 1e-12)
            return int(cand[np.abs(fpm.wrap(phi[cand] - phi_g)).argmin()])
        cand = np.flatnonzero(h >= best * (1.0 - self.p.tie_tolerance) - 1e-12)
        if self._turn_side is None:
            margin = la_h - lr_h
            i = int(np.where(need_h, margin, np.inf).argmin())
            left, right = sides[0][i], sides[1][i]
            self._turn_side = -1.0 if right < left else 1.0  # turn the front toward the nearer side
        on_side = cand[np.sign(fpm.wrap(phi[cand] - phi_g)) == self._turn_side]
        pool = on_side if len(on_side) else cand
        if self._target_yaw is not None:
            ref = wrap_angle(self._target_yaw - yaw_rad)
            k = int(pool[np.abs(fpm.wrap(phi[pool] - ref)).argmin()])
        else:
            k = int(pool[h[pool].argmax()])
        self._target_yaw = float(wrap_angle(yaw_rad + phi[k]))
        return k
