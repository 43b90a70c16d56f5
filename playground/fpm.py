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
                    influence_m: float, valid: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For every (point, circle) pair that matters, on a batch of heights: the blocked directions' centre β
    and half-width w, the point's depth a(p), and the height index. A circle moving along φ comes within
    d_s of p iff |wrap(φ − β)| ≤ w, w = asin(min(1, (r_c + d_s)/ρ)) (SPEC §5).

    ``points_m`` (H, P, 2), ``centres_m`` (H, C, 2), ``radii_m`` (H, C); pad unused points far away
    (they get depth 0) and unused circles with a copy of a real one, marked False in ``valid`` (H, C)."""
    # layout (H, C, P): the long axis last, so the reduction over circles runs on contiguous rows
    dx = points_m[..., 0][:, None, :] - centres_m[..., 0][:, :, None]
    dy = points_m[..., 1][:, None, :] - centres_m[..., 1][:, :, None]
    rho = np.sqrt(dx * dx + dy * dy)
    clearance = np.min(rho - radii_m[:, :, None], axis=1)  # e(p): the model's clearance to p, (H, P)
    depth = obstacle_depth(clearance, d_s, influence_m)
    mask = (depth > 0)[:, None, :]
    mask = mask & valid[:, :, None] if valid is not None else mask & np.ones(radii_m.shape, bool)[:, :, None]
    hh, cc, pp = np.nonzero(mask)
    dx, dy, rho = dx[hh, cc, pp], dy[hh, cc, pp], rho[hh, cc, pp]
    beta = np.arctan2(dy, dx)
    w = np.arcsin(np.minimum(1.0, (radii_m[hh, cc] + d_s) / rho))
    a = depth[hh, pp]
    row = hh
    return beta, w, a, row


def paint_max(lo: np.ndarray, hi: np.ndarray, value: np.ndarray, k: int, row: np.ndarray | None = None,
              n_rows: int = 1) -> np.ndarray:
    """(n_rows, k): per row, the max of ``value`` over all intervals [lo, hi] of bins covering each bin, on a
    circle of k bins.

    ``lo``/``hi`` are unwrapped bin indices in [-k, 2k) with hi - lo < k. A sparse table makes this exact
    in O(intervals + k log k): each interval is the union of two blocks of length 2^j, marked on level j,
    then every level is pushed down onto the one below.
    """
    out_len = 3 * k
    if len(lo) == 0:
        return np.zeros((n_rows, k))
    row = np.zeros(len(lo), dtype=np.int64) if row is None else row
    length = hi - lo + 1
    level = np.frexp(length)[1] - 1  # floor(log2(length))
    n_lev = int(level.max()) + 1
    table = np.zeros((n_rows, n_lev, out_len))
    flat = table.reshape(-1)
    base = (row * n_lev + level) * out_len + k
    np.maximum.at(flat, base + lo, value)
    np.maximum.at(flat, base + hi - (1 << level) + 1, value)
    for lev in range(n_lev - 1, 0, -1):
        half = 1 << (lev - 1)
        below, this = table[:, lev - 1], table[:, lev]
        np.maximum(below, this, out=below)
        np.maximum(below[:, half:], this[:, :-half], out=below[:, half:])
    return table[:, 0].reshape(n_rows, 3, k).max(axis=1)


def pad_points(points: list[np.ndarray], within_m: float = math.inf) -> np.ndarray:
    """Stack per-height point sets into (H, P_max, 2), padding with points far beyond any influence.
    Points at ``within_m`` or farther from the robot centre are left out (pass d_inf + the model's reach:
    such a point's clearance e is at least d_inf, so its notch has depth 0)."""
    if math.isfinite(within_m):
        lim = within_m * within_m
        points = [p[p[:, 0] ** 2 + p[:, 1] ** 2 < lim] for p in points]
    n = max(1, max(len(p) for p in points))
    out = np.full((len(points), n, 2), 1e9)
    for i, p in enumerate(points):
        out[i, : len(p)] = p
    return out


def pad_circles(centres: list[np.ndarray], radii: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stack per-height circle sets into (H, C_max, 2) and (H, C_max), padding with copies of the first
    (which change no clearance), and the mask of real circles (H, C_max)."""
    n = max(1, max(len(r) for r in radii))
    xy = np.empty((len(radii), n, 2))
    r = np.empty((len(radii), n))
    valid = np.zeros((len(radii), n), dtype=bool)
    for i, (c, rr) in enumerate(zip(centres, radii)):
        valid[i, : len(rr)] = True
        if len(rr) == 0:  # no model at this height: nothing there to block
            c, rr = np.zeros((1, 2)), np.array([-1e12])
            valid[i] = False
        xy[i], r[i] = c[np.arange(n) % len(rr)], rr[np.arange(n) % len(rr)]
    return xy, r, valid


def mu_obstacle_heights(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray, valid: np.ndarray,
                        phi_rad: np.ndarray, outside_fov: np.ndarray, d_s: float, influence_m: float) -> np.ndarray:
    """Obstacle PMFs tμ_o^{hi} of a batch of heights (H, K): min over points of 1 − a(p)·Blocked(p, φ)
    (SPEC §5); 0 where ``outside_fov`` (H, K) (what the robot cannot see is not free)."""
    k = len(phi_rad)
    n_h = points_m.shape[0]
    step = TWO_PI / k
    beta, w, a, row = notch_intervals(points_m, centres_m, radii_m, d_s, influence_m, valid)
    centre = (beta + math.pi) * (1.0 / step)
    half = w * (1.0 / step)
    lo = np.ceil(centre - half - 1e-9).astype(np.int64)
    hi = np.floor(centre + half + 1e-9).astype(np.int64)
    ok = hi >= lo
    mu = 1.0 - paint_max(lo[ok], np.minimum(hi[ok], lo[ok] + k - 1), a[ok], k, row[ok], n_h)
    mu[outside_fov] = 0.0
    return mu


def fov_mask(phi_rad: np.ndarray, fov_rad: float) -> np.ndarray:
    """Directions outside a sensor's field of view ±fov/2."""
    if fov_rad >= TWO_PI - 1e-9:
        return np.zeros(len(phi_rad), dtype=bool)
    return np.abs(phi_rad) > fov_rad / 2 + 1e-9


def mu_obstacle(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray, phi_rad: np.ndarray,
                fov_rad: float, d_s: float, influence_m: float) -> np.ndarray:
    """Obstacle PMF tμ_o^{hi} at one height (K,), see :func:`mu_obstacle_heights`."""
    pts = pad_points([np.asarray(points_m, dtype=float).reshape(-1, 2)])
    xy, r, valid = pad_circles([np.asarray(centres_m, dtype=float).reshape(-1, 2)], [np.asarray(radii_m, dtype=float)])
    return mu_obstacle_heights(pts, xy, r, valid, phi_rad, fov_mask(phi_rad, fov_rad)[None], d_s, influence_m)[0]


def integrate(pmfs) -> np.ndarray:
    """Eq. (3): logical product (pointwise minimum) of the PMFs of all heights (a list, or rows of an array)."""
    return np.min(np.asarray(pmfs), axis=0)


def defuzzify_translation(mu_mix: np.ndarray, phi_rad: np.ndarray, phi_goal_rad: float, v_max: float,
                          v_min: float, tie_tolerance: float = 0.0,
                          phi_prev_rad: float | None = None) -> tuple[float, float, int]:
    """φ_out = argmax tμ_mix and eq. (4) v_out = tμ_mix(φ_out)(v_max − v_min) + v_min.

    Ties — grades within ``tie_tolerance`` (relative) of the best — go to the direction closest to the
    previous step's ``phi_prev_rad`` when given (no chatter between two equal ways round an obstacle),
    else to the one closest to φ_g (SPEC §5)."""
    best = mu_mix.max()
    cand = np.flatnonzero(mu_mix >= best * (1.0 - tie_tolerance) - 1e-12)
    ref = phi_goal_rad if phi_prev_rad is None else phi_prev_rad
    k = int(cand[np.argmin(np.abs(wrap(phi_rad[cand] - ref)))])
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
    proj = a[:, None] * np.cos(psi) + b[:, None] * np.sin(psi)  # (C, K): n·R(ψ)o_c
    r = radii_m[:, None]
    return np.max(proj + r, axis=0) - np.min(proj - r, axis=0)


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
