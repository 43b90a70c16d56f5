"""What the page shows of the running episode.

:class:`Snapshot` is one consistent, immutable view that the 3-D scene and the panels read. The session
builds it from an :class:`EpisodeHistory`, which it feeds under its lock with the core's step records (or, when
no step has been taken since a reset or an edit, with a preview: the core's own step run on a copy). Nothing
here recomputes a stage of the controller; nothing here imports viser.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ..angles import wrap_angle
from ..controller import ControlRecord
from ..sensors import Scan
from ..sim import Simulator, StepRecord
from ..specs import Scene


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

    def preview(self, sim: Simulator) -> None:
        """Show what the controller would do at the present pose (see :func:`preview_control`)."""
        self.scans, self.control = preview_control(sim)
        self.sensed_pose = sim.pose
        self.record = None

    def take(self, rec: StepRecord) -> None:
        """Show one step the simulator took."""
        self.record = rec
        self.scans, self.control, self.sensed_pose = rec.scans, rec.control, rec.pose
        self.trail.append(rec.next_pose[:2])
        self.yaw_t.append(rec.t_s)
        self.yaw.append(rec.pose[2])
        self.bearing.append(wrap_angle(rec.goal_bearing_rad))
        self.note_clearance(rec.clearance_m)

    def note_clearance(self, clearance_m: float) -> None:
        self.min_clearance = min(self.min_clearance, clearance_m)

    def snapshot(self, sim: Simulator, *, version: int, scene_version: int, geometry_version: int,
                 playing: bool, speed: float) -> Snapshot:
        return Snapshot(
            version=version, scene_version=scene_version, geometry_version=geometry_version,
            scene=sim.scene, sim=sim, pose=sim.pose, sensed_pose=self.sensed_pose, scans=self.scans,
            control=self.control, record=self.record, t_s=sim.t_s, status=sim.status,
            clearance_m=sim.clearance_m, min_clearance_m=self.min_clearance,
            nearest_part=sim.nearest_part, nearest_obstacle=sim.nearest_obstacle, playing=playing,
            speed=speed, trail=np.array(self.trail, dtype=float).reshape(-1, 2),
            yaw_t=tuple(self.yaw_t), yaw=tuple(self.yaw), bearing=tuple(self.bearing))
