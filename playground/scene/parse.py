"""Scene files, section by section: a parsed YAML mapping in, a validated :class:`~playground.specs.Scene`
out (no geometry checks here: see :mod:`playground.scene.check`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ..specs import (
    DEFAULT_SENSORS,
    EXPECTED_OUTCOMES,
    OBSTACLE_KINDS,
    Arms,
    Baggage,
    Body,
    Circle,
    ControllerParams,
    Limits,
    MoverSpec,
    ObstacleSpec,
    Pose2,
    RobotSpec,
    Scene,
    SensorSpec,
    SimParams,
)
from . import schema as S
from .assets import asset_candidates, resolve_asset
from .fields import Ctx, join, number_list, positive, section, show, value


def _robot(raw: Any, ctx: Ctx, root: Any) -> RobotSpec:
    path = "robot"
    if not isinstance(raw, dict):
        ctx.fail(path, f"expected a mapping with start and goal, got {show(raw)}", root, "robot")
    for k in raw:
        if k not in S.ROBOT_KEYS:
            ctx.fail(join(path, str(k)), f"unknown field, expected one of: {', '.join(S.ROBOT_ORDER)}", raw, k)
    for k in ("start", "goal"):
        if k not in raw:
            ctx.fail(join(path, k), "required field is missing (expected {x: ..., y: ...})", raw)
    s = section(raw["start"], "robot.start", S.POSE, ctx, raw, "start")
    g = section(raw["goal"], "robot.goal", S.GOAL, ctx, raw, "goal")
    waypoints = []
    if raw.get("waypoints") is not None:
        wl = raw["waypoints"]
        if not isinstance(wl, list):
            ctx.fail(
                "robot.waypoints", f"expected a list of goals {{x: ..., y: ...}}, got {show(wl)}", raw, "waypoints"
            )
        for j, item in enumerate(wl):
            w = section(item, f"robot.waypoints[{j}]", S.GOAL, ctx, wl, j)
            waypoints.append((w["x"], w["y"]))
    b = section(raw.get("body"), "robot.body", S.BODY, ctx, raw, "body")
    body = Body(radius_m=b["radius"], height_m=b["height"])
    arms = None
    if raw.get("arms") is not None:
        a = section(raw["arms"], "robot.arms", S.ARMS, ctx, raw, "arms")
        arms = Arms(
            math.radians(a["angle_deg"]), a["length"], a["shoulder_x"], a["shoulder_y"], a["height"], a["thickness"]
        )
        if arms.height_m + arms.thickness_m / 2 > body.height_m:
            ctx.fail(
                "robot.arms.height",
                f"expected arms within the body's height ({body.height_m:g} m), but "
                f"arms at {arms.height_m:g} m stick out above it",
                raw["arms"],
                "height",
            )
        if arms.height_m - arms.thickness_m / 2 < 0:
            ctx.fail(
                "robot.arms.height",
                f"expected height >= thickness/2 ({arms.thickness_m / 2:g}), got "
                f"{arms.height_m:g} (the arms would reach below the floor)",
                raw["arms"],
                "height",
            )
        hand_y = arms.shoulder_y_m + arms.length_m * math.sin(arms.angle_rad)
        if hand_y < 0:
            lo = -math.degrees(math.asin(min(1.0, arms.shoulder_y_m / arms.length_m)))
            ctx.fail(
                "robot.arms.angle_deg",
                f"expected angle_deg >= {lo:.1f} (the hands would cross: each hand "
                f"{-hand_y:.3f} m beyond the middle), got {a['angle_deg']:g}",
                raw["arms"],
                "angle_deg",
            )
    baggage = None
    if raw.get("baggage") is not None:
        if arms is None:
            ctx.fail("robot.baggage", "needs robot.arms (the baggage is held between the hands)", raw, "baggage")
        c = section(raw["baggage"], "robot.baggage", S.BAGGAGE, ctx, raw, "baggage")
        if c["z_max"] <= c["z_min"]:
            ctx.fail(
                "robot.baggage.z_max",
                f"expected z_max > z_min ({c['z_min']:g}), got {c['z_max']:g}",
                raw["baggage"],
                "z_max",
            )
        baggage = Baggage(c["length"], c["depth"], c["z_min"], c["z_max"])
        if baggage.length_m is None and arms.shoulder_y_m + arms.length_m * math.sin(arms.angle_rad) <= 0:
            ctx.fail(
                "robot.baggage.length",
                "expected a length: the hands meet, so the distance between them is 0",
                raw["baggage"],
            )
    circles = None
    if raw.get("circles") is not None:
        lst = raw["circles"]
        if not isinstance(lst, list) or not lst:
            ctx.fail("robot.circles", f"expected a non-empty list of circles, got {show(lst)}", raw, "circles")
        out = []
        for i, item in enumerate(lst):
            p = f"robot.circles[{i}]"
            c = section(item, p, S.CIRCLE, ctx, lst, i)
            if c["z_max"] <= c["z_min"]:
                ctx.fail(p + ".z_max", f"expected z_max > z_min ({c['z_min']:g}), got {c['z_max']:g}", item, "z_max")
            out.append(Circle(c["x"], c["y"], c["r"], c["z_min"], c["z_max"]))
        circles = tuple(out)
    lim = section(raw.get("limits"), "robot.limits", S.LIMITS, ctx, raw, "limits")
    if lim["v_min"] > lim["v_max"]:
        ctx.fail(
            "robot.limits.v_min",
            f"expected v_min <= v_max ({lim['v_max']:g}), got {lim['v_min']:g}",
            raw.get("limits"),
            "v_min",
        )
    if lim["omega_min"] > lim["omega_max"]:
        ctx.fail(
            "robot.limits.omega_min",
            f"expected omega_min <= omega_max ({lim['omega_max']:g}), got {lim['omega_min']:g}",
            raw.get("limits"),
            "omega_min",
        )
    return RobotSpec(
        start=Pose2(s["x"], s["y"], math.radians(s["yaw_deg"])),
        goal=(g["x"], g["y"]),
        waypoints=tuple(waypoints),
        body=body,
        arms=arms,
        baggage=baggage,
        circles=circles,
        limits=Limits(**lim),
    )


def _obstacles(raw: Any, ctx: Ctx, root: Any, base_dir: Path | None) -> tuple[ObstacleSpec, ...]:
    if not isinstance(raw, list):
        ctx.fail("obstacles", f"expected a list of obstacles, got {show(raw)}", root, "obstacles")
    out: list[ObstacleSpec] = []
    names: set[str] = set()
    for i, item in enumerate(raw):
        p = f"obstacles[{i}]"
        if not isinstance(item, dict):
            ctx.fail(p, f"expected a mapping, got {show(item)}", raw, i)
        for k in item:
            if k not in S.OBSTACLE_SHAPES and k not in S.OBSTACLE:
                ctx.fail(
                    join(p, str(k)),
                    "unknown field, expected one of: name, box, cylinder, polygon, holes, polygons, "
                    "height, mesh, x, y, yaw_deg, z_min, scale",
                    item,
                    k,
                )
        given = [k for k in (*OBSTACLE_KINDS, "polygons") if item.get(k) is not None]
        if len(given) != 1:
            ctx.fail(
                p,
                "expected exactly one of box: [sx, sy, sz], cylinder: [radius, height], polygon: "
                f"[[x, y], ...], polygons: FILE or mesh: FILE, got {' and '.join(given) if given else 'none'}",
                raw,
                i,
            )
        kind = given[0]
        plain = {k: v for k, v in item.items() if k not in S.OBSTACLE_SHAPES}
        if kind in ("polygon", "polygons"):  # a polygon is placed by its points: x and y default to 0
            plain.setdefault("x", 0.0)
            plain.setdefault("y", 0.0)
        o = section(plain, p, S.OBSTACLE, ctx, raw, i)
        if kind != "mesh" and item.get("scale") is not None:
            ctx.fail(
                p + ".scale",
                f"expected scale only with mesh: FILE (a {kind} gives its size in {kind}: {S.OBSTACLE_SHAPES[kind]})",
                item,
                "scale",
            )
        if kind != "polygon":
            for k in ("height", "holes") if kind != "polygons" else ("holes",):
                if item.get(k) is not None:
                    ctx.fail(
                        join(p, k),
                        f"expected {k} only with polygon: [[x, y], ...] (a {kind} gives its {k} in its own "
                        + ("file)" if kind == "polygons" else "field)"),
                        item,
                        k,
                    )
        if o["name"] in names:
            ctx.fail(p + ".name", f"expected a name no other obstacle has, got {o['name']!r} again", item, "name")
        names.add(o["name"])
        if kind == "polygons":
            out.extend(_polygons_file(item, o, p, ctx, base_dir, names))
            continue
        shape: dict[str, Any] = {}
        if kind == "box":
            shape["box"] = number_list(item["box"], p + ".box", 3, ctx, item, "box", positive)
        elif kind == "cylinder":
            shape["cylinder"] = number_list(item["cylinder"], p + ".cylinder", 2, ctx, item, "cylinder", positive)
        elif kind == "polygon":
            if o["height"] is None:
                ctx.fail(p + ".height", "required field is missing (expected a number: the prism's height)", item)
            shape.update(_polygon(item, p, ctx), height_m=o["height"])
        else:
            shape["mesh"] = _existing_file(item, o, "mesh", "mesh file", p, ctx, base_dir)
        out.append(
            ObstacleSpec(
                name=o["name"],
                x_m=o["x"],
                y_m=o["y"],
                yaw_rad=math.radians(o["yaw_deg"]),
                z_min_m=o["z_min"],
                scale=o["scale"],
                **shape,
            )
        )
    return tuple(out)


def _movers(raw: Any, ctx: Ctx, root: Any, taken: set[str]) -> tuple[MoverSpec, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list):
        ctx.fail("movers", f"expected a list of movers, got {show(raw)}", root, "movers")
    out = []
    for i, item in enumerate(raw):
        p = f"movers[{i}]"
        if not isinstance(item, dict):
            ctx.fail(p, f"expected a mapping, got {show(item)}", raw, i)
        for k in item:
            if k not in S.MOVER and k not in S.MOVER_SHAPES:
                ctx.fail(
                    join(p, str(k)),
                    "unknown field, expected one of: name, path, region, speed, radius, height, "
                    "mode, start_delay, seed, turn_every",
                    item,
                    k,
                )
        m = section({k: v for k, v in item.items() if k not in S.MOVER_SHAPES}, p, S.MOVER, ctx, raw, i)
        if m["name"] in taken:
            ctx.fail(
                p + ".name", f"expected a name no obstacle or other mover has, got {m['name']!r} again", item, "name"
            )
        taken.add(m["name"])
        has_path, has_region = item.get("path") is not None, item.get("region") is not None
        if has_path == has_region:
            ctx.fail(
                p,
                "expected exactly one of path: [[x, y], ...] (waypoints) or region: [x_min, y_min, x_max, "
                "y_max] (a random walk)",
                raw,
                i,
            )
        path: tuple = ()
        region = None
        if has_path:
            pts = item["path"]
            if not isinstance(pts, list) or not pts:
                ctx.fail(p + ".path", f"expected a list of at least one point [x, y], got {show(pts)}", item, "path")
            path = tuple(number_list(v, join(p + ".path", j), 2, ctx, pts, j, None) for j, v in enumerate(pts))
        else:
            region = number_list(item["region"], p + ".region", 4, ctx, item, "region", None)
            if not (region[0] < region[2] and region[1] < region[3]):
                ctx.fail(p + ".region", f"expected x_min < x_max and y_min < y_max, got {list(region)}", item, "region")
        out.append(
            MoverSpec(
                name=m["name"],
                speed_mps=m["speed"],
                radius_m=m["radius"],
                height_m=m["height"],
                path=path,
                mode=m["mode"],
                start_delay_s=m["start_delay"],
                region=region,
                seed=m["seed"],
                turn_every_s=m["turn_every"],
            )
        )
    return tuple(out)


def _ring(raw: Any, path: str, ctx: Ctx, parent: Any, key: Any) -> tuple[tuple[float, float], ...]:
    if not isinstance(raw, list) or len(raw) < 3:
        got = f"a list of {len(raw)}" if isinstance(raw, list) else show(raw)
        ctx.fail(path, f"expected a list of at least 3 points [x, y], got {got}", parent, key)
    pts = tuple(number_list(v, join(path, j), 2, ctx, raw, j, None) for j, v in enumerate(raw))
    if len(pts) > 3 and pts[0] == pts[-1]:  # a closed ring as shapely writes it: drop the repeated point
        pts = pts[:-1]
    return pts


def _existing_file(item: Any, o: dict, key: str, what: str, p: str, ctx: Ctx, base_dir: Path | None) -> Path:
    """The file an obstacle's ``key`` names (beside the scene, or a bundled asset), or the one-line error that
    says where it was looked for."""
    path = resolve_asset(o[key], base_dir)
    if path is None:
        looked = ", ".join(str(c) for c in asset_candidates(o[key], base_dir))
        ctx.fail(f"{p}.{key}", f"expected an existing {what}, {o[key]!r} not found (looked at: {looked})", item, key)
    return path


def _polygons_file(item: Any, o: dict, p: str, ctx: Ctx, base_dir: Path | None, names: set[str]) -> list[ObstacleSpec]:
    """An entry ``polygons: FILE``: one polygon obstacle per polygon of the GeoJSON file (playground/polyfile.py),
    named ``NAME_0``, ``NAME_1``, ..., each checked like a ``polygon:`` entry; ``source`` names the file."""
    import numpy as np
    import shapely

    from ..polyfile import PolygonFileError, read_polygons

    if o["height"] is None:
        ctx.fail(p + ".height", "required field is missing (expected a number: the prisms' height)", item)
    path = _existing_file(item, o, "polygons", "GeoJSON file", p, ctx, base_dir)
    try:
        rings = read_polygons(path)
    except (PolygonFileError, OSError) as e:
        ctx.fail(p + ".polygons", f"{path.name}: {e}", item, "polygons")
    shells = np.array([shapely.Polygon(outer) for outer, _ in rings], dtype=object)
    polys = np.array([shapely.Polygon(outer, holes) for outer, holes in rings], dtype=object)
    bad_shell = ~shapely.is_valid(shells) | (shapely.area(shells) <= 1e-12)
    bad = ~shapely.is_valid(polys) | (shapely.area(polys) <= 1e-12)
    for k in np.flatnonzero(bad_shell | bad)[:1]:  # the first bad one
        what = "outer ring" if bad_shell[k] else "holes"
        why = shapely.is_valid_reason(shells[k] if bad_shell[k] else polys[k])
        ctx.fail(
            p + ".polygons",
            f"{path.name}, polygon {k}: expected a simple polygon of positive area with holes inside it, "
            f"its {what} is not ({why})",
            item,
            "polygons",
        )
    out = []
    for k, (outer, holes) in enumerate(rings):
        name = f"{o['name']}_{k}"
        if name in names:
            ctx.fail(
                p + ".name",
                f"expected a name whose NAME_k polygons no other obstacle has, {name!r} is taken",
                item,
                "name",
            )
        names.add(name)
        out.append(
            ObstacleSpec(
                name=name,
                x_m=o["x"],
                y_m=o["y"],
                yaw_rad=math.radians(o["yaw_deg"]),
                z_min_m=o["z_min"],
                polygon=outer,
                holes=holes,
                height_m=o["height"],
                source=f"{p} (polygons: {o['polygons']})",
            )
        )
    return out


def _polygon(item: Any, p: str, ctx: Ctx) -> dict[str, Any]:
    """The polygon and its holes, checked: a simple polygon of positive area (edges do not cross), holes
    inside it."""
    import shapely
    from shapely.geometry import Polygon

    outer = _ring(item["polygon"], p + ".polygon", ctx, item, "polygon")
    holes_raw = item.get("holes") or []
    if not isinstance(holes_raw, list):
        ctx.fail(p + ".holes", f"expected a list of rings [[x, y], ...], got {show(holes_raw)}", item, "holes")
    holes = tuple(_ring(h, f"{p}.holes[{j}]", ctx, holes_raw, j) for j, h in enumerate(holes_raw))
    shell = Polygon(outer)
    if not shell.is_valid or shell.area <= 1e-12:
        why = shapely.is_valid_reason(shell) if not shell.is_valid else "zero area"
        ctx.fail(
            p + ".polygon",
            f"expected a simple polygon of positive area (edges that do not cross), got {len(outer)} points with {why}",
            item,
            "polygon",
        )
    poly = Polygon(outer, holes)
    if holes and (not poly.is_valid or poly.area <= 1e-12):
        ctx.fail(
            p + ".holes",
            f"expected holes inside the polygon that neither cross it nor each other ({shapely.is_valid_reason(poly)})",
            item,
            "holes",
        )
    return {"polygon": outer, "holes": holes}


def _sensors(raw: Any, ctx: Ctx, root: Any, robot: RobotSpec) -> tuple[SensorSpec, ...]:
    if raw is None:
        sensors = DEFAULT_SENSORS
    else:
        if not isinstance(raw, list) or not raw:
            ctx.fail("sensors", f"expected a non-empty list of sensors, got {show(raw)}", root, "sensors")
        sensors_l = []
        for i, item in enumerate(raw):
            s = section(item, f"sensors[{i}]", S.SENSOR, ctx, raw, i)
            sensors_l.append(
                SensorSpec(
                    s["name"],
                    s["height"],
                    s["range"],
                    math.radians(s["fov_deg"]),
                    math.radians(s["resolution_deg"]),
                    s["noise_std"],
                )
            )
        sensors = tuple(sensors_l)
    top = robot.body.height_m
    for i, s in enumerate(sensors):
        if s.height_m > top:
            item = raw[i] if raw is not None else None
            ctx.fail(
                f"sensors[{i}].height",
                f"expected a height on the robot (at most robot.body.height = {top:g} m), got {s.height_m:g}",
                item,
                "height",
            )
    names = [s.name for s in sensors]
    if len(set(names)) != len(names):
        ctx.fail("sensors", f"expected a different name for every sensor, got {names}", root, "sensors")
    return sensors


def scene_from_mapping(raw: Any, file: str | Path | None = None, base_dir: Path | None = None) -> Scene:
    """Validate a parsed YAML mapping into a :class:`Scene` (no geometry checks; see ``check_scene``)."""
    ctx = Ctx(file)
    if raw is None:
        ctx.fail("", "the file is empty: expected a mapping with name, robot and obstacles")
    if not isinstance(raw, dict):
        ctx.fail("", f"expected a mapping with name, robot and obstacles at the top of the file, got {show(raw)}", raw)
    for k in raw:
        if k not in S.TOP_KEYS:
            ctx.fail(str(k), f"unknown field, expected one of: {', '.join(S.TOP_ORDER)}", raw, k)
    name = (
        value("str", raw["name"], "name", ctx, raw, "name")
        if "name" in raw
        else ctx.fail("name", "required field is missing (expected a text)", raw)
    )
    description = raw.get("description") or ""
    if not isinstance(description, str):
        ctx.fail("description", f"expected a text, got {show(description)}", raw, "description")
    if "robot" not in raw:
        ctx.fail("robot", "required field is missing (expected a mapping with start and goal)", raw)
    if "obstacles" not in raw:
        ctx.fail("obstacles", "required field is missing (expected a list, possibly empty: [])", raw)
    robot = _robot(raw["robot"], ctx, raw)
    sensors = _sensors(raw.get("sensors"), ctx, raw, robot)
    c = section(raw.get("controller"), "controller", S.CONTROLLER, ctx, raw, "controller")
    if c["influence"] <= c["d_s"]:
        ctx.fail(
            "controller.influence",
            f"expected influence > d_s ({c['d_s']:g}), got {c['influence']:g}",
            raw.get("controller"),
            "influence",
        )
    controller = ControllerParams(
        model=c["model"],
        d_s=c["d_s"],
        d_r=c["d_r"],
        eta=c["eta"],
        epsilon=c["epsilon"],
        zeta_rad=math.radians(c["zeta_deg"]),
        influence=c["influence"],
        lookahead=c["lookahead"],
        grid_rad=math.radians(c["grid_deg"]),
        rot_goal=c["rot_goal"],
        turn_horizon_s=c["turn_horizon"],
        turn_clearance_m=c["turn_clearance"],
        tie_tolerance=c["tie_tolerance"],
        memory_s=c["memory"],
        memory_travel_m=c["memory_travel"],
        memory_spacing_m=c["memory_spacing"],
        motion_window_s=c["motion_window"],
        motion_tolerance_m=c["motion_tolerance"],
        motion_spread_m=c["motion_spread"],
        travel_tie_tolerance=c["travel_tie_tolerance"],
        travel_hold=c["travel_hold"],
        travel_hold_rad=math.radians(c["travel_hold_deg"]),
        reverse_penalty=c["reverse_penalty"],
        fov_margin_rad=math.radians(c["fov_margin_deg"]),
        stuck_window_s=c["stuck_window"],
        stuck_progress_m=c["stuck_progress"],
        recovery_s=c["recovery"],
    )
    sim = SimParams(**section(raw.get("sim"), "sim", S.SIM, ctx, raw, "sim"))
    obstacles = _obstacles(raw["obstacles"], ctx, raw, base_dir)
    movers = _movers(raw.get("movers"), ctx, raw, {o.name for o in obstacles})
    expect = raw.get("expect")
    if expect is not None and expect not in EXPECTED_OUTCOMES:
        ctx.fail("expect", f"expected one of {', '.join(EXPECTED_OUTCOMES)}, got {expect!r}", raw, "expect")
    return Scene(
        name=name,
        description=description,
        robot=robot,
        obstacles=obstacles,
        sensors=sensors,
        controller=controller,
        sim=sim,
        expect=expect,
        source=Path(file) if file else None,
        movers=movers,
    )
