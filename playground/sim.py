"""The simulator (docs/method.md §8): sense → control → move → 3-D ground-truth check, one step at a time.

``Simulator.step()`` returns a :class:`StepRecord` holding every stage: the scans per height, the
controller's record (each PMF, L_a, L_r, the command) and the ground truth after the move. The same core
runs in the tests, in batch runs and behind the web page.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from .angles import wrap_angle
from .controller import Controller, ControlRecord
from .metrics import direction_reversals, episode_metrics  # noqa: F401 (direction_reversals: re-exported)
from .movers import Movers
from .robot import RobotModel
from .sensors import Lrf, LrfArray, Scan
from .specs import Scene
from .world import World


@dataclass(slots=True)  # read-only by convention: frozen dataclasses cost 3x as much to build, every step
class StepRecord:
    step: int
    t_s: float  # time at which the robot sensed
    pose: tuple[float, float, float]  # (x, y, yaw) when it sensed
    scans: tuple[Scan, ...]
    control: ControlRecord
    controller_s: float  # wall time of the control step
    next_pose: tuple[float, float, float]
    clearance_m: float  # 3-D ground truth at next_pose
    nearest_part: str | None
    nearest_obstacle: str | None
    status: str  # running | reached | collided | timeout
    goal_index: int = 0  # which of robot.goals the robot was heading for (waypoints first, then the goal)
    mover_xy: np.ndarray | None = None  # (M, 2) where the movers were when the robot sensed
    mover_clearance_m: float = math.inf  # 3-D clearance to the movers at next_pose (inf: no movers)
    collided_by_mover: bool = False  # a mover walked into where the robot stood (docs/method.md §9)

    @property
    def goal_bearing_rad(self) -> float:
        """World direction from the robot to the goal when it sensed."""
        return self.pose[2] + self.control.phi_goal_rad


def integrate_se2(
    pose: tuple[float, float, float], v: float, phi: float, omega: float, dt: float
) -> tuple[float, float, float]:
    """Exact motion under a constant body twist (v cos φ, v sin φ, ω) for dt (docs/method.md §8.2)."""
    x, y, yaw = pose
    vx, vy = v * math.cos(phi), v * math.sin(phi)
    th = omega * dt
    if abs(th) < 1e-9:
        dx, dy = vx * dt, vy * dt
    else:
        sa, ca = math.sin(th), 1.0 - math.cos(th)
        dx = (vx * sa - vy * ca) / omega
        dy = (vx * ca + vy * sa) / omega
    c, s = math.cos(yaw), math.sin(yaw)
    yaw2 = wrap_angle(yaw + th)
    return (x + c * dx - s * dy, y + s * dx + c * dy, yaw2)


class Simulator:
    """One episode of a scene. ``rebuild()`` after a geometry edit; parameters may change between steps."""

    def __init__(self, scene: Scene, explain: bool = False):
        self.scene = scene
        self.explain = explain  # the controller's records also say which points of every scan move (the page's)
        self.rebuild()

    def rebuild(self, scene: Scene | None = None, keep_state: bool = False) -> None:
        """(Re)build world, robot, sensors and controller from a scene (the scene-only caches: sections,
        footprints, the circle model). Restarts the episode unless ``keep_state``."""
        if scene is not None:
            self.scene = scene
        sc = self.scene
        built = sc.take_built()  # what the scene's check built, if this is its first simulator
        self.world, self.robot = built if built is not None else (World.from_scene(sc), RobotModel.from_spec(sc.robot))
        self.lrfs = [Lrf(s) for s in sc.sensors]
        self.sections = [self.world.section(s.height_m) for s in sc.sensors]
        self.lrf_array = LrfArray(self.lrfs, self.sections)
        self.movers = Movers(sc.movers, horizon_s=sc.sim.max_time + 1.0)
        self.controller = Controller(
            sc.controller,
            self.robot,
            [s.height_m for s in sc.sensors],
            sc.robot.limits,
            dt_s=sc.sim.dt,
            explain=self.explain,
        )
        if keep_state:
            self._update_ground_truth()
        else:
            self.reset()

    def set_scene(self, scene: Scene) -> None:
        """Apply an edited scene to the running episode. Geometry changes (obstacles, robot, sensors, model
        mode, grid) rebuild the caches; parameter-only changes (controller gains, limits, sim, movers) just apply.
        The robot keeps its pose and time either way; ``reset()`` restarts the episode."""
        old = self.scene
        same_geometry = (
            scene.obstacles == old.obstacles
            and scene.sensors == old.sensors
            and replace(scene.robot, limits=old.robot.limits) == old.robot
            and scene.controller.model == old.controller.model
            and scene.controller.grid_rad == old.controller.grid_rad
        )
        if not same_geometry:
            self.rebuild(scene, keep_state=True)
            return
        self.scene = scene
        self.controller.p = scene.controller
        self.controller.limits = scene.robot.limits
        if scene.movers != old.movers or scene.sim.max_time != old.sim.max_time:
            self.movers = Movers(scene.movers, horizon_s=scene.sim.max_time + 1.0)

    def _update_ground_truth(self) -> None:
        self.clearance_m, self.nearest_part, self.nearest_obstacle = self.world.clearance(self.robot, self.pose)
        if self.clearance_m <= 0 and self.status == "running":
            self.status = "collided"

    def reset(self) -> None:
        sc = self.scene
        st = sc.robot.start
        self.pose = (st.x_m, st.y_m, st.yaw_rad)
        self.t_s = 0.0
        self.steps = 0
        self.rng = np.random.default_rng(sc.sim.seed)
        self.controller.reset()
        self.status = "running"
        self.goal_index = 0  # into scene.robot.goals: the waypoints, then the goal
        self._update_ground_truth()

    @property
    def goal(self) -> tuple[float, float]:
        """The goal the robot heads for now: the next waypoint, or at last ``robot.goal``."""
        return self.scene.robot.goals[self.goal_index]

    @property
    def done(self) -> bool:
        return self.status != "running"

    def goal_in_robot_frame(self, pose: tuple[float, float, float]) -> tuple[float, float]:
        gx, gy = self.goal
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = gx - x, gy - y
        return (c * dx + s * dy, -s * dx + c * dy)

    def movers_at(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The movers at a time: (centres, radii, heights), or None in a scene without movers."""
        if not len(self.movers):
            return None
        return self.movers.positions(t_s), self.movers.radius_m, self.movers.height_m

    def sense(self) -> tuple[Scan, ...]:
        return self.lrf_array.scan(self.pose, self.rng, self.movers_at(self.t_s))

    def step(self) -> StepRecord:
        if self.done:
            raise RuntimeError(f"the episode has ended ({self.status}); call reset()")
        sc = self.scene
        pose = self.pose
        movers_now = self.movers_at(self.t_s)  # where the movers are as the robot senses
        scans = self.lrf_array.scan(pose, self.rng, movers_now)
        t0 = time.perf_counter()
        rec = self.controller.step(scans, self.goal_in_robot_frame(pose), pose, self.t_s)
        ctrl_s = time.perf_counter() - t0
        new_pose = integrate_se2(pose, rec.v_cmd, rec.phi_cmd_rad, rec.omega, sc.sim.dt)
        self.pose = new_pose
        self.steps += 1
        self.t_s = self.steps * sc.sim.dt
        self.clearance_m, self.nearest_part, self.nearest_obstacle = self.world.clearance(self.robot, new_pose)
        mover_xy, mover_clear, by_mover = None, math.inf, False
        if len(self.movers):
            mover_xy = movers_now[0]
            moved_to = self.movers.positions(self.t_s)
            mover_clear, part, name = self.movers.clearance(self.robot, new_pose, moved_to)
            if mover_clear < self.clearance_m:
                self.clearance_m, self.nearest_part, self.nearest_obstacle = mover_clear, part, name
            # the mover's fault: it walked into where the robot stood before this move
            by_mover = mover_clear <= 0.0 and self.movers.clearance(self.robot, pose, moved_to)[0] <= 0.0
        heading_for = self.goal_index
        gx, gy = self.goal
        last = self.goal_index == len(sc.robot.waypoints)
        to_goal = math.hypot(gx - new_pose[0], gy - new_pose[1])
        if self.clearance_m <= 0.0:
            self.status = "collided"
        elif last and to_goal <= sc.sim.goal_tolerance:
            self.status = "reached"
        elif self.t_s >= sc.sim.max_time - 1e-9:
            self.status = "timeout"
        if not last and to_goal <= sc.sim.waypoint_tolerance:
            self.goal_index += 1  # a waypoint passed: head for the next goal from the next step on
        return StepRecord(
            self.steps - 1,
            (self.steps - 1) * sc.sim.dt,
            pose,
            scans,
            rec,
            ctrl_s,
            new_pose,
            self.clearance_m,
            self.nearest_part,
            self.nearest_obstacle,
            self.status,
            heading_for,
            mover_xy,
            mover_clear,
            by_mover,
        )

    def run(self, keep_records: bool = False) -> Episode:
        """Run the episode to its end; the metrics are computed from the step records."""
        ep = Episode(self.scene)
        ep.add_start(self.pose, self.clearance_m, self.status)
        t0 = time.perf_counter()
        while not self.done:
            ep.add(self.step(), keep_records)
        ep.wall_time_s = time.perf_counter() - t0
        return ep


@dataclass
class Episode:
    """A trajectory and its metrics (docs/method.md §10), built from step records."""

    scene: Scene
    rows: list[tuple] = field(default_factory=list)  # t, x, y, yaw, v, phi_out, omega, min_clearance
    controller_s: list[float] = field(default_factory=list)
    goal_bearing_err: list[float] = field(default_factory=list)
    turn_limited_steps: int = 0
    stuck_steps: int = 0
    recoveries: int = 0
    records: list[StepRecord] = field(default_factory=list)
    status: str = "running"
    collided_with: str | None = None
    collided_part: str | None = None
    wall_time_s: float = 0.0
    _clearances: list[float] = field(default_factory=list)
    min_mover_clearance_m: float = math.inf
    collided_by_mover: bool = False
    phi_out: list[float] = field(default_factory=list)  # the FPM's φ_out per step (before the acceleration limit)

    CSV_HEADER = ("t", "x", "y", "yaw", "v", "phi_out", "omega", "min_clearance", "turn_limited")

    def add_start(self, pose, clearance: float, status: str) -> None:
        self._start = (pose, clearance)
        self._clearances.append(clearance)
        self.status = status

    def add(self, r: StepRecord, keep: bool = False) -> None:
        c = r.control
        self.rows.append((r.t_s, *r.pose, c.v_cmd, c.phi_cmd_rad, c.omega, self._clearances[-1], int(c.turn_limited)))
        self.phi_out.append(c.phi_out_rad)
        self._clearances.append(r.clearance_m)
        self.controller_s.append(r.controller_s)
        self.goal_bearing_err.append(abs(float(wrap_angle(c.phi_goal_rad))))
        self.turn_limited_steps += int(c.turn_limited)
        self.stuck_steps += int(c.stuck)
        self.recoveries += int(c.recovery_started)
        self.status = r.status
        self._final = (r.t_s + self.scene.sim.dt, r.next_pose)
        self.min_mover_clearance_m = min(self.min_mover_clearance_m, r.mover_clearance_m)
        if r.status == "collided":
            self.collided_with, self.collided_part = r.nearest_obstacle, r.nearest_part
            self.collided_by_mover = r.collided_by_mover
        if keep:
            self.records.append(r)

    # ---- trajectory
    @property
    def trajectory(self) -> np.ndarray:
        """(N+1, 4): t, x, y, yaw including the final pose."""
        pts = [(row[0], row[1], row[2], row[3]) for row in self.rows]
        if self.rows:
            t, pose = self._final
            pts.append((t, *pose))
        else:
            pose, _ = self._start
            pts.append((0.0, *pose))
        return np.array(pts)

    def csv_rows(self) -> list[tuple]:
        rows = list(self.rows)
        if self.rows:
            t, pose = self._final
            rows.append((t, *pose, 0.0, 0.0, 0.0, self._clearances[-1], 0))
        return rows

    # ---- metrics (docs/method.md §10; the table and the computation: playground/metrics.py)
    def metrics(self) -> dict:
        """Every metric of :data:`playground.metrics.METRICS`, in its order."""
        return episode_metrics(
            scene_name=self.scene.name,
            status=self.status,
            collided_with=self.collided_with,
            trajectory=self.trajectory,
            clearances=self._clearances,
            controller_s=self.controller_s,
            goal_bearing_err_rad=self.goal_bearing_err,
            turn_limited_steps=self.turn_limited_steps,
            steps=len(self.rows),
            d_s=self.scene.controller.d_s,
            wall_time_s=self.wall_time_s,
            dt=self.scene.sim.dt,
            stuck_steps=self.stuck_steps,
            recoveries=self.recoveries,
            phi_out_rad=self.phi_out,
            yaw_rad=[row[3] for row in self.rows],
            min_mover_clearance_m=self.min_mover_clearance_m,
            collided_by_mover=self.collided_by_mover,
        )


def run_scene(scene: Scene, keep_records: bool = False) -> Episode:
    return Simulator(scene).run(keep_records)
