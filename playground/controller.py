"""The FPM controller: scans per height → every PMF stage → (v, φ_out, ω), all kept in a record.

The record is the one source the web panels, the metrics and the tests read; nothing recomputes the
controller on the side. Model modes (docs/method.md §3.5): ``circle`` (one enclosing circle, translation only),
``footprint`` (all circles against all scans), ``by_height`` (each height's circles against its own scan).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import fpm, kernels
from .angles import TWO_PI
from .robot import Circles, RobotModel
from .sensors import Scan
from .specs import ControllerParams, Limits


@dataclass(frozen=True)
class Command:
    v: float  # m/s
    phi_out_rad: float  # travel direction, robot frame
    omega: float  # rad/s


@dataclass(frozen=True)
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

    @property
    def turn_limited(self) -> bool:
        return self.turn_factor < 1.0

    @property
    def command(self) -> Command:
        return Command(self.v, self.phi_out_rad, self.omega)


class Controller:
    """FPM with translational and rotational motion by heights. Holds only the orientation memory."""

    def __init__(self, params: ControllerParams, robot: RobotModel, heights_m: list[float], limits: Limits):
        self.p = params
        self.limits = limits
        self.heights_m = tuple(heights_m)
        self.phi = fpm.direction_grid(params.grid_rad)
        self.step_rad = TWO_PI / len(self.phi)
        self.set_model(robot)
        self.reset()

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
        self.all_circles = robot.enclosing if mode == "circle" else robot.circles
        c = self.all_circles
        self._model_reach = float(np.max(np.hypot(c.xy[:, 0], c.xy[:, 1]) + c.r))  # the farthest model edge
        #: rotation is evaluated per height (by_height, circle) or once for all scans together (footprint)
        self._rot_circles = [self.all_circles] if mode == "footprint" else per_height
        self._rot_multi = [mode != "circle" and c.is_multi for c in self._rot_circles]
        # L_r facing the goal is the model's own left-right width: n·R(φ_g)o = o_y (scene-only, cached)
        self._width_facing = [float(np.max(c.xy[:, 1] + c.r) - np.min(c.xy[:, 1] - c.r)) if len(c) else 0.0
                              for c in self._rot_circles]
        # a single centred circle sweeps nothing when it turns: no turning limit to check there
        self._turn_matters = [c.is_multi for c in self._rot_circles]
        self._width_facing_arr = np.array(self._width_facing)
        self._rot_multi_arr = np.array(self._rot_multi, dtype=bool)
        self._cs_phi = (np.cos(self.phi), np.sin(self.phi))

    def reset(self) -> None:
        self._memory = PointMemory(self.p.memory_s, self.p.influence + self._model_reach)
        self._target_yaw: float | None = None  # world yaw chosen at the previous step while turning
        self._travel_yaw: float | None = None  # world direction of the previous step's travel
        self._turn_side: float | None = None  # +1: front turned left of the goal, -1: right, for this turn

    # -----------------------------------------------------------------------------------------
    def step(self, scans: list[Scan], goal_robot_m: tuple[float, float],
             pose: tuple[float, float, float] = (0.0, 0.0, 0.0), t_s: float = 0.0) -> ControlRecord:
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
        stacked = fpm.stack_points(points_h)  # (H, P, 2), padded far away
        mu_o_h = fpm.mu_obstacle_heights(fpm.near_points(stacked, p.influence + self._model_reach),
                                         self._circle_rows, phi, self._outside_fov, p.d_s, p.influence)
        mu_o = mu_o_h.min(axis=0)  # eq. (3), fpm.integrate
        mu_g = fpm.mu_goal(phi, phi_g, dist, p.epsilon, p.eta)
        mu_mix = np.minimum(mu_g, mu_o)
        prev = None if (self._travel_yaw is None or p.travel_tie_tolerance <= 0) else float(
            fpm.wrap(self._travel_yaw - yaw_rad))
        phi_out, v, _ = fpm.defuzzify_translation(mu_mix, phi, phi_g, lim.v_max, lim.v_min, p.travel_tie_tolerance,
                                                  prev)
        self._travel_yaw = yaw_rad + phi_out if v > 0 else None

        # --- rotation: L_a, L_r, eq. (5), eq. (6) per height (footprint: one group for all scans)
        if p.model == "footprint":
            groups = stacked.reshape(1, -1, 2)
            alpha = self._range_h.max(initial=0.0)
        else:
            groups, alpha = stacked, self._range_h
        la_g, left_g, right_g = fpm.movable_widths(groups, phi_g, p.lookahead, alpha)
        lr_g = self._width_facing_arr
        need_g = self._rot_multi_arr & (la_g < lr_g + 2.0 * p.d_s + p.d_r)  # eq. (5), fpm.needs_rotation
        sides = (left_g, right_g)
        n_g = len(la_g)
        rmu_o_g = np.ones((n_g, len(phi)))
        for i in need_g.nonzero()[0]:
            circ = self._rot_circles[i]
            rmu_o_g[i] = fpm.mu_obstacle_rot(float(la_g[i]), fpm.robot_width(circ.xy, circ.r, phi, phi_g, self._cs_phi),
                                             p.d_s, p.d_r)
        if n_g == n_h:
            la_h, lr_h, need_h, rmu_o_h = la_g, lr_g, need_g, rmu_o_g
        else:  # footprint: every height reports the one evaluation of all scans together
            la_h, lr_h = np.repeat(la_g, n_h), np.repeat(lr_g, n_h)
            need_h, rmu_o_h = np.repeat(need_g, n_h), np.repeat(rmu_o_g, n_h, axis=0)
        rmu_o = rmu_o_g.min(axis=0)  # rμ_o, the same logical product (fpm.integrate)
        peak = phi_out if p.rot_goal == "travel" else phi_g
        rmu_g = mu_g if peak == phi_g else fpm.mu_goal(phi, peak, dist, p.epsilon, p.eta)
        rmu_mix = np.minimum(rmu_g, rmu_o)
        h = fpm.orientation_score(rmu_mix, p.zeta_rad)
        if need_g.any() and not rmu_o.any():
            # no orientation keeps d_s (an obstacle right on the path): rotation cannot help, hold the
            # orientation and let the translational PMF find the way round
            self._target_yaw = None
            k = int(np.abs(phi).argmin())
        else:
            k = self._choose_orientation(h, phi_g, need_g, la_g, lr_g, sides, yaw_rad)
        psi_ori = float(phi[k])
        omega0 = fpm.angular_speed(psi_ori, lim.omega_max, lim.omega_min, self.step_rad)

        # --- the turning limit (docs/method.md §7.4): the swept model must keep clearance at every height
        factor = 1.0
        if omega0 != 0.0 and p.turn_horizon_s > 0:
            sweep = omega0 * p.turn_horizon_s
            keep = p.d_s if p.turn_clearance_m is None else p.turn_clearance_m
            for pts, circ, matters in zip(groups, self._rot_circles, self._turn_matters):
                if factor == 0.0:
                    break
                if not matters:
                    continue
                factor = min(factor, fpm.turn_limit_factor(circ.xy, circ.r, pts, sweep, keep))
        omega = omega0 * factor
        return ControlRecord(
            phi_rad=phi, heights_m=self.heights_m, points_h=points_h, phi_goal_rad=phi_g, goal_distance_m=dist,
            mu_obstacle_h=mu_o_h, mu_obstacle=mu_o, mu_goal=mu_g, mu_mix=mu_mix, phi_out_rad=phi_out, v=v,
            movable_width_h=la_h, robot_width_h=lr_h, rotation_needed_h=need_h, rot_mu_obstacle_h=rmu_o_h,
            rot_mu_obstacle=rmu_o, rot_mu_goal=rmu_g, rot_mu_mix=rmu_mix, h=h, psi_ori_rad=psi_ori,
            omega_unlimited=omega0, turn_factor=factor, omega=omega, model=p.model,
        )

    def _choose_orientation(self, h: np.ndarray, phi_g: float, need_h: np.ndarray, la_h: np.ndarray,
                            lr_h: np.ndarray, sides: tuple[np.ndarray, np.ndarray], yaw_rad: float) -> int:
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
            ref = float(fpm.wrap(self._target_yaw - yaw_rad))
            k = int(pool[np.abs(fpm.wrap(phi[pool] - ref)).argmin()])
        else:
            k = int(pool[h[pool].argmax()])
        self._target_yaw = float(fpm.wrap(yaw_rad + phi[k]))
        return k


class PointMemory:
    """Short-term memory of what left the field of view (the project's addition to the paper; docs/method.md).

    A turning or side-stepping robot otherwise forgets an obstacle the moment it leaves the ±120° view, and can
    then drive its back or side into it. Per height, the memory holds the last scan's points plus the remembered
    points that were out of view then, each with the time it was last seen, for ``memory_s`` seconds. A point
    that comes back into view is dropped (the new scan sees it, or sees something nearer in front of it), so each
    remembered point comes from the last scan that saw it. World static, odometry exact: nothing goes stale but
    by age."""

    def __init__(self, memory_s: float, keep_radius_m: float):
        self.memory_s = memory_s
        self.keep_radius_m = keep_radius_m  # beyond this a remembered point cannot touch any PMF: forget it
        self._pts: list[np.ndarray] = []  # per height, robot frame at ``_pose`` (the previous step's)
        self._t: list[np.ndarray] = []
        self._pose: tuple[float, float, float] | None = None

    def update(self, scans: list[Scan], pose: tuple[float, float, float], t_s: float) -> tuple[np.ndarray, ...]:
        """The points to use now, robot frame, per height: the scan plus what is remembered out of view."""
        if self._pose is None:
            self._pts = [np.empty((0, 2)) for _ in scans]
            self._t = [np.empty(0) for _ in scans]
            self._pose = pose
        # the previous robot frame in the present one: p_now = R(yaw0 - yaw) p + R(-yaw)(xy0 - xy)
        x0, y0, yaw0 = self._pose
        x, y, yaw = pose
        c, s = math.cos(yaw0 - yaw), math.sin(yaw0 - yaw)
        cy, sy = math.cos(yaw), math.sin(yaw)
        tx, ty = cy * (x0 - x) + sy * (y0 - y), cy * (y0 - y) - sy * (x0 - x)
        keep2 = self.keep_radius_m ** 2
        used = []
        compiled = kernels.get() if kernels.enabled() else None
        for i, scan in enumerate(scans):
            pts = scan.points_m
            if compiled is not None:  # the same, in one compiled call (playground/_kernels_nb.py remember)
                cand, self._t[i] = compiled.remember(self._pts[i], self._t[i], pts, c, s, tx, ty, scan.range_m ** 2,
                                                     scan.fov_rad < TWO_PI, math.cos(scan.fov_rad / 2), keep2,
                                                     float(t_s), float(self.memory_s))
                if len(cand) == len(pts):
                    cand = pts
                used.append(cand)
                self._pts[i] = cand
                continue
            stored = self._pts[i]
            px, py = stored[:, 0], stored[:, 1]
            rx, ry = c * px - s * py + tx, s * px + c * py + ty
            r2 = rx * rx + ry * ry
            # out of view: beyond the range, or |bearing| > fov/2, i.e. x < |p| cos(fov/2)
            out = r2 >= scan.range_m ** 2
            if scan.fov_rad < TWO_PI:
                out |= rx < np.sqrt(r2) * math.cos(scan.fov_rad / 2)
            unseen = (out & (r2 <= keep2) & ((t_s - self._t[i]) <= self.memory_s)).nonzero()[0]
            if len(unseen):
                cand = np.empty((len(pts) + len(unseen), 2))
                cand[: len(pts)] = pts
                cand[len(pts):, 0] = rx.take(unseen)
                cand[len(pts):, 1] = ry.take(unseen)
                t = np.empty(len(cand))
                t[: len(pts)] = t_s
                t[len(pts):] = self._t[i].take(unseen)
                self._t[i] = t
            else:
                cand = pts
                self._t[i] = np.full(len(pts), t_s)
            used.append(cand)
            self._pts[i] = cand
        self._pose = pose
        return tuple(used)
