"""Scene files (SPEC §10): load, validate, override and describe an experiment.

A scene is plain data. Loading never half-succeeds: either a :class:`Scene` comes back or a
:class:`SceneError` that names the file, the field path and what was expected.
Unknown fields are errors, so a typo never passes silently.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError

PROJECT_ROOT = Path(__file__).resolve().parent.parent
ASSETS_DIR = PROJECT_ROOT / "assets"
SCENES_DIR = PROJECT_ROOT / "scenes"
MODEL_MODES = ("circle", "footprint", "by_height")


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


@dataclass(frozen=True)
class RobotSpec:
    start: Pose2
    goal: tuple[float, float]
    body: Body = Body()
    arms: Arms | None = None
    baggage: Baggage | None = None
    circles: tuple[Circle, ...] | None = None
    limits: Limits = Limits()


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
    travel_tie_tolerance: float = 0.0  # near-ties of tμ_mix, relative (0: SPEC's exact argmax)
    memory_s: float = 2.0  # keep what left the field of view this long (0: the paper's purely reactive FPM)


@dataclass(frozen=True)
class SimParams:
    dt: float = 0.05
    max_time: float = 90.0
    goal_tolerance: float = 0.1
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

    def with_params(self, **sections: Any) -> "Scene":
        """A copy with some parameters replaced, e.g. ``with_params(controller={'d_s': 0.3})``."""
        changes = {}
        for name, values in sections.items():
            changes[name] = replace(getattr(self, name), **values)
        return replace(self, **changes)


DEFAULT_SENSORS = (
    SensorSpec(name="base", height_m=0.23),
    SensorSpec(name="arms", height_m=0.60),
)


# ----------------------------------------------------------------------------------------------
# Validation helpers


class _Ctx:
    def __init__(self, file: str | Path | None):
        self.file = file

    def fail(self, path: str, message: str, node: Any = None, key: Any = None) -> None:
        raise SceneError(self.file, path, message, _line_of(node, key))


def _line_of(node: Any, key: Any) -> int | None:
    try:
        if key is not None and hasattr(node, "lc"):
            if isinstance(key, int):
                return node.lc.item(key)[0] + 1
            return node.lc.key(key)[0] + 1
        if hasattr(node, "lc"):
            return node.lc.line + 1
    except Exception:  # noqa: BLE001 - line numbers are a courtesy, never a failure
        return None
    return None


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


Check = Callable[[Any], str | None]


@dataclass(frozen=True)
class F:
    """One field of a section: its kind, default (``REQUIRED`` if none) and an extra check."""

    kind: str  # number | int | str | bool
    default: Any = None
    check: Check | None = None
    required: bool = False


def positive(v: float) -> str | None:
    return None if v > 0 else f"expected a positive number, got {v:g}"


def non_negative(v: float) -> str | None:
    return None if v >= 0 else f"expected a number >= 0, got {v:g}"


def one_of(*choices: str) -> Check:
    def check(v: str) -> str | None:
        return None if v in choices else f"expected one of {', '.join(choices)}, got {v!r}"

    return check


def in_range(lo: float, hi: float) -> Check:
    def check(v: float) -> str | None:
        return None if lo <= v <= hi else f"expected a number in [{lo:g}, {hi:g}], got {v:g}"

    return check


def _value(kind: str, v: Any, path: str, ctx: _Ctx, node: Any, key: Any) -> Any:
    if kind == "number":
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            ctx.fail(path, f"expected a number, got {_show(v)}", node, key)
        if not math.isfinite(float(v)):
            ctx.fail(path, f"expected a finite number, got {v}", node, key)
        return float(v)
    if kind == "int":
        if isinstance(v, bool) or not isinstance(v, int):
            ctx.fail(path, f"expected a whole number, got {_show(v)}", node, key)
        return int(v)
    if kind == "str":
        if not isinstance(v, str) or not v.strip():
            ctx.fail(path, f"expected a non-empty text, got {_show(v)}", node, key)
        return str(v)
    if kind == "bool":
        if not isinstance(v, bool):
            ctx.fail(path, f"expected true or false, got {_show(v)}", node, key)
        return v
    raise AssertionError(kind)


def _show(v: Any) -> str:
    """A value as the user wrote it: ``str 'abc'``, ``int 5``, ``a list`` (never ruamel's own type names)."""
    if v is None:
        return "nothing (null)"
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, bool):
        return f"bool {'true' if v else 'false'}"
    if isinstance(v, str):
        return f"str {str(v)!r}"
    if isinstance(v, int):
        return f"int {int(v)}"
    if isinstance(v, float):
        return f"float {float(v)!r}"
    return f"{type(v).__name__} {v!r}"


def _section(raw: Any, path: str, spec: dict[str, F], ctx: _Ctx, parent: Any = None, key: Any = None) -> dict:
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        ctx.fail(path, f"expected a mapping, got {_show(raw)}", parent, key)
    out: dict[str, Any] = {}
    for k in raw:
        if k not in spec:
            known = ", ".join(spec)
            ctx.fail(_join(path, str(k)), f"unknown field, expected one of: {known}", raw, k)
    for name, f in spec.items():
        p = _join(path, name)
        if name not in raw or raw[name] is None:
            if f.required:
                ctx.fail(p, f"required field is missing (expected {_kind_text(f.kind)})", raw)
            out[name] = f.default
            continue
        v = _value(f.kind, raw[name], p, ctx, raw, name)
        if f.check is not None:
            msg = f.check(v)
            if msg:
                ctx.fail(p, msg, raw, name)
        out[name] = v
    return out


def _kind_text(kind: str) -> str:
    return {"number": "a number", "int": "a whole number", "str": "a text", "bool": "true or false"}[kind]


def _number_list(raw: Any, path: str, n: int, ctx: _Ctx, parent: Any, key: Any, check: Check | None) -> tuple:
    if not isinstance(raw, list) or len(raw) != n:
        got = f"a list of {len(raw)}" if isinstance(raw, list) else _show(raw)
        ctx.fail(path, f"expected a list of {n} numbers, got {got}", parent, key)
    vals = []
    for i, v in enumerate(raw):
        x = _value("number", v, _join(path, i), ctx, raw, i)
        if check is not None and (msg := check(x)):
            ctx.fail(_join(path, i), msg, raw, i)
        vals.append(x)
    return tuple(vals)


# ----------------------------------------------------------------------------------------------
# Sections

_POSE = {"x": F("number", required=True), "y": F("number", required=True), "yaw_deg": F("number", 0.0)}
_GOAL = {"x": F("number", required=True), "y": F("number", required=True)}
_BODY = {"radius": F("number", 0.3, positive), "height": F("number", 1.2, positive)}
_ARMS = {
    "angle_deg": F("number", 0.0, in_range(-90.0, 90.0)),
    "length": F("number", 0.35, positive),
    "shoulder_x": F("number", 0.0),
    "shoulder_y": F("number", 0.22, non_negative),
    "height": F("number", 0.60, positive),
    "thickness": F("number", 0.06, positive),
}
_BAGGAGE = {
    "length": F("number", None, positive),
    "depth": F("number", 0.2, positive),
    "z_min": F("number", 0.5, non_negative),
    "z_max": F("number", 0.75, positive),
}
_CIRCLE = {
    "x": F("number", required=True),
    "y": F("number", required=True),
    "r": F("number", required=True, check=positive),
    "z_min": F("number", 0.0, non_negative),
    "z_max": F("number", required=True, check=positive),
}
_LIMITS = {
    "v_max": F("number", 0.5, positive),
    "v_min": F("number", 0.0, non_negative),
    "omega_max": F("number", 1.0, positive),
    "omega_min": F("number", 0.0, non_negative),
}
_ROBOT_ORDER = ("start", "goal", "body", "arms", "baggage", "circles", "limits")
_ROBOT = set(_ROBOT_ORDER)
_SENSOR = {
    "name": F("str", required=True),
    "height": F("number", required=True, check=positive),
    "range": F("number", 4.0, positive),
    "fov_deg": F("number", 240.0, in_range(1.0, 360.0)),
    "resolution_deg": F("number", 0.5, in_range(0.01, 45.0)),
    "noise_std": F("number", 0.0, non_negative),
}
_CONTROLLER = {
    "model": F("str", "by_height", one_of(*MODEL_MODES)),
    "d_s": F("number", 0.2, non_negative),
    "d_r": F("number", 0.2, non_negative),
    "eta": F("number", 0.3, lambda v: None if 0 <= v < 1 else f"expected 0 <= eta < 1 (eq. 2), got {v:g}"),
    "epsilon": F("number", 0.5, positive),
    "zeta_deg": F("number", 10.0, in_range(0.0, 90.0)),
    "influence": F("number", 2.0, positive),
    "lookahead": F("number", 2.0, positive),
    "grid_deg": F("number", 1.0, lambda v: None if v > 0 and abs(360.0 / v - round(360.0 / v)) < 1e-9 and v <= 10
                  else f"expected a step in degrees that divides 360 (at most 10), got {v:g}"),
    "rot_goal": F("str", "goal", one_of("goal", "travel")),
    "turn_horizon": F("number", 0.5, non_negative),
    "turn_clearance": F("number", None, non_negative),
    "tie_tolerance": F("number", 0.05, in_range(0.0, 1.0)),
    "travel_tie_tolerance": F("number", 0.0, in_range(0.0, 1.0)),
    "memory": F("number", 2.0, in_range(0.0, 60.0)),
}
_SIM = {
    "dt": F("number", 0.05, in_range(1e-4, 1.0)),
    "max_time": F("number", 90.0, positive),
    "goal_tolerance": F("number", 0.1, positive),
    "seed": F("int", 0, non_negative),
}
_OBSTACLE = {
    "name": F("str", required=True),
    "x": F("number", required=True),
    "y": F("number", required=True),
    "yaw_deg": F("number", 0.0),
    "z_min": F("number", 0.0, non_negative),
    "mesh": F("str", None),
    "scale": F("number", 1.0, positive),
}
_TOP_ORDER = ("name", "description", "expect", "robot", "sensors", "controller", "sim", "obstacles")
_TOP = set(_TOP_ORDER)


def _robot(raw: Any, ctx: _Ctx, root: Any) -> RobotSpec:
    path = "robot"
    if not isinstance(raw, dict):
        ctx.fail(path, f"expected a mapping with start and goal, got {_show(raw)}", root, "robot")
    for k in raw:
        if k not in _ROBOT:
            ctx.fail(_join(path, str(k)), f"unknown field, expected one of: {', '.join(_ROBOT_ORDER)}", raw, k)
    for k in ("start", "goal"):
        if k not in raw:
            ctx.fail(_join(path, k), "required field is missing (expected {x: ..., y: ...})", raw)
    s = _section(raw["start"], "robot.start", _POSE, ctx, raw, "start")
    g = _section(raw["goal"], "robot.goal", _GOAL, ctx, raw, "goal")
    b = _section(raw.get("body"), "robot.body", _BODY, ctx, raw, "body")
    body = Body(radius_m=b["radius"], height_m=b["height"])
    arms = None
    if raw.get("arms") is not None:
        a = _section(raw["arms"], "robot.arms", _ARMS, ctx, raw, "arms")
        arms = Arms(math.radians(a["angle_deg"]), a["length"], a["shoulder_x"], a["shoulder_y"], a["height"],
                    a["thickness"])
        if arms.height_m + arms.thickness_m / 2 > body.height_m:
            ctx.fail("robot.arms.height", f"expected arms within the body's height ({body.height_m:g} m), but "
                     f"arms at {arms.height_m:g} m stick out above it", raw["arms"], "height")
        if arms.height_m - arms.thickness_m / 2 < 0:
            ctx.fail("robot.arms.height", f"expected height >= thickness/2 ({arms.thickness_m / 2:g}), got "
                     f"{arms.height_m:g} (the arms would reach below the floor)", raw["arms"], "height")
        hand_y = arms.shoulder_y_m + arms.length_m * math.sin(arms.angle_rad)
        if hand_y < 0:
            lo = -math.degrees(math.asin(min(1.0, arms.shoulder_y_m / arms.length_m)))
            ctx.fail("robot.arms.angle_deg", f"expected angle_deg >= {lo:.1f} (the hands would cross: each hand "
                     f"{-hand_y:.3f} m beyond the middle), got {a['angle_deg']:g}", raw["arms"], "angle_deg")
    baggage = None
    if raw.get("baggage") is not None:
        if arms is None:
            ctx.fail("robot.baggage", "needs robot.arms (the baggage is held between the hands)", raw, "baggage")
        c = _section(raw["baggage"], "robot.baggage", _BAGGAGE, ctx, raw, "baggage")
        if c["z_max"] <= c["z_min"]:
            ctx.fail("robot.baggage.z_max", f"expected z_max > z_min ({c['z_min']:g}), got {c['z_max']:g}",
                     raw["baggage"], "z_max")
        baggage = Baggage(c["length"], c["depth"], c["z_min"], c["z_max"])
        if baggage.length_m is None and arms.shoulder_y_m + arms.length_m * math.sin(arms.angle_rad) <= 0:
            ctx.fail("robot.baggage.length", "expected a length: the hands meet, so the distance between them "
                     "is 0", raw["baggage"])
    circles = None
    if raw.get("circles") is not None:
        lst = raw["circles"]
        if not isinstance(lst, list) or not lst:
            ctx.fail("robot.circles", f"expected a non-empty list of circles, got {_show(lst)}", raw, "circles")
        out = []
        for i, item in enumerate(lst):
            p = f"robot.circles[{i}]"
            c = _section(item, p, _CIRCLE, ctx, lst, i)
            if c["z_max"] <= c["z_min"]:
                ctx.fail(p + ".z_max", f"expected z_max > z_min ({c['z_min']:g}), got {c['z_max']:g}", item, "z_max")
            out.append(Circle(c["x"], c["y"], c["r"], c["z_min"], c["z_max"]))
        circles = tuple(out)
    lim = _section(raw.get("limits"), "robot.limits", _LIMITS, ctx, raw, "limits")
    if lim["v_min"] > lim["v_max"]:
        ctx.fail("robot.limits.v_min", f"expected v_min <= v_max ({lim['v_max']:g}), got {lim['v_min']:g}",
                 raw.get("limits"), "v_min")
    if lim["omega_min"] > lim["omega_max"]:
        ctx.fail("robot.limits.omega_min",
                 f"expected omega_min <= omega_max ({lim['omega_max']:g}), got {lim['omega_min']:g}",
                 raw.get("limits"), "omega_min")
    return RobotSpec(
        start=Pose2(s["x"], s["y"], math.radians(s["yaw_deg"])),
        goal=(g["x"], g["y"]),
        body=body,
        arms=arms,
        baggage=baggage,
        circles=circles,
        limits=Limits(**lim),
    )


def _obstacles(raw: Any, ctx: _Ctx, root: Any, base_dir: Path | None) -> tuple[ObstacleSpec, ...]:
    if not isinstance(raw, list):
        ctx.fail("obstacles", f"expected a list of obstacles, got {_show(raw)}", root, "obstacles")
    out: list[ObstacleSpec] = []
    names: set[str] = set()
    for i, item in enumerate(raw):
        p = f"obstacles[{i}]"
        if not isinstance(item, dict):
            ctx.fail(p, f"expected a mapping, got {_show(item)}", raw, i)
        for k in item:
            if k != "box" and k not in _OBSTACLE:
                ctx.fail(_join(p, str(k)), "unknown field, expected one of: name, box, mesh, x, y, yaw_deg, z_min, "
                         "scale", item, k)
        has_box, has_mesh = item.get("box") is not None, item.get("mesh") is not None
        if has_box == has_mesh:
            ctx.fail(p, "expected exactly one of box: [sx, sy, sz] or mesh: FILE", raw, i)
        fields = dict(_OBSTACLE)
        plain = {k: v for k, v in item.items() if k != "box"}
        o = _section(plain, p, fields, ctx, raw, i)
        if has_box and item.get("scale") is not None:
            ctx.fail(p + ".scale", "expected scale only with mesh: FILE (a box gives its size in box: [sx, sy, sz])",
                     item, "scale")
        if o["name"] in names:
            ctx.fail(p + ".name", f"expected a name no other obstacle has, got {o['name']!r} again", item, "name")
        names.add(o["name"])
        box = None
        mesh = None
        if has_box:
            box = _number_list(item["box"], p + ".box", 3, ctx, item, "box", positive)
        else:
            mesh = resolve_asset(o["mesh"], base_dir)
            if mesh is None:
                looked = ", ".join(str(c) for c in asset_candidates(o["mesh"], base_dir))
                ctx.fail(p + ".mesh", f"expected an existing mesh file, {o['mesh']!r} not found (looked at: {looked})",
                         item, "mesh")
        out.append(ObstacleSpec(name=o["name"], x_m=o["x"], y_m=o["y"], yaw_rad=math.radians(o["yaw_deg"]), box=box,
                                z_min_m=o["z_min"], mesh=mesh, scale=o["scale"]))
    return tuple(out)


def asset_candidates(name: str, base_dir: Path | None) -> list[Path]:
    """Where a mesh path is looked for, in order: as given if absolute; else next to the scene file, then
    the project root, then ``assets/``."""
    p = Path(name).expanduser()
    if p.is_absolute():
        return [p]
    out = [base_dir.absolute() / p] if base_dir is not None else []
    return out + [PROJECT_ROOT / p, ASSETS_DIR / p]


def resolve_asset(name: str, base_dir: Path | None) -> Path | None:
    """A mesh path: next to the scene file, then the project root, then ``assets/`` (the first that is a file)."""
    for c in asset_candidates(name, base_dir):
        if c.is_file():
            return c.resolve()
    return None


def _sensors(raw: Any, ctx: _Ctx, root: Any, robot: RobotSpec) -> tuple[SensorSpec, ...]:
    if raw is None:
        sensors = DEFAULT_SENSORS
    else:
        if not isinstance(raw, list) or not raw:
            ctx.fail("sensors", f"expected a non-empty list of sensors, got {_show(raw)}", root, "sensors")
        sensors_l = []
        for i, item in enumerate(raw):
            s = _section(item, f"sensors[{i}]", _SENSOR, ctx, raw, i)
            sensors_l.append(SensorSpec(s["name"], s["height"], s["range"], math.radians(s["fov_deg"]),
                                        math.radians(s["resolution_deg"]), s["noise_std"]))
        sensors = tuple(sensors_l)
    top = robot.body.height_m
    for i, s in enumerate(sensors):
        if s.height_m > top:
            item = raw[i] if raw is not None else None
            ctx.fail(f"sensors[{i}].height", f"expected a height on the robot (at most robot.body.height = "
                     f"{top:g} m), got {s.height_m:g}", item, "height")
    names = [s.name for s in sensors]
    if len(set(names)) != len(names):
        ctx.fail("sensors", f"expected a different name for every sensor, got {names}", root, "sensors")
    return sensors


def scene_from_mapping(raw: Any, file: str | Path | None = None, base_dir: Path | None = None) -> Scene:
    """Validate a parsed YAML mapping into a :class:`Scene` (no geometry checks; see ``check_scene``)."""
    ctx = _Ctx(file)
    if raw is None:
        ctx.fail("", "the file is empty: expected a mapping with name, robot and obstacles")
    if not isinstance(raw, dict):
        ctx.fail("", f"expected a mapping with name, robot and obstacles at the top of the file, got {_show(raw)}",
                 raw)
    for k in raw:
        if k not in _TOP:
            ctx.fail(str(k), f"unknown field, expected one of: {', '.join(_TOP_ORDER)}", raw, k)
    name = _value("str", raw["name"], "name", ctx, raw, "name") if "name" in raw else ctx.fail(
        "name", "required field is missing (expected a text)", raw)
    description = raw.get("description") or ""
    if not isinstance(description, str):
        ctx.fail("description", f"expected a text, got {_show(description)}", raw, "description")
    if "robot" not in raw:
        ctx.fail("robot", "required field is missing (expected a mapping with start and goal)", raw)
    if "obstacles" not in raw:
        ctx.fail("obstacles", "required field is missing (expected a list, possibly empty: [])", raw)
    robot = _robot(raw["robot"], ctx, raw)
    sensors = _sensors(raw.get("sensors"), ctx, raw, robot)
    c = _section(raw.get("controller"), "controller", _CONTROLLER, ctx, raw, "controller")
    if c["influence"] <= c["d_s"]:
        ctx.fail("controller.influence", f"expected influence > d_s ({c['d_s']:g}), got {c['influence']:g}",
                 raw.get("controller"), "influence")
    controller = ControllerParams(
        model=c["model"], d_s=c["d_s"], d_r=c["d_r"], eta=c["eta"], epsilon=c["epsilon"],
        zeta_rad=math.radians(c["zeta_deg"]), influence=c["influence"], lookahead=c["lookahead"],
        grid_rad=math.radians(c["grid_deg"]), rot_goal=c["rot_goal"], turn_horizon_s=c["turn_horizon"],
        turn_clearance_m=c["turn_clearance"], tie_tolerance=c["tie_tolerance"], memory_s=c["memory"],
        travel_tie_tolerance=c["travel_tie_tolerance"],
    )
    sim = SimParams(**_section(raw.get("sim"), "sim", _SIM, ctx, raw, "sim"))
    obstacles = _obstacles(raw["obstacles"], ctx, raw, base_dir)
    expect = raw.get("expect")
    if expect is not None and expect not in ("reached", "not_reached", "collided"):
        ctx.fail("expect", f"expected one of reached, not_reached, collided, got {expect!r}", raw, "expect")
    return Scene(name=name, description=description, robot=robot, obstacles=obstacles, sensors=sensors,
                 controller=controller, sim=sim, expect=expect, source=Path(file) if file else None)


# ----------------------------------------------------------------------------------------------
# Files


def yaml_rt() -> YAML:
    """The round-trip YAML reader/writer: keeps comments and key order."""
    y = YAML(typ="rt")
    y.preserve_quotes = True
    y.indent(mapping=2, sequence=4, offset=2)
    y.width = 120
    return y


def parse_yaml(text: str, file: str | Path | None = None) -> Any:
    try:
        return yaml_rt().load(io.StringIO(text))
    except MarkedYAMLError as e:
        line = e.problem_mark.line + 1 if e.problem_mark is not None else None
        raise SceneError(file, "", f"not valid YAML: {e.problem or e.context}", line) from None
    except YAMLError as e:
        raise SceneError(file, "", f"not valid YAML: {e}") from None


def read_scene_mapping(path: str | Path) -> Any:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError(path, "", "file not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(path, "", f"cannot read the file ({e})") from None
    return parse_yaml(text, path)


def load_scene(path: str | Path, overrides: list[str] | None = None, check: bool = True) -> Scene:
    """Read, override (``--set a.b=value``), validate and (``check``) geometry-check a scene file."""
    path = Path(path)
    raw = read_scene_mapping(path)
    if overrides:
        apply_overrides(raw, overrides, path)
    scene = scene_from_mapping(raw, path, path.parent)
    if check:
        check_scene(scene)
    return scene


def loads_scene(text: str, file: str = "<upload>", base_dir: Path | None = None, check: bool = True) -> Scene:
    scene = scene_from_mapping(parse_yaml(text, file), file, base_dir or SCENES_DIR)
    if check:
        check_scene(scene)
    return scene


def apply_overrides(raw: Any, overrides: list[str], file: str | Path | None = None) -> None:
    """Set fields by path in a parsed mapping: ``controller.d_s=0.3``, ``obstacles.obstacle_1.x=2``,
    ``sensors.0.noise_std=0.01``. Values are read as YAML scalars (numbers, true/false, text)."""
    for item in overrides:
        if "=" not in item:
            raise SceneError(file, f"--set {item}", "expected --set FIELD.PATH=VALUE, e.g. controller.d_s=0.3")
        key, text = item.split("=", 1)
        parts = key.strip().split(".")
        if not key.strip() or any(not p.strip() for p in parts):
            raise SceneError(file, f"--set {item}", "expected a field path such as controller.d_s or "
                             "obstacles.obstacle_1.x before '='")
        parts = [p.strip() for p in parts]
        try:
            value = yaml_rt().load(io.StringIO(text.strip() or "null"))
        except YAMLError as e:
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise SceneError(file, key.strip(), f"expected a YAML value (a number, true/false, a text, a flow list "
                             f"or mapping), got {text.strip()!r} ({problem})") from None
        node = raw
        if node is None:
            raise SceneError(file, key.strip(), "cannot set a field: the file is empty")
        for i, part in enumerate(parts):
            last = i == len(parts) - 1
            where = ".".join(parts[: i + 1])
            if isinstance(node, list):
                idx = _list_index(node, part)
                if idx is None:
                    names = [str(x["name"]) for x in node if isinstance(x, dict) and "name" in x]
                    choices = f"an index 0..{len(node) - 1}" if node else "nothing (the list is empty)"
                    if names:
                        choices += " or a name (" + ", ".join(names) + ")"
                    raise SceneError(file, where, f"expected {choices}, got {part!r}")
                if last:
                    node[idx] = value
                else:
                    node = node[idx]
            elif isinstance(node, dict):
                if last:
                    node[part] = value
                else:
                    if part not in node or node[part] is None:
                        node[part] = {}
                    node = node[part]
            else:
                parent = ".".join(parts[:i]) or "(top level)"
                raise SceneError(file, where, f"expected {parent} to be a mapping or a list, but it is "
                                 f"{_show(node)}")


def _list_index(lst: list, part: str) -> int | None:
    if part.lstrip("-").isdigit():
        i = int(part)
        return i if -len(lst) <= i < len(lst) else None
    for i, item in enumerate(lst):
        if isinstance(item, dict) and item.get("name") == part:
            return i
    return None


def check_scene(scene: Scene) -> None:
    """Geometry checks that need the world: start and goal must be free (raise :class:`SceneError`)."""
    from .robot import RobotModel
    from .world import World

    world = World.from_scene(scene)
    try:
        robot = RobotModel.from_spec(scene.robot)
    except ValueError as e:
        field_path = "robot.baggage" if scene.robot.baggage is not None else "robot"
        raise SceneError(scene.source, field_path, f"expected every part narrower than the body circle "
                         f"(diameter {2 * scene.robot.body.radius_m:g} m) across its long axis, but {e}") from None
    start = scene.robot.start
    hit = world.first_collision(robot, (start.x_m, start.y_m, start.yaw_rad))
    if hit is not None:
        raise SceneError(scene.source, "robot.start", f"expected a start where the robot is clear of every "
                         f"obstacle, but at ({start.x_m:g}, {start.y_m:g}) it overlaps obstacle {hit!r}")
    gx, gy = scene.robot.goal
    inside = world.obstacle_at_point(gx, gy, 0.0, robot.top_m)
    if inside is not None:
        raise SceneError(scene.source, "robot.goal", f"expected a goal outside every obstacle, but ({gx:g}, {gy:g}) "
                         f"is inside obstacle {inside!r}")
