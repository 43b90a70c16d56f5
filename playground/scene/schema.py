"""The scene file's schema: one table per section, with each field's kind, default and check.

These tables are the one statement of the file's defaults in file units (degrees where a key ends in
``_deg``); the dataclasses in :mod:`playground.specs` hold the same defaults in SI units, and
``tests/test_scene_errors.py`` fails when the two, or docs/scene-format.md, disagree.
"""

from __future__ import annotations

from ..specs import MODEL_MODES, MOVER_MODES
from .fields import Field as F
from .fields import in_range, non_negative, one_of, positive

POSE = {"x": F("number", required=True), "y": F("number", required=True), "yaw_deg": F("number", 0.0)}
GOAL = {"x": F("number", required=True), "y": F("number", required=True)}
BODY = {"radius": F("number", 0.3, positive), "height": F("number", 1.2, positive)}
ARMS = {
    "angle_deg": F("number", 0.0, in_range(-90.0, 90.0)),
    "length": F("number", 0.35, positive),
    "shoulder_x": F("number", 0.0),
    "shoulder_y": F("number", 0.22, non_negative),
    "height": F("number", 0.60, positive),
    "thickness": F("number", 0.06, positive),
}
BAGGAGE = {
    "length": F("number", None, positive),
    "depth": F("number", 0.2, positive),
    "z_min": F("number", 0.5, non_negative),
    "z_max": F("number", 0.75, positive),
}
CIRCLE = {
    "x": F("number", required=True),
    "y": F("number", required=True),
    "r": F("number", required=True, check=positive),
    "z_min": F("number", 0.0, non_negative),
    "z_max": F("number", required=True, check=positive),
}
LIMITS = {
    "v_max": F("number", 0.5, positive),
    "v_min": F("number", 0.0, non_negative),
    "omega_max": F("number", 1.0, positive),
    "omega_min": F("number", 0.0, non_negative),
    "accel_max": F("number", 1.0, non_negative),
    "alpha_max": F("number", 2.0, non_negative),
}
ROBOT_ORDER = ("start", "goal", "waypoints", "body", "arms", "baggage", "circles", "limits")
ROBOT_KEYS = set(ROBOT_ORDER)
SENSOR = {
    "name": F("str", required=True),
    "height": F("number", required=True, check=positive),
    "range": F("number", 4.0, positive),
    "fov_deg": F("number", 240.0, in_range(1.0, 360.0)),
    "resolution_deg": F("number", 0.5, in_range(0.01, 45.0)),
    "noise_std": F("number", 0.0, non_negative),
}
CONTROLLER = {
    "model": F("str", "by_height", one_of(*MODEL_MODES)),
    "d_s": F("number", 0.2, non_negative),
    "d_r": F("number", 0.2, non_negative),
    "eta": F("number", 0.3, lambda v: None if 0 <= v < 1 else f"expected 0 <= eta < 1 (eq. 2), got {v:g}"),
    "epsilon": F("number", 0.5, positive),
    "zeta_deg": F("number", 10.0, in_range(0.0, 90.0)),
    "influence": F("number", 2.0, positive),
    "lookahead": F("number", 2.0, positive),
    "grid_deg": F(
        "number",
        1.0,
        lambda v: (
            None
            if v > 0 and abs(360.0 / v - round(360.0 / v)) < 1e-9 and v <= 10
            else f"expected a step in degrees that divides 360 (at most 10), got {v:g}"
        ),
    ),
    "rot_goal": F("str", "goal", one_of("goal", "travel")),
    "turn_horizon": F("number", 0.5, non_negative),
    "turn_clearance": F("number", None, non_negative),
    "tie_tolerance": F("number", 0.05, in_range(0.0, 1.0)),
    "travel_tie_tolerance": F("number", 0.0, in_range(0.0, 1.0)),
    "memory": F("number", 2.0, in_range(0.0, 60.0)),
    "memory_travel": F("number", 1.0, in_range(0.0, 100.0)),
    "memory_spacing": F("number", 0.03, in_range(0.0, 0.5)),
    "motion_window": F("number", 0.25, in_range(0.0, 5.0)),
    "motion_tolerance": F("number", 0.05, positive),
    "motion_spread": F("number", 0.5, non_negative),
    "travel_hold": F("number", 0.15, in_range(0.0, 1.0)),
    "travel_hold_deg": F("number", 45.0, in_range(1.0, 90.0)),
    "reverse_penalty": F("number", 0.3, in_range(0.0, 1.0)),
    "fov_margin_deg": F("number", 20.0, in_range(0.0, 90.0)),
    "stuck_window": F("number", 4.0, in_range(0.0, 60.0)),
    "stuck_progress": F("number", 0.25, non_negative),
    "recovery": F("number", 6.0, in_range(0.0, 60.0)),
}
SIM = {
    "dt": F("number", 0.05, in_range(1e-4, 1.0)),
    "max_time": F("number", 90.0, positive),
    "goal_tolerance": F("number", 0.1, positive),
    "waypoint_tolerance": F("number", 0.3, positive),
    "seed": F("int", 0, non_negative),
}
OBSTACLE = {
    "name": F("str", required=True),
    "x": F("number", required=True),
    "y": F("number", required=True),
    "yaw_deg": F("number", 0.0),
    "z_min": F("number", 0.0, non_negative),
    "mesh": F("str", None),
    "polygons": F("str", None),
    "scale": F("number", 1.0, positive),
    "height": F("number", None, positive),
}
#: the keys whose value is a list (checked by the obstacle parser, not by the table): each kind's shape
OBSTACLE_SHAPES = {
    "box": "[sx, sy, sz]",
    "cylinder": "[radius, height]",
    "polygon": "[[x, y], ...]",
    "holes": "[[[x, y], ...], ...]",
}
MOVER = {
    "name": F("str", required=True),
    "speed": F("number", 1.0, non_negative),
    "radius": F("number", 0.25, positive),
    "height": F("number", 1.7, positive),
    "mode": F("str", "once", one_of(*MOVER_MODES)),
    "start_delay": F("number", 0.0, non_negative),
    "seed": F("int", 0, non_negative),
    "turn_every": F("number", 2.0, positive),
}
#: a mover's lists (checked by the mover parser): its waypoints, or the box of a random walk
MOVER_SHAPES = {"path": "[[x, y], ...]", "region": "[x_min, y_min, x_max, y_max]"}
TOP_ORDER = ("name", "description", "expect", "robot", "sensors", "controller", "sim", "obstacles", "movers")
TOP_KEYS = set(TOP_ORDER)
