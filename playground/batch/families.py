"""The scene families of the scenario suite, each a function of the parameters that define one scene, and
the seeded generator that draws those parameters (``playground generate``).

Every family is a function ``family(**params) -> SceneDraft`` (``clutter`` also takes the RNG that places its
boxes): a mapping in the scene format (docs/scene-format.md) with an ``expect:`` written from the family's
geometric rule, and the comment that says why. ``draw_*`` draws a family's parameters from bands kept clear of
the thresholds where the outcome flips, so that the rule's ``expect:`` is a fair prediction.

Geometry (docs/method.md §1.2, §11): the robot with long baggage is 1.20 m wide at the arms' height (0.60 m)
and 0.85 m deep there; with short baggage 0.80 m wide; the body is 0.60 m across at every height. With
d_s = d_r = 0.2 m the long-baggage robot must turn in a gap narrower than 1.20 + 2 d_s + d_r = 1.80 m and,
turned, fits a gap wider than about 0.85 + 2 d_s = 1.25 m.
"""

from __future__ import annotations

import random
from collections.abc import Callable

from ..robots import ROBOT_TEXT, ROBOTS
from .blocks import SENSORS, WALL_H, WALL_T, SceneDraft, base_scene, box, corridor_walls, mesh

# ----------------------------------------------------------------------------------------------
# The families

# thresholds of the long-baggage robot with d_s = d_r = 0.2 (see the module docstring)
TURN_BELOW = 1.80  # a gap narrower than this needs a turn
FITS_TURNED = 1.30  # a gap wider than this is passable turned sideways (0.85 + 2 d_s, with a margin)


def long_robot_fit(width_m: float) -> str:
    """How the long-baggage robot gets through a gap: "facing" the goal, "turned" sideways, or "not" at all."""
    if width_m >= TURN_BELOW + 0.05:
        return "facing"
    return "turned" if width_m >= FITS_TURNED + 0.05 else "not"


def passage_expect(width_m: float, robot: str, what: str) -> tuple[str, str]:
    """Expected outcome and its reason for a passage ``width_m`` wide (``what``: "the doorway", ...)."""
    if robot == "long":
        return {
            "facing": ("reached", "no turn needed"),
            "turned": ("reached", f"it passes {what} turned sideways"),
            "not": ("not_reached", "too narrow even turned sideways"),
        }[long_robot_fit(width_m)]
    expect = "reached" if width_m >= 0.8 + 0.5 else "not_reached"
    return expect, "the short baggage fits" if expect == "reached" else "too narrow"


def _draft(
    family: str, label: str, name: str, desc: str, expect: str, robot: str, goal_x: float, obstacles: list,
    note: str = "", **scene: float,
) -> SceneDraft:  # fmt: skip
    """A family's scene (:func:`base_scene`) and its comment: "Family <label>: <desc>.", the robot, then ``note``."""
    comment = f"Family {label}: {desc}.\nRobot: {ROBOT_TEXT[robot]}, by_height model.{note}"
    return SceneDraft(family, base_scene(name, desc, expect, robot, goal_x, obstacles, **scene), comment)


def gap(
    width: float,
    gap_w: float,
    side: str = "right",
    height: float = 0.8,
    robot: str = "long",
    length: float = 6.0,
    at: float = 2.5,
    name: str | None = None,
) -> SceneDraft:
    """A corridor with one block on a wall leaving a gap of ``gap_w`` beside it."""
    assert gap_w < width
    sign = -1.0 if side == "right" else 1.0
    across = width - gap_w
    y = sign * (width / 2 - across / 2)
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [box("block", 0.5, across, height, at, y)]
    low = height < 0.6 - 1e-9
    if robot == "long" and not low:
        expect, how = {
            "facing": ("reached", "wide enough to pass facing the goal"),
            "turned": ("reached", "it must turn sideways to pass"),
            "not": ("not_reached", "too narrow even turned sideways: it must stop without collision"),
        }[long_robot_fit(gap_w)]
    elif low:
        # the block is below the arms: the body (0.6 m) must keep d_s from the block and, at the same time, the
        # baggage (half width 0.6 m) must keep d_s from the opposite wall: gap >= 0.5 + 0.8 = 1.3 m
        half = 0.6 if robot == "long" else 0.4
        if gap_w >= 0.5 + half + 0.2 + 0.05:
            expect, how = "reached", "the block is below the arms: the robot passes without a turn"
        elif gap_w >= 1.0 + 0.05:
            expect = "not_reached"
            how = (
                "KNOWN LIMIT: the body fits the floor-level gap, but there the baggage would come within d_s "
                "of the opposite wall; neither height alone needs a turn (eq. 5), so the robot stops "
                "although it would pass turned sideways"
            )
        else:
            expect, how = "not_reached", "too narrow for the body with d_s on both sides"
    else:
        expect = "reached" if gap_w >= 0.8 + 0.4 + 0.1 else "not_reached"
        how = "the short baggage fits" if expect == "reached" else "too narrow for the short baggage"
    nm = name or f"gap {gap_w:.2f} m {side}, {'low' if low else 'tall'} block"
    desc = f"{width:.2f} m corridor, {height:.2f} m block on the {side} wall leaves {gap_w:.2f} m; {how}"
    return _draft("gap", "gap", nm, desc, expect, robot, length, obstacles)


def narrow(
    width: float,
    narrow_w: float,
    section: float = 2.0,
    robot: str = "long",
    length: float = 6.0,
    at: float = 3.0,
    name: str | None = None,
) -> SceneDraft:
    """A corridor that narrows to ``narrow_w`` over ``section`` metres (both walls step in)."""
    step = (width - narrow_w) / 2
    y = width / 2 - step / 2
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [
        box("narrow_left", section, step, WALL_H, at, y),
        box("narrow_right", section, step, WALL_H, at, -y),
    ]
    expect, how = passage_expect(narrow_w, robot, "the narrow part")
    nm = name or f"narrow {narrow_w:.2f} m"
    desc = f"{width:.2f} m corridor narrowing to {narrow_w:.2f} m over {section:.1f} m; {how}"
    return _draft("narrow", "narrow", nm, desc, expect, robot, length, obstacles)


def door(
    width: float,
    door_w: float,
    offset: float = 0.0,
    robot: str = "long",
    length: float = 6.0,
    at: float = 3.0,
    name: str | None = None,
) -> SceneDraft:
    """A wall across the corridor with a doorway ``door_w`` wide centred at y = ``offset``."""
    thickness = 0.15
    lo, hi = offset - door_w / 2, offset + door_w / 2
    left_len, right_len = width / 2 - hi, lo + width / 2
    obstacles = corridor_walls(width, -1.5, length + 1.5)
    if left_len > 1e-6:
        obstacles.append(box("door_left", thickness, left_len, WALL_H, at, hi + left_len / 2))
    if right_len > 1e-6:
        obstacles.append(box("door_right", thickness, right_len, WALL_H, at, lo - right_len / 2))
    expect, how = passage_expect(door_w, robot, "the doorway")
    nm = name or f"door {door_w:.2f} m"
    desc = f"{width:.2f} m corridor, a doorway {door_w:.2f} m wide at y = {offset:+.2f} m; {how}"
    return _draft("door", "door", nm, desc, expect, robot, length, obstacles)


def low_boxes(
    width: float,
    low_gap: float,
    box_h: float = 0.35,
    robot: str = "long",
    length: float = 6.0,
    at: float = 3.0,
    depth: float = 1.0,
    name: str | None = None,
) -> SceneDraft:
    """Low boxes on both walls, under the arms: the floor-level gap is ``low_gap``; the arms' height is free."""
    across = (width - low_gap) / 2
    y = width / 2 - across / 2
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [
        box("low_left", depth, across, box_h, at, y),
        box("low_right", depth, across, box_h, at, -y),
    ]
    ok = low_gap >= 0.6 + 0.4 + 0.1
    expect = "reached" if ok else "not_reached"
    how = (
        "the boxes are below the arms and the baggage: only the body must fit, no turn"
        if ok
        else "too narrow for the body"
    )
    nm = name or f"low boxes {low_gap:.2f} m"
    desc = f"{width:.2f} m corridor, {box_h:.2f} m tall boxes on both walls leave {low_gap:.2f} m at the floor; {how}"
    note = " The footprint model treats the boxes as tall and needs the baggage to fit too."
    return _draft("low", "low", nm, desc, expect, robot, length, obstacles, note=note)


def low_slalom(
    width: float = 2.6,
    gap_w: float = 1.7,
    count: int = 3,
    box_h: float = 0.3,
    robot: str = "long",
    length: float = 7.0,
    first: float = 2.0,
    spacing: float = 1.6,
    name: str | None = None,
) -> SceneDraft:
    """Low boxes on alternating walls, each leaving ``gap_w`` at the floor. Under the arms: the by_height
    model passes without turning if the body fits; the footprint model takes them for tall obstacles and
    turns at each one where ``gap_w`` < 1.8 m."""
    across = width - gap_w
    obstacles = corridor_walls(width, -1.5, length + 1.5)
    for i in range(count):
        sign = 1.0 if i % 2 == 0 else -1.0
        obstacles.append(box(f"low_{i + 1}", 0.5, across, box_h, first + i * spacing, sign * (width / 2 - across / 2)))
    ok = gap_w >= 0.5 + 0.6 + 0.2 + 0.05
    expect = "reached" if ok else "not_reached"
    how = "below the arms: the body weaves through without a turn" if ok else "too narrow for the body"
    nm = name or f"low slalom {gap_w:.2f} m"
    desc = (
        f"{width:.2f} m corridor, {count} boxes {box_h:.2f} m tall on alternating walls leave {gap_w:.2f} m "
        f"at the floor; {how}"
    )
    note = " The footprint model takes the boxes for tall ones and turns at each."
    return _draft("low", "low (slalom)", nm, desc, expect, robot, length, obstacles, note=note)


def shelf(
    width: float,
    reach: float,
    side: str = "left",
    z_min: float = 0.45,
    board: float = 0.35,
    robot: str = "long",
    length: float = 6.0,
    at: float = 3.0,
    span: float = 1.2,
    name: str | None = None,
) -> SceneDraft:
    """A shelf board sticking ``reach`` metres out of a wall at z_min..z_min+board (an overhang: the floor
    below it is free, so the lower LRF does not see it; the arms' LRF at 0.60 m does)."""
    sign = 1.0 if side == "left" else -1.0
    y = sign * (width / 2 - reach / 2)
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [box("shelf_board", span, reach, board, at, y, z_min=z_min)]
    free_w = width - reach
    seen = z_min <= 0.6 <= z_min + board
    if not seen:
        expect, how = "collided", "the board is between the sensor heights: invisible, the body hits it"
    else:
        expect, how = {
            "facing": ("reached", "wide enough facing the goal"),
            "turned": ("reached", "the arms' LRF sees the board and the robot turns sideways to pass it"),
            "not": ("not_reached", "too narrow at the arms' height"),
        }[long_robot_fit(free_w)]
    nm = name or f"shelf {reach:.2f} m {side}"
    desc = (
        f"{width:.2f} m corridor, a shelf board at {z_min:.2f}-{z_min + board:.2f} m reaches {reach:.2f} m out "
        f"of the {side} wall (free floor below); {how}"
    )
    return _draft("shelf", "shelf (overhang)", nm, desc, expect, robot, length, obstacles)


def table(
    width: float,
    top_z: float,
    robot: str,
    legs_w: float = 1.8,
    legs_l: float = 1.2,
    length: float = 6.0,
    at: float = 3.0,
    y: float = 0.0,
    name: str | None = None,
) -> SceneDraft:
    """A table across the path: four 0.05 m legs (seen by the lower LRF) and a 0.04 m top at ``top_z``."""
    leg = 0.05
    top_t = 0.04
    obstacles = corridor_walls(width, -1.5, length + 1.5)
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        obstacles.append(
            box(f"leg_{i + 1}", leg, leg, top_z, at + sx * (legs_l / 2 - leg / 2), y + sy * (legs_w / 2 - leg / 2))
        )
    obstacles.append(box("table_top", legs_l, legs_w, top_t, at, y, z_min=top_z))
    body_h = ROBOTS[robot]["body"]["height"]
    top_seen = any(top_z <= s["height"] <= top_z + top_t for s in SENSORS)
    inner = legs_w - 2 * leg
    if robot == "low" and top_z > 0.75 + 0.02:
        expect, how = "reached", f"the robot fits under the top; it drives between the legs ({inner:.2f} m apart)"
    elif top_seen:
        expect, how = "reached", "the arms' LRF sees the top and the robot goes around the table"
    else:
        expect = "collided"
        how = (
            f"the top ({top_z:.2f} m) is between or above the sensor heights and below the body's top "
            f"({body_h:.2f} m): invisible, the robot drives between the legs into it"
        )
    nm = name or f"table top {top_z:.2f} m, {robot} robot"
    desc = f"a {legs_l:.1f} x {legs_w:.1f} m table with its top at {top_z:.2f} m across the path; {how}"
    return _draft("table", "table (overhang)", nm, desc, expect, robot, length, obstacles)


def mesh_table(
    width: float,
    y: float,
    yaw_deg: float = 0.0,
    robot: str = "long",
    at: float = 3.0,
    length: float = 6.0,
    expect: str = "reached",
    how: str = "",
    name: str | None = None,
) -> SceneDraft:
    """The mesh table ``assets/table.glb`` (1.6 x 1.0 m, top at 0.70-0.75 m: above both LRFs, which see only
    its four legs) in a corridor."""
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [mesh("table", "table.glb", at, y, yaw_deg)]
    nm = name or f"mesh table at y = {y:+.2f} m"
    desc = (
        f"{width:.2f} m corridor, the mesh table (top at 0.70-0.75 m, only its legs are seen) at y = {y:+.2f} m, "
        f"yaw {yaw_deg:g} deg; {how}"
    )
    return _draft("mesh", "mesh (overhang)", nm, desc, expect, robot, length, obstacles)


def mesh_shelf(
    width: float,
    side: str = "right",
    robot: str = "long",
    at: float = 3.0,
    length: float = 6.0,
    expect: str = "reached",
    how: str = "",
    name: str | None = None,
) -> SceneDraft:
    """The mesh shelf ``assets/shelf.glb`` (1.2 x 0.4 x 1.5 m; its body from 0.30 m up overhangs a kick plate
    recessed 0.10 m) with its back against a wall: the LRF at 0.23 m sees the kick plate, the one at
    0.60 m the body."""
    sign = -1.0 if side == "right" else 1.0
    yaw = 0.0 if side == "right" else 180.0  # its front (+y) faces the corridor
    obstacles = corridor_walls(width, -1.5, length + 1.5) + [
        mesh("shelf", "shelf.glb", at, sign * (width / 2 - 0.2), yaw)
    ]
    nm = name or f"mesh shelf on the {side} wall, {width:.2f} m corridor"
    desc = (
        f"{width:.2f} m corridor, the mesh shelf (0.4 m deep, kick plate recessed 0.1 m) on the {side} wall "
        f"leaves {width - 0.4:.2f} m at the arms; {how}"
    )
    return _draft("mesh", "mesh (overhang)", nm, desc, expect, robot, length, obstacles)


def dead_end(
    width: float = 2.3, depth: float = 3.0, robot: str = "long", goal_x: float = 6.0, name: str | None = None
) -> SceneDraft:
    """A corridor closed by a wall ``depth`` metres ahead, with the goal behind the wall: a reactive method
    cannot plan around it; it must stop in front of the wall without collision."""
    obstacles = corridor_walls(width, -1.5, depth) + [
        box("end_wall", 0.15, width + 2 * WALL_T, WALL_H, depth + 0.075, 0.0)
    ]
    desc = (
        f"{width:.2f} m corridor closed {depth:.1f} m ahead, goal behind the wall: stops in front of the wall "
        "(a local method cannot plan around it)"
    )
    nm = name or f"dead end {depth:.1f} m"
    return _draft("dead_end", "dead_end", nm, desc, "not_reached", robot, goal_x, obstacles, max_time=25.0)


def invisible_bar(
    width: float = 2.3,
    z_min: float = 0.32,
    thick: float = 0.16,
    robot: str = "long",
    at: float = 2.5,
    name: str | None = None,
) -> SceneDraft:
    """A bar across the corridor between the two sensor heights (0.23 m and 0.60 m): neither LRF sees it, and
    the body runs into it. A real limit of the method (docs/method.md §2.4, §7.7); the simulator must show the
    collision."""
    obstacles = corridor_walls(width, -1.5, 7.5) + [box("bar", 0.1, width, thick, at, 0.0, z_min=z_min)]
    desc = (
        f"a bar across the corridor at {z_min:.2f}-{z_min + thick:.2f} m, between the sensor heights: invisible, "
        "the body hits it"
    )
    nm = name or f"invisible bar {z_min:.2f} m"
    return _draft("invisible", "invisible", nm, desc, "collided", robot, 6.0, obstacles)


def clutter(
    rng: random.Random,
    count: int = 6,
    width: float = 4.0,
    length: float = 7.0,
    robot: str = "long",
    lane: float = 1.9,
    name: str | None = None,
) -> SceneDraft:
    """A room with ``count`` boxes of mixed heights placed by ``rng``: tall boxes (0.9-1.2 m) keep out of a
    lane ``lane`` metres wide around the straight line to the goal; low boxes (0.25-0.4 m, under the arms)
    may reach into it up to 0.6-0.9 m from the line, where only the body has to clear them. With a lane of
    1.9 m or more the goal is reachable without a turn by the by_height model (the ``expect:`` is that
    prediction); the footprint model treats the low boxes as tall and detours or turns."""
    obstacles = corridor_walls(width, -1.5, length + 1.5)
    half = width / 2
    placed: list[tuple[float, float, float, float]] = []
    tries = 0
    while len(placed) < count and tries < 1000:
        tries += 1
        sx, sy = round(rng.uniform(0.3, 0.7), 2), round(rng.uniform(0.3, 0.7), 2)
        x = round(rng.uniform(1.2, length - 1.0), 2)
        side = rng.choice((-1.0, 1.0))
        tall = rng.random() < 0.5
        inner = rng.uniform(lane / 2, lane / 2 + 0.6) if tall else rng.uniform(0.6, 0.9)
        y = round(side * (inner + sy / 2), 2)
        if abs(y) + sy / 2 > half - 0.05:
            continue
        if any(abs(x - px) < (sx + psx) / 2 + 1.0 for px, py, psx, psy in placed):
            continue
        placed.append((x, y, sx, sy))
        height = rng.choice((0.9, 1.0, 1.2)) if tall else rng.choice((0.25, 0.3, 0.4))
        obstacles.append(box(f"{'tall' if tall else 'low'}_{len(placed)}", sx, sy, height, x, y))
    n_low = sum(1 for o in obstacles if o["name"].startswith("low_"))
    desc = (
        f"{width:.1f} m room with {len(placed)} boxes ({n_low} low, under the arms); tall ones keep out of a "
        f"{lane:.1f} m lane to the goal"
    )
    expect = "reached"
    nm = name or f"clutter {len(placed)} boxes"
    return _draft("clutter", "clutter", nm, desc, expect, robot, length, obstacles, max_time=45.0)


# ----------------------------------------------------------------------------------------------
# Drawing parameters (the generator). Bands avoid the thresholds of each family's rule.


def _pick(rng: random.Random, *bands: tuple[float, float]) -> float:
    lo, hi = rng.choice(bands)
    return round(rng.uniform(lo, hi), 2)


def draw_gap(rng: random.Random) -> SceneDraft:
    width = round(rng.uniform(2.2, 2.8), 2)
    tall = rng.random() < 0.7
    robot = rng.choice(("long", "long", "short"))
    if tall and robot == "long":
        gap_w = _pick(rng, (1.40, 1.60), (1.95, min(2.1, width - 0.3)), (0.9, 1.1))
    elif tall:
        gap_w = _pick(rng, (1.4, 1.8), (0.8, 1.0))
    else:
        gap_w = _pick(rng, (1.45, 1.7), (0.7, 0.9))
    gap_w = min(gap_w, width - 0.3)
    side = rng.choice(("left", "right"))
    return gap(width, gap_w, side, 0.8 if tall else 0.35, robot, at=round(rng.uniform(2.0, 3.5), 2))


def draw_narrow(rng: random.Random) -> SceneDraft:
    width = round(rng.uniform(2.3, 2.8), 2)
    robot = rng.choice(("long", "long", "short"))
    if robot == "long":
        narrow_w = _pick(rng, (1.4, 1.6), (1.95, 2.2), (0.9, 1.1))
    else:
        narrow_w = _pick(rng, (1.4, 1.8), (0.9, 1.1))
    return narrow(width, min(narrow_w, width - 0.2), round(rng.uniform(1.0, 2.5), 1), robot)


def draw_door(rng: random.Random) -> SceneDraft:
    width = round(rng.uniform(2.4, 3.0), 2)
    robot = rng.choice(("long", "long", "short"))
    if robot == "long":
        door_w = _pick(rng, (1.45, 1.65), (2.0, 2.2), (0.9, 1.1))
    else:
        door_w = _pick(rng, (1.4, 1.8), (0.9, 1.1))
    door_w = min(door_w, width - 0.2)
    offset = round(rng.uniform(-1, 1) * max(0.0, min(0.3, (width - door_w) / 2 - 0.05)), 2)
    return door(width, door_w, offset, robot)


def draw_low(rng: random.Random) -> SceneDraft:
    width = round(rng.uniform(2.4, 3.0), 2)
    if rng.random() < 0.5:
        gap_w = _pick(rng, (1.15, 1.45), (0.7, 0.9))
        return low_boxes(width, gap_w, rng.choice((0.25, 0.3, 0.35, 0.4)), rng.choice(("long", "short")))
    gap_w = _pick(rng, (1.45, 1.75), (0.8, 1.0))
    return low_slalom(
        width,
        min(gap_w, width - 0.5),
        rng.randint(2, 4),
        rng.choice((0.25, 0.3, 0.4)),
        rng.choice(("long", "short")),
        spacing=round(rng.uniform(1.4, 2.0), 2),
    )


def draw_shelf(rng: random.Random) -> SceneDraft:
    width = 2.3
    reach = _pick(rng, (0.7, 0.85), (0.2, 0.4), (1.15, 1.3))
    return shelf(width, reach, rng.choice(("left", "right")))


def draw_table(rng: random.Random) -> SceneDraft:
    kind = rng.choice(("under", "invisible"))
    if kind == "under":
        return table(2.6, round(rng.uniform(0.8, 0.9), 2), "low", legs_w=round(rng.uniform(1.9, 2.2), 2))
    return table(2.6, round(rng.uniform(0.66, 0.9), 2), "long", legs_w=round(rng.uniform(1.9, 2.2), 2))


def draw_mesh(rng: random.Random) -> SceneDraft:
    side = rng.choice(("left", "right"))
    if rng.random() < 0.5:
        corridor_w = round(rng.uniform(1.95, 2.05), 2)
        return mesh_shelf(corridor_w, side, at=round(rng.uniform(2.5, 3.5), 2), how="the robot turns to pass")
    corridor_w = round(rng.uniform(2.3, 2.7), 2)
    return mesh_shelf(corridor_w, side, at=round(rng.uniform(2.5, 3.5), 2), how="it passes facing the goal")


def draw_dead_end(rng: random.Random) -> SceneDraft:
    return dead_end(round(rng.uniform(2.0, 2.8), 2), round(rng.uniform(2.0, 3.5), 1))


def draw_invisible(rng: random.Random) -> SceneDraft:
    z_min = round(rng.uniform(0.27, 0.40), 2)
    return invisible_bar(round(rng.uniform(2.0, 2.8), 2), z_min, round(rng.uniform(0.05, 0.55 - z_min), 2))


def draw_clutter(rng: random.Random) -> SceneDraft:
    return clutter(rng, rng.randint(3, 7), round(rng.uniform(3.6, 4.4), 1), lane=round(rng.uniform(1.9, 2.2), 2))


FAMILIES: dict[str, Callable[[random.Random], SceneDraft]] = {
    "gap": draw_gap,
    "narrow": draw_narrow,
    "door": draw_door,
    "low": draw_low,
    "shelf": draw_shelf,
    "table": draw_table,
    "mesh": draw_mesh,
    "dead_end": draw_dead_end,
    "invisible": draw_invisible,
    "clutter": draw_clutter,
}


def generate(seed: int, count: int, families: list[str] | None = None) -> list[tuple[str, SceneDraft]]:
    """``count`` scenes drawn with ``random.Random(seed)``, cycling through the families; each with a file
    name. The same seed gives the same files, byte for byte."""
    chosen = families or list(FAMILIES)
    for family in chosen:
        if family not in FAMILIES:
            raise ValueError(f"unknown family {family!r} (known: {', '.join(FAMILIES)})")
    rng = random.Random(seed)
    out = []
    for i in range(count):
        family = chosen[i % len(chosen)]
        draft = FAMILIES[family](rng)
        draft.data["name"] = f"gen {seed}-{i:03d} {draft.data['name']}"
        draft.data["sim"]["seed"] = seed
        out.append((f"gen_{seed}_{i:03d}_{family}.yaml", draft))
    return out
