"""The scene as plain data: frozen dataclasses in SI units (metres, radians, seconds) and :class:`SceneError`.

This is the bottom of the package: it imports nothing else of the project. The world, the robot model and
the sensors are built from these specs; the YAML loader (:mod:`playground.scene`) fills them in from a file.
The scene file's fields, their defaults and units are described in docs/scene-format.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

MODEL_MODES = ("circle", "footprint", "by_height")
EXPECTED_OUTCOMES = ("reached", "not_reached", "collided")
#: the obstacle kinds, by the key that gives each one's shape in a scene file
OBSTACLE_KINDS = ("box", "cylinder", "polygon", "mesh")


class SceneError(ValueError):
    """A scene that cannot be used; ``str()`` is one line naming file, field and expectation."""

    def __init__(self, file: str | Path | None, field_path: str, message: str, line: int | None = None):
        self.file = str(file) if file is not None else "<scene>"
        self.field_path = field_path
        self.message = message
        self.line = line
        where = f"{self.file}:{line}" if line else self.file
        super().__init__(f"{where}: {field_path or '(top level)'}: {message}")

    def __reduce__(self):  # pickles whole, e.g. from a sweep worker process to the parent
        return (type(self), (self.file, self.field_path, self.message, self.line), self.__dict__)


# ----------------------------------------------------------------------------------------------
# The data


@dataclass(frozen=True)
class Pose2:
    x_m: float
    y_m: float
    yaw_rad: float = 0.0


@dataclass(frozen=True)
class Body:
    radius_m: float = 0.3
    height_m: float = 1.2


@dataclass(frozen=True)
class Arms:
    """Two arms from shoulders at (shoulder_x, ±shoulder_y); 0° = straight ahead, + opens outward."""

    angle_rad: float = 0.0
    length_m: float = 0.35
    shoulder_x_m: float = 0.0
    shoulder_y_m: float = 0.22
    height_m: float = 0.60
    thickness_m: float = 0.06


@dataclass(frozen=True)
class Baggage:
    """A box held between the hands, centred on them; ``length`` runs left–right."""

    length_m: float | None = None  # None: the distance between the hands
    depth_m: float = 0.2
    z_min_m: float = 0.5
    z_max_m: float = 0.75


@dataclass(frozen=True)
class Circle:
    x_m: float
    y_m: float
    r_m: float
    z_min_m: float
    z_max_m: float


@dataclass(frozen=True)
class Limits:
    v_max: float = 0.5
    v_min: float = 0.0
    omega_max: float = 1.0
    omega_min: float = 0.0
    # acceleration limits of the base (docs/method.md §7.9; 0: none). accel_max bounds the change of the
    # velocity vector (v and φ together: turning the travel direction is an acceleration of an omni base)
    accel_max: float = 1.0  # m/s²
    alpha_max: float = 2.0  # rad/s², the change of ω


@dataclass(frozen=True)
class RobotSpec:
    start: Pose2
    goal: tuple[float, float]
    body: Body = Body()
    arms: Arms | None = None
    baggage: Baggage | None = None
    circles: tuple[Circle, ...] | None = None
    limits: Limits = Limits()
    #: goals reached in turn before ``goal`` (a route through a map as one episode)
    waypoints: tuple[tuple[float, float], ...] = ()

    @property
    def goals(self) -> tuple[tuple[float, float], ...]:
        """Every goal in the order the robot is to reach them: the waypoints, then ``goal``."""
        return (*self.waypoints, self.goal)


@dataclass(frozen=True)
class SensorSpec:
    name: str
    height_m: float
    range_m: float = 4.0
    fov_rad: float = math.radians(240.0)
    resolution_rad: float = math.radians(0.5)
    noise_std_m: float = 0.0


@dataclass(frozen=True)
class ControllerParams:
    model: str = "by_height"
    d_s: float = 0.2
    d_r: float = 0.2
    eta: float = 0.3
    epsilon: float = 0.5
    zeta_rad: float = math.radians(10.0)
    influence: float = 2.0
    lookahead: float = 2.0
    grid_rad: float = math.radians(1.0)
    rot_goal: str = "goal"  # rμ_g peaked at the goal direction, or at φ_out ("travel")
    turn_horizon_s: float = 0.5
    turn_clearance_m: float | None = None  # None: d_s
    tie_tolerance: float = 0.05  # near-ties of h(ψ), relative
    travel_tie_tolerance: float = 0.0  # near-ties of tμ_mix, relative (0: the exact argmax, docs/method.md §5.5)
    memory_s: float = 2.0  # keep what left the field of view this long (0: the paper's purely reactive FPM)
    memory_travel_m: float = 1.0  # and (memory_s > 0) while the robot has travelled less than this since
    memory_spacing_m: float = 0.03  # one remembered point per this much (0: every point, docs/method.md §7.5)
    # moving points are not remembered (docs/method.md §7.5): compared with the scan this long ago (0: no test)
    motion_window_s: float = 0.25
    motion_tolerance_m: float = 0.05  # a place counts as seen free when the beams reached this far past it
    motion_spread_m: float = 0.5  # points within this of two places where something came or left move too
    # travel hysteresis (docs/method.md, "Chatter"): φ_out = argmax of tμ_mix weighted by
    # 1 + travel_hold·max(0, 1 − |φ − φ_prev|/travel_hold_rad) − reverse_penalty·[|φ − φ_prev| > 90°]
    travel_hold: float = 0.15  # relative bonus at the previous travel direction (0: the plain argmax)
    travel_hold_rad: float = math.radians(45.0)  # half-width of the bonus
    reverse_penalty: float = 0.3  # relative penalty on reversing the travel direction (> 90°)
    fov_margin_rad: float = math.radians(20.0)  # tμ_o falls linearly to 0 over this margin inside each FOV edge
    # stuck → recovery: less than stuck_progress_m net motion over stuck_window_s (0: never)
    stuck_window_s: float = 4.0
    stuck_progress_m: float = 0.25
    recovery_s: float = 6.0  # how long a recovery lasts


@dataclass(frozen=True)
class SimParams:
    dt: float = 0.05
    max_time: float = 90.0
    goal_tolerance: float = 0.1
    waypoint_tolerance: float = 0.3
    seed: int = 0


@dataclass(frozen=True)
class ObstacleSpec:
    name: str
    x_m: float
    y_m: float
    yaw_rad: float = 0.0
    box: tuple[float, float, float] | None = None
    z_min_m: float = 0.0
    mesh: Path | None = None
    scale: float = 1.0
    #: a vertical cylinder: (radius, height)
    cylinder: tuple[float, float] | None = None
    #: a prism: its floor polygon (obstacle frame, counter-clockwise or not), holes, and height
    polygon: tuple[tuple[float, float], ...] | None = None
    holes: tuple[tuple[tuple[float, float], ...], ...] = ()
    height_m: float | None = None
    #: where a polygon came from when an entry ``polygons: FILE`` gave it (None: written in the scene itself)
    source: str | None = None

    @property
    def kind(self) -> str:
        """box, cylinder, polygon or mesh (exactly one is given)."""
        if self.box is not None:
            return "box"
        if self.cylinder is not None:
            return "cylinder"
        if self.polygon is not None:
            return "polygon"
        return "mesh"


MOVER_MODES = ("once", "loop", "back_and_forth")


@dataclass(frozen=True)
class MoverSpec:
    """A person (a vertical cylinder) that walks: along ``path`` (a polyline of waypoints, walked ``once``,
    in a ``loop`` or ``back_and_forth``) or, with ``region`` instead, a seeded random walk inside that box.
    It stands at its first point until ``start_delay_s`` has passed."""

    name: str
    speed_mps: float = 1.0
    radius_m: float = 0.25
    height_m: float = 1.7
    path: tuple[tuple[float, float], ...] = ()
    mode: str = "once"
    start_delay_s: float = 0.0
    region: tuple[float, float, float, float] | None = None  # x_min, y_min, x_max, y_max of a random walk
    seed: int = 0
    turn_every_s: float = 2.0  # a random walk draws a new heading this often


@dataclass(frozen=True)
class Scene:
    name: str
    robot: RobotSpec
    obstacles: tuple[ObstacleSpec, ...]
    description: str = ""
    sensors: tuple[SensorSpec, ...] = ()
    controller: ControllerParams = ControllerParams()
    sim: SimParams = SimParams()
    expect: str | None = None
    source: Path | None = field(default=None, compare=False)
    movers: tuple[MoverSpec, ...] = ()
    #: what the scene's check built from it (its World and RobotModel), for its first simulator to take over;
    #: not copied by ``dataclasses.replace``, not compared, not pickled
    _built: Any = field(default=None, init=False, compare=False, repr=False)

    def keep_built(self, built: Any) -> None:
        object.__setattr__(self, "_built", built)

    def take_built(self) -> Any:
        """What the check built (once: a second simulator of the same scene builds its own), or None."""
        built = self._built
        object.__setattr__(self, "_built", None)
        return built

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("_built", None)
        return state

    def with_params(self, **sections: Any) -> Scene:
        """A copy with some parameters replaced, e.g. ``with_params(controller={'d_s': 0.3})``."""
        changes = {}
        for name, values in sections.items():
            changes[name] = replace(getattr(self, name), **values)
        return replace(self, **changes)


DEFAULT_SENSORS = (
    SensorSpec(name="base", height_m=0.23),
    SensorSpec(name="arms", height_m=0.60),
)
