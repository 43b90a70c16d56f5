"""The live PMF panels: step record → uPlot data arrays, series styles and text readouts.

Everything here is a pure function of the core's records (:class:`ControlRecord`, :class:`StepRecord`):
the panels plot exactly the arrays the controller produced, in degrees, and recompute nothing.
The viser widgets that show these live in :mod:`playground.web.controls`; this module does not import viser,
so the data path is testable without a server.
"""

from __future__ import annotations

import math

import numpy as np

from ..angles import wrap
from ..controller import ControlRecord

#: one colour per sensor height, in scene order; the 3-D rays and the panel series use the same ones
SENSOR_RGB = ((230, 120, 20), (30, 110, 220), (40, 160, 70), (150, 60, 190), (200, 40, 120), (20, 160, 170))
GOAL_RGB = (20, 150, 60)
MIX_RGB = (215, 30, 40)
OBSTACLE_RGB = (60, 60, 60)
H_RGB = (120, 60, 170)

#: the marker series is drawn from far below the visible range to just above it: a vertical line
MARK_LOW, MARK_HIGH = -10.0, 1.08
Y_RANGE = (0.0, 1.08)
DEG_SPLITS = (-180.0, -135.0, -90.0, -45.0, 0.0, 45.0, 90.0, 135.0, 180.0)


SENSOR_COLOUR_NAMES = ("orange", "blue", "green", "purple", "magenta", "teal")


def sensor_colour_name(i: int) -> str:
    return SENSOR_COLOUR_NAMES[i % len(SENSOR_COLOUR_NAMES)]


def sensor_rgb(i: int) -> tuple[int, int, int]:
    return SENSOR_RGB[i % len(SENSOR_RGB)]


def css(rgb: tuple[int, int, int]) -> str:
    return f"rgb({rgb[0]},{rgb[1]},{rgb[2]})"


def sensor_names(rec: ControlRecord, names: list[str] | None = None) -> list[str]:
    names = names or [f"h{i + 1}" for i in range(len(rec.heights_m))]
    return [f"{n} {h:.2f} m" for n, h in zip(names, rec.heights_m)]


def phi_deg(rec: ControlRecord) -> np.ndarray:
    return np.degrees(rec.phi_rad)


def marker(rec: ControlRecord, angle_rad: float) -> np.ndarray:
    """A series that is a vertical line at the grid bin nearest ``angle_rad`` (φ_out, ψ_ori)."""
    m = np.full(len(rec.phi_rad), MARK_LOW)
    d = np.abs(wrap(rec.phi_rad - angle_rad))
    m[int(np.argmin(d))] = MARK_HIGH
    return m


def translational_data(rec: ControlRecord) -> tuple[np.ndarray, ...]:
    """(φ [deg], tμ_o^{h1} … tμ_o^{hH}, tμ_o, tμ_g, tμ_mix, φ_out marker)."""
    return (
        phi_deg(rec),
        *[np.asarray(row, dtype=float) for row in rec.mu_obstacle_h],
        np.asarray(rec.mu_obstacle, dtype=float),
        np.asarray(rec.mu_goal, dtype=float),
        np.asarray(rec.mu_mix, dtype=float),
        marker(rec, rec.phi_out_rad),
    )


def orientation_score_norm(rec: ControlRecord, zeta_rad: float) -> np.ndarray:
    """h(ψ) of eq. (7) over its largest possible value (the window width 2ζ, as the grid discretises it):
    the mean grade of rμ_mix in the window, so it shares the 0–1 axis with the PMFs."""
    k = len(rec.phi_rad)
    step = 2 * math.pi / k
    n = int(round(zeta_rad / step))
    return np.asarray(rec.h, dtype=float) / ((2 * n + 1) * step)


def rotational_data(rec: ControlRecord, zeta_rad: float) -> tuple[np.ndarray, ...]:
    """(ψ [deg], rμ_o^{h1} … rμ_o^{hH}, rμ_g, rμ_mix, h(ψ)/2ζ, ψ_ori marker)."""
    return (
        phi_deg(rec),
        *[np.asarray(row, dtype=float) for row in rec.rot_mu_obstacle_h],
        np.asarray(rec.rot_mu_goal, dtype=float),
        np.asarray(rec.rot_mu_mix, dtype=float),
        orientation_score_norm(rec, zeta_rad),
        marker(rec, rec.psi_ori_rad),
    )


def translational_series(labels: list[str]) -> tuple[dict, ...]:
    s = [{"label": "φ [deg]"}]
    for i, lab in enumerate(labels):
        s.append({"label": f"tμo {lab}", "stroke": css(sensor_rgb(i)), "width": 1.5, "dash": (5.0, 3.0)})
    s += [
        {"label": "tμo (eq. 3)", "stroke": css(OBSTACLE_RGB), "width": 1.5},
        {"label": "tμg", "stroke": css(GOAL_RGB), "width": 1.5},
        {"label": "tμmix", "stroke": css(MIX_RGB), "width": 2.5},
        {"label": "φout", "stroke": css(MIX_RGB), "width": 1.0, "dash": (2.0, 2.0)},
    ]
    return tuple(s)


def rotational_series(labels: list[str]) -> tuple[dict, ...]:
    s = [{"label": "ψ [deg]"}]
    for i, lab in enumerate(labels):
        s.append({"label": f"rμo {lab}", "stroke": css(sensor_rgb(i)), "width": 1.5, "dash": (5.0, 3.0)})
    s += [
        {"label": "rμg", "stroke": css(GOAL_RGB), "width": 1.5},
        {"label": "rμmix", "stroke": css(MIX_RGB), "width": 2.5},
        {"label": "h(ψ)/2ζ", "stroke": css(H_RGB), "width": 1.5},
        {"label": "ψori", "stroke": css(H_RGB), "width": 1.0, "dash": (2.0, 2.0)},
    ]
    return tuple(s)


def pmf_axes(x_label: str) -> tuple[dict, ...]:
    return (
        {"label": x_label, "splits": DEG_SPLITS, "size": 36, "labelSize": 14},
        {"label": "grade", "size": 40, "labelSize": 14},
    )


def pmf_scales() -> dict:
    return {"x": {"time": False, "range": (-180.0, 180.0)}, "y": {"range": Y_RANGE}}


# ---- the yaw history (paper Fig. 7)


#: the cursor series of the yaw panel: far below the visible range but at the step on show, far above it
CURSOR_LOW, CURSOR_HIGH = -1000.0, 1000.0
CURSOR_RGB = (90, 90, 90)


def cursor(n: int, index: int | None) -> np.ndarray:
    """A series that is a vertical line at ``index`` (the step on show) on an axis of n points."""
    c = np.full(n, CURSOR_LOW)
    if index is not None and n:
        c[max(0, min(index, n - 1))] = CURSOR_HIGH
    return c


def yaw_data(
    t_s: list[float], yaw_rad: list[float], bearing_rad: list[float], cursor_index: int | None = None
) -> tuple[np.ndarray, ...]:
    """(t [s], yaw [deg], goal bearing [deg], the step-on-show cursor); a single point at t = 0 if the episode
    has not started. The cursor stands at the record of the step that led to the step on show."""
    if not t_s:
        return (np.zeros(1), np.zeros(1), np.zeros(1), cursor(1, None))
    return (
        np.asarray(t_s, dtype=float),
        np.degrees(np.asarray(yaw_rad, dtype=float)),
        np.degrees(np.asarray(bearing_rad, dtype=float)),
        cursor(len(t_s), cursor_index),
    )


def yaw_series(runs: list[str] | None = None) -> tuple[dict, ...]:
    """One yaw series (and the goal bearing), or with ``runs`` (Compare models) one per run in its colour."""
    cur = {"label": "shown step", "stroke": css(CURSOR_RGB), "width": 1.0, "dash": (3.0, 3.0)}
    if runs:
        return (
            {"label": "t [s]"},
            *[{"label": f"yaw {m} [deg]", "stroke": css(run_rgb(m)), "width": 2.0} for m in runs],
            cur,
        )
    return (
        {"label": "t [s]"},
        {"label": "yaw [deg]", "stroke": css(MIX_RGB), "width": 2.0},
        {"label": "goal bearing [deg]", "stroke": css(GOAL_RGB), "width": 1.0, "dash": (4.0, 3.0)},
        cur,
    )


def compare_yaw_data(runs, dt: float, cursor_index: int | None) -> tuple[np.ndarray, ...]:
    """(t [s], yaw of every run [deg], the cursor) over the longest run; a run that ended earlier keeps its
    last yaw (it stands still)."""
    n = max([len(r.yaw) for r in runs] + [1])
    t = np.arange(n, dtype=float) * dt
    cols = []
    for r in runs:
        y = np.degrees(np.asarray(r.yaw, dtype=float)) if r.yaw else np.degrees(np.array([r.pose[2]]))
        cols.append(np.concatenate([y, np.full(n - len(y), y[-1])]) if len(y) < n else y[:n])
    return (t, *cols, cursor(n, cursor_index))


# ---- Compare models

RUN_RGB = {"circle": (200, 40, 140), "footprint": (0, 150, 160), "by_height": (150, 90, 30)}
RUN_COLOUR_NAMES = {"circle": "magenta", "footprint": "teal", "by_height": "brown"}


def run_rgb(model: str) -> tuple[int, int, int]:
    return RUN_RGB.get(model, (90, 90, 90))


def compare_markdown(runs) -> str:
    """The live table of Compare models: per run its colour, status, time, path length, min clearance and
    total |Δyaw| (playground.metrics, up to the step on show)."""
    rows = [
        "| run | status | t [s] | path [m] | min clear. [m] | Σ&#124;Δyaw&#124; [°] |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in runs:
        m = r.metrics
        status = m["status"] + (f" ({m['collided_with']})" if m.get("collided_with") else "")
        rows.append(
            f"| **{r.model}** ({RUN_COLOUR_NAMES.get(r.model, 'grey')}) | {status} | {m['time_s']:.2f} | "
            f"{m['path_length_m']:.2f} | {m['min_clearance_m']:.3f} | {m['total_abs_dyaw_deg']:.0f} |"
        )
    return "\n".join(rows)


def yaw_axes() -> tuple[dict, ...]:
    return (
        {"label": "time [s]", "size": 36, "labelSize": 14},
        {"label": "yaw [deg]", "splits": (-180.0, -90.0, 0.0, 90.0, 180.0), "size": 44, "labelSize": 14},
    )


def yaw_scales() -> dict:
    return {"x": {"time": False}, "y": {"range": (-180.0, 180.0)}}


# ---- text readouts


def readout_markdown(rec: ControlRecord | None, names: list[str]) -> str:
    """L_a^{hi}, L_r^{hi} and the eq. (5) decision per height; v, φ_out, ω, ψ_ori."""
    if rec is None:
        return "_no step yet_"
    rows = ["| height | L_a [m] | L_r [m] | eq. (5) |", "|---|---:|---:|---|"]
    for i, h in enumerate(rec.heights_m):
        need = bool(rec.rotation_needed_h[i])
        rows.append(
            f"| {names[i] if i < len(names) else 'h'} {h:.2f} m | {rec.movable_width_h[i]:.2f} | "
            f"{rec.robot_width_h[i]:.2f} | {'**rotate**' if need else 'no rotation'} |"
        )
    limited = f" (turn limit ×{rec.turn_factor:.2f})" if rec.turn_limited else ""
    rows.append("")
    rows.append(
        f"v = **{rec.v:.3f} m/s** toward φ_out = {math.degrees(rec.phi_out_rad):.0f}°, "
        f"ω = **{rec.omega:+.3f} rad/s**{limited}, ψ_ori = {math.degrees(rec.psi_ori_rad):+.0f}°"
    )
    return "\n".join(rows)


STATUS_TEXT = {
    "running": "Running",
    "reached": "Reached the goal",
    "collided": "COLLIDED",
    "timeout": "Timed out (did not reach the goal)",
}


def status_markdown(
    status: str,
    t_s: float,
    clearance_m: float,
    min_clearance_m: float,
    nearest_part: str | None,
    nearest_obstacle: str | None,
    playing: bool,
    speed: float,
) -> str:
    """The episode's outcome in plain words, with time and clearance."""
    if status == "collided":
        head = f"**COLLIDED**: {nearest_part or 'robot'} hit **{nearest_obstacle or '?'}**"
    elif status == "reached":
        head = "**Reached the goal**"
    elif status == "timeout":
        head = "**Timed out**: the goal was not reached"
    else:
        head = f"**Running** ({'playing' if playing else 'paused'}, x{speed:g})"
    near = f" to {nearest_obstacle}" if nearest_obstacle else ""
    c = f"{clearance_m:.3f} m" if math.isfinite(clearance_m) else "∞"
    mc = f"{min_clearance_m:.3f} m" if math.isfinite(min_clearance_m) else "∞"
    return f"{head}  \nt = {t_s:.2f} s · clearance {c}{near} · min {mc}"
