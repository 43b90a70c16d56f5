"""The fuzzy potential method, one equation a function (paper §3, SPEC §5–§6).

Every potential membership function (PMF) is an array of grades in [0, 1] over a fixed grid of
directions φ_k = -π + kΔ (robot frame, counter-clockwise). Logical product is the pointwise minimum.
All functions here are pure and vectorised; :mod:`playground.controller` strings them together.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap(angle_rad):
    """Wrap to [-π, π)."""
    return (np.asarray(angle_rad) + math.pi) % TWO_PI - math.pi


def direction_grid(grid_rad: float) -> np.ndarray:
    """φ_k = -π + kΔ, k = 0 … K-1 (SPEC §1)."""
    k = int(round(TWO_PI / grid_rad))
    return -math.pi + np.arange(k) * (TWO_PI / k)


# ---------------------------------------------------------------------------------------------
# Translational motion (paper §3.1)


def goal_heights(distance_m: float, epsilon: float, eta: float) -> tuple[float, float]:
    """Eqs. (1)–(2): the triangle's top g_a = min(1, D/ε) and foot g_b = η·g_a."""
    g_a = min(1.0, distance_m / epsilon)
    return g_a, eta * g_a


def mu_goal(phi_rad: np.ndarray, phi_goal_rad: float, distance_m: float, epsilon: float, eta: float) -> np.ndarray:
    """Goal PMF tμ_g (eqs. 1–2): g_a at φ_g falling linearly to g_b opposite it."""
    g_a, g_b = goal_heights(distance_m, epsilon, eta)
    return g_a - (g_a - g_b) * np.abs(wrap(phi_rad - phi_goal_rad)) / math.pi


def obstacle_depth(clearance_m: np.ndarray, d_s: float, influence_m: float) -> np.ndarray:
    """Depth of a point's notch, a(p) = clip((d_inf − e)/(d_inf − d_s), 0, 1) (SPEC §5)."""
    return np.clip((influence_m - clearance_m) / (influence_m - d_s), 0.0, 1.0)


def notch_intervals(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray, d_s: float,
                    influence_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every (point, circle) pair that matters: the blocked directions' centre β and half-width w, and
    the point's depth a(p). A circle moving along φ comes within d_s of p iff |wrap(φ − β)| ≤ w with
    w = asin(min(1, (r_c + d_s)/ρ)) (SPEC §5)."""
    if len(points_m) == 0 or len(radii_m) == 0:
        e = np.empty(0)
        return e, e, e
    q = points_m[:, None, :] - centres_m[None, :, :]  # (P, C, 2)
    rho = np.hypot(q[..., 0], q[..., 1])
    clearance = np.min(rho - radii_m, axis=1)  # e(p): the model's clearance to p
    depth = obstacle_depth(clearance, d_s, influence_m)
    keep = depth > 0
    if not np.any(keep):
        e = np.empty(0)
        return e, e, e
    q, rho = q[keep], rho[keep]
    beta = np.arctan2(q[..., 1], q[..., 0])
    with np.errstate(divide="ignore"):
        w = np.arcsin(np.minimum(1.0, (radii_m + d_s) / rho))
    a = np.broadcast_to(depth[keep][:, None], rho.shape)
    return beta.ravel(), w.ravel(), a.ravel()


def paint_max(lo: np.ndarray, hi: np.ndarray, value: np.ndarray, k: int) -> np.ndarray:
    """max of ``value`` over all intervals [lo, hi] of bins covering each bin, on a circle of k bins.

    ``lo``/``hi`` are unwrapped bin indices in [-k, 2k) with hi - lo < k. A sparse table makes this exact
    in O(intervals + k log k): each interval is the union of two blocks of length 2^j, marked on level j,
    then every level is pushed down onto the one below.
    """
    out_len = 3 * k
    if len(lo) == 0:
        return np.zeros(k)
    length = hi - lo + 1
    level = np.frexp(length)[1] - 1  # floor(log2(length))
    top = int(level.max())
    table = np.zeros((top + 1, out_len))
    flat = table.reshape(-1)
    base = level * out_len + k
    np.maximum.at(flat, base + lo, value)
    np.maximum.at(flat, base + hi - (1 << level) + 1, value)
    for lev in range(top, 0, -1):
        half = 1 << (lev - 1)
        np.maximum(table[lev - 1], table[lev], out=table[lev - 1])
        np.maximum(table[lev - 1, half:], table[lev, :-half], out=table[lev - 1, half:])
    return table[0].reshape(3, k).max(axis=0)


def mu_obstacle(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray, phi_rad: np.ndarray,
                fov_rad: float, d_s: float, influence_m: float) -> np.ndarray:
    """Obstacle PMF tμ_o^{hi} at one height: min over points of 1 − a(p)·Blocked(p, φ) (SPEC §5); 0 outside
    the field of view (what the robot cannot see is not free)."""
    k = len(phi_rad)
    step = TWO_PI / k
    beta, w, a = notch_intervals(points_m, centres_m, radii_m, d_s, influence_m)
    mu = np.ones(k)
    if len(beta):
        lo = np.ceil((beta - w + math.pi) / step - 1e-9).astype(np.int64)
        hi = np.floor((beta + w + math.pi) / step + 1e-9).astype(np.int64)
        ok = hi >= lo
        mu -= paint_max(lo[ok], np.minimum(hi[ok], lo[ok] + k - 1), a[ok], k)
    if fov_rad < TWO_PI - 1e-9:
        mu[np.abs(phi_rad) > fov_rad / 2 + 1e-9] = 0.0
    return mu


def integrate(pmfs: list[np.ndarray]) -> np.ndarray:
    """Eq. (3): logical product (pointwise minimum) of the PMFs of all heights."""
    return np.minimum.reduce(pmfs) if len(pmfs) > 1 else pmfs[0].copy()


def defuzzify_translation(mu_mix: np.ndarray, phi_rad: np.ndarray, phi_goal_rad: float, v_max: float,
                          v_min: float) -> tuple[float, float, int]:
    """φ_out = argmax tμ_mix (ties: closest to φ_g) and eq. (4) v_out = tμ_mix(φ_out)(v_max − v_min) + v_min."""
    best = mu_mix.max()
    cand = np.flatnonzero(mu_mix >= best - 1e-12)
    k = int(cand[np.argmin(np.abs(wrap(phi_rad[cand] - phi_goal_rad)))])
    return float(phi_rad[k]), float(mu_mix[k] * (v_max - v_min) + v_min), k


# ---------------------------------------------------------------------------------------------
# Rotational motion (paper §3.2)


def movable_width(points_m: np.ndarray, phi_goal_rad: float, lookahead_m: float,
                  range_m: float) -> tuple[float, float, float]:
    """L_a^{hi}: the width of the gap around the path ahead (SPEC §6). Returns (L_a, left, right): the nearest
    lateral distance of hit points with along-track s in (0, lookahead] on each side (α where none)."""
    if len(points_m):
        c, s = math.cos(phi_goal_rad), math.sin(phi_goal_rad)
        along = points_m[:, 0] * c + points_m[:, 1] * s
        lateral = -points_m[:, 0] * s + points_m[:, 1] * c
        ahead = (along > 0) & (along <= lookahead_m)
        lat = lateral[ahead]
        pos, neg = lat[lat > 0], -lat[lat < 0]
        left = float(pos.min()) if len(pos) else range_m
        right = float(neg.min()) if len(neg) else range_m
    else:
        left = right = range_m
    return left + right, left, right


def robot_width(centres_m: np.ndarray, radii_m: np.ndarray, psi_rad: np.ndarray, phi_goal_rad: float) -> np.ndarray:
    """L_r^{hi}(ψ): the model's extent across the goal direction when its front is turned to ψ (SPEC §6),
    max_c(n·R(ψ)o_c + r_c) − min_c(n·R(ψ)o_c − r_c), n the unit normal of φ_g."""
    psi = np.atleast_1d(psi_rad)
    nx, ny = -math.sin(phi_goal_rad), math.cos(phi_goal_rad)
    a = nx * centres_m[:, 0] + ny * centres_m[:, 1]  # n·o
    b = ny * centres_m[:, 0] - nx * centres_m[:, 1]  # n·(R(90°)o)
    proj = np.cos(psi)[:, None] * a + np.sin(psi)[:, None] * b  # (K, C)
    return np.max(proj + radii_m, axis=1) - np.min(proj - radii_m, axis=1)


def needs_rotation(movable_width_m: float, robot_width_goal_m: float, d_s: float, d_r: float) -> bool:
    """Eq. (5): facing the goal, the robot would not keep d_s: L_a < L_r(φ_g) + 2 d_s + d_r."""
    return movable_width_m < robot_width_goal_m + 2.0 * d_s + d_r


def mu_obstacle_rot(movable_width_m: float, robot_width_m: np.ndarray, d_s: float, d_r: float) -> np.ndarray:
    """Eq. (6): rμ_o^{hi}(ψ) = μ_e − μ_r = clip((L_a − L_r(ψ) − 2 d_s)/d_r, 0, 1) (a step when d_r = 0)."""
    room = movable_width_m - robot_width_m - 2.0 * d_s
    if d_r <= 0:
        return (room >= 0).astype(float)
    return np.clip(room / d_r, 0.0, 1.0)


def orientation_score(mu_mix: np.ndarray, zeta_rad: float) -> np.ndarray:
    """Eq. (7): h(ψ) = ∫_{ψ−ζ}^{ψ+ζ} rμ_mix, a circular box filter of half-width ζ over the grid."""
    k = len(mu_mix)
    step = TWO_PI / k
    n = int(round(zeta_rad / step))
    if n == 0:
        return mu_mix * step
    ext = np.concatenate([mu_mix[-n:], mu_mix, mu_mix[:n]])
    c = np.concatenate([[0.0], np.cumsum(ext)])
    return (c[2 * n + 1:] - c[: k]) * step


def angular_speed(psi_ori_rad: float, omega_max: float, omega_min: float, grid_rad: float) -> float:
    """Eq. (8): ω = sign(ψ_ori)(|ψ_ori|/π (ω_max − ω_min) + ω_min); 0 within half a grid step."""
    if abs(psi_ori_rad) < grid_rad / 2:
        return 0.0
    return math.copysign(abs(psi_ori_rad) / math.pi * (omega_max - omega_min) + omega_min, psi_ori_rad)


def turn_clearance(centres_m: np.ndarray, radii_m: np.ndarray, points_m: np.ndarray,
                   angles_rad: np.ndarray) -> np.ndarray:
    """Clearance of the model turned in place by each angle to a set of points: min_{c,p}|p − R(θ)o_c| − r_c."""
    if len(points_m) == 0 or len(radii_m) == 0:
        return np.full(len(angles_rad), np.inf)
    c, s = np.cos(angles_rad)[:, None], np.sin(angles_rad)[:, None]
    ox = c * centres_m[:, 0] - s * centres_m[:, 1]  # (N, C)
    oy = s * centres_m[:, 0] + c * centres_m[:, 1]
    dx = points_m[None, None, :, 0] - ox[:, :, None]
    dy = points_m[None, None, :, 1] - oy[:, :, None]
    return np.min(np.hypot(dx, dy) - radii_m[None, :, None], axis=(1, 2))


def turn_limit_factor(centres_m: np.ndarray, radii_m: np.ndarray, points_m: np.ndarray, sweep_rad: float,
                      clearance_m: float, step_rad: float = math.radians(1.0)) -> float:
    """SPEC §6, safe turning: the share of ``sweep_rad`` the model can turn before its clearance to the
    points falls below ``clearance_m`` (or below what it has now, if that is less). 1 = no limit."""
    if sweep_rad == 0 or len(points_m) == 0 or len(radii_m) == 0:
        return 1.0
    reach = float(np.max(np.hypot(centres_m[:, 0], centres_m[:, 1]) + radii_m)) + clearance_m
    near = points_m[np.hypot(points_m[:, 0], points_m[:, 1]) <= reach]
    if len(near) == 0:
        return 1.0
    n = max(1, int(math.ceil(abs(sweep_rad) / step_rad)))
    angles = sweep_rad * np.arange(n + 1) / n
    clear = turn_clearance(centres_m, radii_m, near, angles)
    floor = min(clearance_m, float(clear[0]))
    bad = np.flatnonzero(clear[1:] < floor)
    return 1.0 if len(bad) == 0 else float(bad[0]) / n
