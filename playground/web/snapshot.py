"""What the page shows of the running episode.

:class:`Snapshot` is one consistent, immutable view that the 3-D scene and the panels read. The session
builds it from an :class:`EpisodeHistory`, which it feeds under its lock with the core's step records (or, when
no step has been taken since a reset or an edit, with a preview: the core's own step run on a copy). Nothing
here recomputes a stage of the controller; nothing here imports viser.

The history keeps the episode's compact per-step arrays (poses, clearances, statuses, the yaw history, the
metrics' inputs) and a :class:`~playground.web.timeline.Timeline` of checkpoints: a snapshot of any earlier
step k (:meth:`EpisodeHistory.snapshot` with ``at=k``) shows what the core Simulator gives when it runs again
from the checkpoint before k, the records of a fresh run, step for step.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ..angles import wrap_angle
from ..controller import ControlRecord
from ..metrics import episode_metrics
from ..sensors import Scan
from ..sim import Simulator, StepRecord
from ..specs import Scene
from .timeline import Timeline


def preview_control(sim: Simulator) -> tuple[tuple[Scan, ...], ControlRecord]:
    """What the controller would do at the present pose, without advancing the episode: the core's own
    ``Simulator.step`` run on a throw-away copy (its own controller memory and RNG), so nothing here
    re-implements a stage of the controller and the real episode is untouched."""
    pv = copy.copy(sim)
    pv.controller = copy.deepcopy(sim.controller)
    pv.rng = copy.deepcopy(sim.rng)
    pv.status = "running"
    rec = pv.step()
    return rec.scans, rec.control


@dataclass(frozen=True)
class Snapshot:
    """One consistent view of the session, taken under its lock and handed to the UI."""

    version: int
    scene_version: int  # bumps when another scene is loaded
    geometry_version: int  # bumps when obstacles or the robot change (3-D scene rebuilt)
    scene: Scene
    sim: Simulator  # read only by the UI for static geometry (world, robot, circles) on a geometry change
    pose: tuple[float, float, float]  # the robot now
    sensed_pose: tuple[float, float, float]  # where the scans and the control record were taken
    scans: tuple[Scan, ...]
    control: ControlRecord
    record: StepRecord | None  # None: a preview (no step since reset or the last edit)
    t_s: float
    status: str
    clearance_m: float
    min_clearance_m: float
    nearest_part: str | None
    nearest_obstacle: str | None
    playing: bool
    speed: float
    trail: np.ndarray  # (N, 2)
    yaw_t: tuple[float, ...]
    yaw: tuple[float, ...]
    bearing: tuple[float, ...]
    step: int = 0  # the step on show: the robot after ``step`` steps, the record of the step that led there
    steps: int = 0  # the steps taken so far (the timeline's live end)
    metrics: dict | None = None  # the episode's metrics up to the step on show (playground.metrics)
    runs: tuple[RunView, ...] = ()  # Compare models: every run (this one first), at the same step
    #: (M, 2) where the scene's movers are at the time on show (``step`` x dt: the robot's time; Compare models:
    #: every run's), from the core's closed form (``Simulator.movers.positions``); None: a scene without movers
    mover_xy: np.ndarray | None = None

    @property
    def live(self) -> bool:
        return self.step >= self.steps


@dataclass(frozen=True)
class RunView:
    """One run of Compare models at the step on show."""

    model: str
    pose: tuple[float, float, float]
    trail: np.ndarray  # (N, 2)
    yaw_t: tuple[float, ...]
    yaw: tuple[float, ...]
    status: str
    metrics: dict
    step: int


def movers_at_step(sim: Simulator, step: int) -> np.ndarray | None:
    """Where the movers are after ``step`` steps (at step x dt; a mover's position is a function of time
    alone, so this is what any run of the scene has there); None in a scene without movers."""
    if not len(sim.movers):
        return None
    return sim.movers.positions(step * sim.scene.sim.dt)


class EpisodeHistory:
    """The episode as the page shows it: the scans and control record on show (the last step's, or a
    preview's), the trail, the yaw and goal-bearing history (paper Fig. 7) and the least clearance so far.
    Not thread-safe: the session calls it with its lock held."""

    def __init__(self, sim: Simulator):
        self.restart(sim)

    def restart(self, sim: Simulator) -> None:
        """Forget the history: the episode (re)starts at the simulator's present pose."""
        self.record: StepRecord | None = None
        self.trail: list[tuple[float, float]] = [sim.pose[:2]]
        self.yaw_t: list[float] = []
        self.yaw: list[float] = []
        self.bearing: list[float] = []
        self.min_clearance = sim.clearance_m
        # per state (n + 1: the start, then after every step) and per step (n) compact arrays
        self.poses: list[tuple[float, float, float]] = [sim.pose]
        self.clearances: list[float] = [sim.clearance_m]
        self.statuses: list[str] = [sim.status]
        self.nearest: list[str | None] = [sim.nearest_obstacle]
        self.controller_s: list[float] = []
        self.bearing_err: list[float] = []
        self.turn_limited: list[bool] = []
        self.rows: list[tuple] = []  # as playground.sim.Episode.rows: t, x, y, yaw, v, phi_out, omega, ...
        self.timeline = Timeline(sim)

    @property
    def steps(self) -> int:
        return len(self.rows)

    def preview(self, sim: Simulator) -> None:
        """Show what the controller would do at the present pose (see :func:`preview_control`)."""
        self.scans, self.control = preview_control(sim)
        self.sensed_pose = sim.pose
        self.record = None

    def take(self, rec: StepRecord, sim: Simulator | None = None) -> None:
        """Show one step the simulator took (``sim``: the simulator after it, for the timeline)."""
        self.record = rec
        self.scans, self.control, self.sensed_pose = rec.scans, rec.control, rec.pose
        self.trail.append(rec.next_pose[:2])
        self.yaw_t.append(rec.t_s)
        self.yaw.append(rec.pose[2])
        self.bearing.append(wrap_angle(rec.goal_bearing_rad))
        c = rec.control
        self.rows.append((rec.t_s, *rec.pose, c.v, c.phi_out_rad, c.omega, self.clearances[-1], int(c.turn_limited)))
        self.poses.append(rec.next_pose)
        self.clearances.append(rec.clearance_m)
        self.statuses.append(rec.status)
        self.nearest.append(rec.nearest_obstacle)
        self.controller_s.append(rec.controller_s)
        self.bearing_err.append(abs(float(wrap_angle(c.phi_goal_rad))))
        self.turn_limited.append(bool(c.turn_limited))
        self.note_clearance(rec.clearance_m)
        if sim is not None:
            self.timeline.stepped(sim)

    def note_clearance(self, clearance_m: float) -> None:
        self.min_clearance = min(self.min_clearance, clearance_m)

    def edited(self, sim: Simulator) -> None:
        """An edit applied to the running episode: its steps from now on run on the edited scene."""
        self.note_clearance(sim.clearance_m)
        self.clearances[-1] = min(self.clearances[-1], sim.clearance_m)
        self.timeline.edited(sim)

    def truncate(self, k: int) -> None:
        """Forget every step after the k-th (Run from here)."""
        k = max(0, min(k, self.steps))
        for name in ("yaw_t", "yaw", "bearing", "controller_s", "bearing_err", "turn_limited", "rows"):
            del getattr(self, name)[k:]
        for name in ("poses", "clearances", "statuses", "nearest"):
            del getattr(self, name)[k + 1 :]
        self.trail = [p[:2] for p in self.poses]
        self.min_clearance = min(self.clearances)
        self.timeline.truncate(k)

    def state_at(self, k: int) -> tuple[Simulator, StepRecord | None]:
        """The simulator after k steps (the core run again from the checkpoint before k) and the record of
        the step that led there (None at k = 0)."""
        return self.timeline.replay(max(0, min(k, self.steps)))

    def metrics(self, scene: Scene, k: int | None = None) -> dict:
        """Every metric of :data:`playground.metrics.METRICS` for the episode up to k steps (all: None), from
        the arrays of the step records (the same inputs as :meth:`playground.sim.Episode.metrics`)."""
        k = self.steps if k is None else max(0, min(k, self.steps))
        dt = scene.sim.dt
        traj = np.array([(i * dt, *p) for i, p in enumerate(self.poses[: k + 1])], dtype=float).reshape(-1, 4)
        status = self.statuses[k]
        return episode_metrics(
            scene_name=scene.name,
            status=status,
            collided_with=self.nearest[k] if status == "collided" else None,
            trajectory=traj,
            clearances=self.clearances[: k + 1],
            controller_s=self.controller_s[:k],
            goal_bearing_err_rad=self.bearing_err[:k],
            turn_limited_steps=int(sum(self.turn_limited[:k])),
            steps=k,
            d_s=scene.controller.d_s,
            wall_time_s=float(sum(self.controller_s[:k])),
        )

    def csv_rows(self, dt: float) -> list[tuple]:
        """The trajectory as :data:`playground.sim.Episode.CSV_HEADER` rows, the final pose last."""
        rows = list(self.rows)
        if rows:
            t = self.steps * dt
            rows.append((t, *self.poses[-1], 0.0, 0.0, 0.0, self.clearances[-1], 0))
        return rows

    def run_view(self, model: str, scene: Scene, k: int) -> RunView:
        k = max(0, min(k, self.steps))
        return RunView(
            model=model,
            pose=self.poses[k],
            trail=np.array(self.trail[: k + 1], dtype=float),
            yaw_t=tuple(self.yaw_t),
            yaw=tuple(self.yaw),
            status=self.statuses[k],
            metrics=self.metrics(scene, k),
            step=k,
        )

    def snapshot(
        self,
        sim: Simulator,
        *,
        version: int,
        scene_version: int,
        geometry_version: int,
        playing: bool,
        speed: float,
        at: int | None = None,
        steps: int | None = None,
        runs: tuple[RunView, ...] = (),
    ) -> Snapshot:
        """The live state (``at`` None, or at the live end), or the episode after ``at`` steps, as the core
        gives it when run again from the timeline's checkpoint before it. ``steps``: the timeline's length
        (Compare models: the longest run's)."""
        n = self.steps
        total = n if steps is None else steps
        if at is not None and at < n:
            k = max(0, at)
            past, rec = self.state_at(k)
            if rec is None:
                scans, control = preview_control(past)
                sensed = past.pose
            else:
                scans, control, sensed = rec.scans, rec.control, rec.pose
            return Snapshot(
                version=version,
                scene_version=scene_version,
                geometry_version=geometry_version,
                scene=sim.scene,
                sim=sim,
                pose=past.pose,
                sensed_pose=sensed,
                scans=scans,
                control=control,
                record=rec,
                t_s=past.t_s,
                status=past.status,
                clearance_m=past.clearance_m,
                min_clearance_m=float(min(self.clearances[: k + 1])),
                nearest_part=past.nearest_part,
                nearest_obstacle=past.nearest_obstacle,
                playing=playing,
                speed=speed,
                trail=np.array(self.trail[: k + 1], dtype=float).reshape(-1, 2),
                yaw_t=tuple(self.yaw_t),
                yaw=tuple(self.yaw),
                bearing=tuple(self.bearing),
                step=k,
                steps=total,
                metrics=self.metrics(sim.scene, k),
                runs=runs,
                mover_xy=movers_at_step(sim, k),
            )
        shown = total if at is None else min(at, total)
        return Snapshot(
            version=version,
            scene_version=scene_version,
            geometry_version=geometry_version,
            scene=sim.scene,
            sim=sim,
            pose=sim.pose,
            sensed_pose=self.sensed_pose,
            scans=self.scans,
            control=self.control,
            record=self.record,
            t_s=sim.t_s,
            status=sim.status,
            clearance_m=sim.clearance_m,
            min_clearance_m=self.min_clearance,
            nearest_part=sim.nearest_part,
            nearest_obstacle=sim.nearest_obstacle,
            playing=playing,
            speed=speed,
            trail=np.array(self.trail, dtype=float).reshape(-1, 2),
            yaw_t=tuple(self.yaw_t),
            yaw=tuple(self.yaw),
            bearing=tuple(self.bearing),
            step=shown,
            steps=total,
            metrics=self.metrics(sim.scene),
            runs=runs,
            mover_xy=movers_at_step(sim, shown),
        )
