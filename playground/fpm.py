"""The fuzzy potential method, one equation a function (paper §3; docs/method.md §5–§7).

Every potential membership function (PMF) is an array of grades in [0, 1] over a fixed grid of
directions φ_k = -π + kΔ (robot frame, counter-clockwise). Logical product is the pointwise minimum.
All functions here are pure and vectorised; :mod:`playground.controller` strings them together.

The functions of the hot path (:func:`near_points`, :func:`mu_obstacle_heights`, :func:`movable_widths`,
:func:`turn_limit_factor`) hand their work to the compiled kernels of :mod:`playground.kernels` when those are
on (the default; ``FPM_PLAYGROUND_KERNELS=numpy`` runs the numpy below, which is the reference they are tested
against).
"""

from __future__ import annotations

import math
import threading

import numpy as np

from . import kernels
from .angles import TWO_PI, wrap  # noqa: F401 - wrap is part of this module's vocabulary


def angular_distance(a_rad, b_rad):
    """|wrap(a − b)| for angles in [−π, π]: the unsigned angle between two directions, in [0, π]."""
    d = np.abs(np.subtract(a_rad, b_rad))
    return np.minimum(d, TWO_PI - d)


def _is_vector(a) -> bool:
    """Whether ``a`` is what the compiled kernels take as a vector: a C-contiguous, writable float64 array."""
    return (
        type(a) is np.ndarray and a.ndim == 1 and a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable
    )


def direction_grid(grid_rad: float) -> np.ndarray:
    """φ_k = -π + kΔ, k = 0 … K-1 (docs/method.md §1.5)."""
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
    if kernels.enabled() and _is_vector(phi_rad):
        return kernels.get().mu_goal(phi_rad, float(phi_goal_rad), float(g_a), float(g_b))
    return g_a - (g_a - g_b) / math.pi * angular_distance(phi_rad, phi_goal_rad)


def obstacle_depth(clearance_m: np.ndarray, d_s: float, influence_m: float) -> np.ndarray:
    """Depth of a point's notch, a(p) = clip((d_inf − e)/(d_inf − d_s), 0, 1) (docs/method.md §5.3)."""
    a = (influence_m - np.asarray(clearance_m, dtype=float)) / (influence_m - d_s)
    np.minimum(a, 1.0, out=a)
    return np.maximum(a, 0.0, out=a)


class CircleRows:
    """The circles of a batch of heights, one row each, grouped by height (scene-only: built once per model).

    ``xy`` (R, 2) centres and ``r`` (R,) radii, robot frame; ``height`` (R,) the height index of each row,
    non-decreasing; ``n_heights`` H. A height may have no circles (nothing of the robot there to block)."""

    def __init__(self, centres: list[np.ndarray], radii: list[np.ndarray]):
        self.n_heights = len(radii)
        counts = [len(r) for r in radii]
        self.xy = (
            np.vstack([np.asarray(c, dtype=float).reshape(-1, 2) for c in centres]) if sum(counts) else np.empty((0, 2))
        )
        self.r = np.concatenate([np.asarray(r, dtype=float).reshape(-1) for r in radii]) if sum(counts) else np.empty(0)
        self.height = np.repeat(np.arange(self.n_heights), counts)
        #: the heights that have circles, and where each one's rows start (for the min over a height's circles)
        self.heights_present = np.flatnonzero(np.array(counts) > 0)
        self.starts = np.concatenate([[0], np.cumsum(counts)[:-1]])[self.heights_present]
        #: (start, end) rows of each height present
        self.blocks = [(int(s), int(s) + counts[h]) for s, h in zip(self.starts, self.heights_present)]
        #: for each row, its height's position among ``heights_present``
        self.group = np.searchsorted(self.heights_present, self.height)
        self.all_present = len(self.heights_present) == self.n_heights
        #: (H, 2) the (start, end) rows of every height, end = start where it has none (the compiled kernel)
        ends = np.cumsum(counts, dtype=np.int64)
        self.block_rows = np.ascontiguousarray(np.column_stack([ends - counts, ends]).astype(np.int64).reshape(-1, 2))
        self.xy = np.ascontiguousarray(self.xy, dtype=float)
        self.r = np.ascontiguousarray(self.r, dtype=float)

    def __len__(self) -> int:
        return len(self.r)


def _floor_log2_table(k: int) -> np.ndarray:
    t = np.zeros(k + 1, dtype=np.int64)
    t[1:] = np.frexp(np.arange(1, k + 1))[1] - 1
    return t


_LOG2: dict[int, np.ndarray] = {}
_WORKSPACE = threading.local()


def _zeroed_table(n_lev: int, length: int) -> np.ndarray:
    """A zeroed (n_lev, length) table from a buffer kept per thread: a fresh one each step would be big
    enough (~150 kB) to be mapped from the OS and page-faulted in every time."""
    buf = getattr(_WORKSPACE, "table", None)
    if buf is None or buf.shape[0] < n_lev or buf.shape[1] != length:
        buf = _WORKSPACE.table = np.empty((max(n_lev, 10), length))
    table = buf[:n_lev]
    table.fill(0.0)
    return table


def paint_max(
    lo: np.ndarray, hi: np.ndarray, value: np.ndarray, k: int, row: np.ndarray | None = None, n_rows: int = 1
) -> np.ndarray:
    """(n_rows, k): per row, the max of ``value`` over all intervals [lo, hi] of bins covering each bin, on a
    circle of k bins.

    ``lo``/``hi`` are unwrapped bin indices in [-k, 2k) with 0 <= hi - lo < k. A sparse table makes this
    exact in O(intervals + k log k): each interval is the union of two blocks of length 2^j, marked on level
    j, then every level is pushed down onto the one below. Each level holds the rows side by side, each row
    3k bins (bin -k … 2k-1, so no index needs a modulo) plus a zero margin, so a level is pushed down in two
    contiguous operations; the three thirds of a row fold onto one another at the end.
    """
    if len(lo) == 0:
        return np.zeros((n_rows, k))
    log2 = _LOG2.get(k)
    if log2 is None:
        log2 = _LOG2[k] = _floor_log2_table(k)
    length = hi - lo + 1
    level = log2.take(length)  # floor(log2(length))
    n_lev = int(np.maximum.reduce(level)) + 1
    width = 3 * k + (1 << max(n_lev - 2, 0))  # the margin takes the shift of the row before: it stays 0
    table = _zeroed_table(n_lev, n_rows * width)
    base = level * (n_rows * width) + (lo + k)
    if row is not None and n_rows > 1:
        base += row * width
    flat = table.reshape(-1)
    np.maximum.at(flat, base, value)  # each interval's first block …
    base += length - (1 << level)
    np.maximum.at(flat, base, value)  # … and its last (the same block when the length is a power of 2)
    for lev in range(n_lev - 1, 0, -1):
        half = 1 << (lev - 1)
        below, this = table[lev - 1], table[lev]
        np.maximum(below, this, out=below)
        np.maximum(below[half:], this[:-half], out=below[half:])
    bins = table[0].reshape(n_rows, width)
    return np.maximum(np.maximum(bins[:, :k], bins[:, k : 2 * k]), bins[:, 2 * k : 3 * k])


#: where padding puts the points it adds: beyond any influence distance and any look-ahead
FAR_M = 1e9


def stack_points(points: list[np.ndarray] | tuple[np.ndarray, ...]) -> np.ndarray:
    """Stack per-height point sets into (H, P_max, 2), padding with points at :data:`FAR_M` (depth 0 in
    every PMF, never ahead for L_a, never near for the turning limit: so how many pads a height has changes
    nothing)."""
    n = max(1, max(len(p) for p in points))
    out = np.full((len(points), n, 2), FAR_M)
    for i, p in enumerate(points):
        out[i, : len(p)] = p
    return out


def near_points(stacked: np.ndarray, within_m: float) -> np.ndarray:
    """The stacked points without the ones at ``within_m`` or farther from the robot centre, if that saves
    work (pass d_inf + the model's reach: such a point's clearance is at least d_inf, its notch depth 0, so
    leaving it out changes no PMF)."""
    if kernels.enabled():
        return kernels.get().near_points(np.ascontiguousarray(stacked, dtype=float), float(within_m))
    x, y = stacked[..., 0], stacked[..., 1]
    near = x * x + y * y < within_m * within_m
    counts = near.sum(axis=1)
    n = int(counts.max()) if len(counts) else 0
    if n > 0.75 * stacked.shape[1]:
        return stacked  # little to gain: the far ones cost less than taking them out
    order = np.argsort(~near, axis=1, kind="stable")[:, : max(n, 1)]  # each height's near points first
    out = np.take_along_axis(stacked, order[..., None], axis=1)
    out[~np.take_along_axis(near, order, axis=1)] = FAR_M
    return out


def pad_points(points: list[np.ndarray], within_m: float = math.inf) -> np.ndarray:
    """Stack per-height point sets into (H, P, 2) (:func:`stack_points`), leaving out, where that saves work,
    points at ``within_m`` or farther (:func:`near_points`)."""
    stacked = stack_points(points)
    return near_points(stacked, within_m) if math.isfinite(within_m) else stacked


#: a bin counts as blocked up to this fraction of ρ past a notch's edge (an angle of about 1e-11 rad / sin w):
#: a direction exactly on the edge is blocked, in a mirrored scene as in the original
NOTCH_TOLERANCE = 1e-11

_DIRECTIONS: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def direction_vectors(k: int) -> tuple[np.ndarray, np.ndarray]:
    """(cos φ_j, sin φ_j) of the K grid directions (docs/method.md §5.3), exactly mirror-symmetric: the bins
    φ_j and φ_{K−j} = −φ_j get the same cosine and opposite sines, bit for bit (cached per K: not to be written to)."""
    got = _DIRECTIONS.get(k)
    if got is None:
        ux, uy = np.empty(k), np.empty(k)
        for j in range(k):
            m = (k - j) % k
            if j > m:
                continue
            a = -math.pi + j * (TWO_PI / k)
            ux[j] = ux[m] = math.cos(a)
            uy[j], uy[m] = (math.sin(a), -math.sin(a)) if j != m else (0.0, 0.0)
        got = _DIRECTIONS[k] = (ux, uy)
    return got


def notch_bins(
    points_m: np.ndarray, circles: CircleRows, d_s: float, influence_m: float, k: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The notches on the grid of K directions (docs/method.md §5.3): for each (point, circle) pair of depth > 0
    that blocks a bin, its first and last blocked bins ``lo`` <= ``hi`` (unwrapped: bin j is φ_{j mod K}), the
    point's depth a(p) and the height index.

    Bin j is blocked by the pair iff u_j·q >= sqrt(max(0, ρ² − R²)) − NOTCH_TOLERANCE·ρ, with q = p − o_c,
    ρ = |q|, R = r_c + d_s and u_j the unit vector of φ_j (:func:`direction_vectors`): the same as
    |wrap(φ_j − β)| <= w with β = atan2(q), w = asin(min(1, R/ρ)) (a circle moving along φ comes within d_s of
    p), decided by products, a square root and comparisons only, which every machine rounds alike. The blocked
    bins are one run around β; β and w (by arctan2) only guess its ends, which the test then corrects bin by bin
    (the compiled kernel guesses them more coarsely and lands on the same bins). A point on a circle's centre
    (q = 0) blocks the half-plane ahead, as β = atan2(0, 0) = 0."""
    empty = np.empty(0, dtype=np.int64)
    if len(circles) == 0:
        return empty, empty, np.empty(0), empty
    n_p = points_m.shape[1]
    pts = points_m[circles.height]  # (R, P, 2): each circle row with its height's points
    dx = pts[..., 0] - circles.xy[:, 0:1]
    dy = pts[..., 1] - circles.xy[:, 1:2]
    rho2 = dx * dx + dy * dy
    rho = np.sqrt(rho2)
    gap = rho - circles.r[:, None]
    if len(circles.blocks) == len(circles):  # one circle per height
        clearance = gap
    else:
        clearance = np.empty((len(circles.blocks), n_p))
        for g, (s, e) in enumerate(circles.blocks):
            np.minimum.reduce(gap[s:e], axis=0, out=clearance[g])
    depth = obstacle_depth(clearance, d_s, influence_m)
    if len(circles.blocks) != len(circles):
        depth = depth.take(circles.group, axis=0)  # (R, P)
    pair = (depth > 0).ravel().nonzero()[0]  # flat (row, point) indices of the pairs that matter
    r_row = pair // n_p
    qx, qy, q2, q = dx.take(pair), dy.take(pair), rho2.take(pair), rho.take(pair)
    reach = circles.r.take(r_row) + d_s
    c = np.sqrt(np.maximum(0.0, q2 - reach * reach))
    limit = c - NOTCH_TOLERANCE * q
    centre = q2 == 0.0
    qx[centre] = 1.0  # β = 0
    ux, uy = direction_vectors(k)

    def blocked(j, sel):
        jj = j % k
        return ux[jj] * qx[sel] + uy[jj] * qy[sel] >= limit[sel]

    inv_step = k / TWO_PI
    mid = (np.arctan2(qy, qx) + math.pi) * inv_step
    half = np.arctan2(reach, c) * inv_step  # w = asin(min(1, R/ρ))
    lo = np.ceil(mid - half).astype(np.int64)
    hi = np.floor(mid + half).astype(np.int64)
    guess_hi = hi.copy()
    every = np.arange(len(lo))
    down = every[blocked(lo - 1, every)]  # the run starts earlier: walk down to its start
    while len(down):
        lo[down] -= 1
        down = down[blocked(lo[down] - 1, down)]
    up = every[~blocked(lo, every)]  # else walk up to the first blocked bin, at most one past the guessed end
    while len(up):
        up = up[lo[up] <= guess_hi[up] + 1]
        lo[up] += 1
        up = up[~blocked(lo[up], up)]
    later = blocked(hi + 1, every)
    up = every[later]  # the run ends later: walk up to its end
    while len(up):
        hi[up] += 1
        up = up[blocked(hi[up] + 1, up)]
    down = every[~later]  # else walk down to the last blocked bin, not past the start
    down = down[hi[down] >= lo[down]]
    while len(down):
        down = down[~blocked(hi[down], down)]
        hi[down] -= 1
        down = down[hi[down] >= lo[down]]
    some = hi >= lo  # a notch narrower than a bin may fall between two bins: it blocks none
    return lo[some], hi[some], depth.take(pair)[some], circles.height.take(r_row)[some]


def mu_obstacle_heights(
    points_m: np.ndarray,
    circles: CircleRows,
    phi_rad: np.ndarray,
    outside_fov: np.ndarray,
    d_s: float,
    influence_m: float,
) -> np.ndarray:
    """Obstacle PMFs tμ_o^{hi} of a batch of heights (H, K): min over points of 1 − a(p)·Blocked(p, φ)
    (docs/method.md §5.3) on the bins of :func:`notch_bins`; 0 where ``outside_fov`` (H, K) (what the robot
    cannot see is not free)."""
    k = len(phi_rad)
    if kernels.enabled():
        ux, uy = direction_vectors(k)
        return kernels.get().obstacle_pmf(
            np.ascontiguousarray(points_m, dtype=float), math.inf, circles.xy, circles.r, circles.block_rows,
            float(d_s), float(influence_m), ux, uy, NOTCH_TOLERANCE, np.ascontiguousarray(outside_fov, dtype=np.bool_),
            paint_workspace(circles.n_heights, k),
        )  # fmt: skip
    lo, hi, a, row = notch_bins(points_m, circles, d_s, influence_m, k)
    mu = 1.0 - paint_max(lo, hi, a, k, row, circles.n_heights)
    mu[outside_fov] = 0.0
    return mu


def paint_workspace_size(n_rows: int, k: int) -> int:
    """How long the compiled painter's sparse table must be: every level a notch of up to k/2 + 1 bins can need,
    rows of k + k/2 + 4 bins, and one cell more (where the pairs that block no bin write)."""
    return (int(math.floor(math.log2(max(k, 2)))) + 2) * n_rows * (k + k // 2 + 4) + 1


def paint_workspace(n_rows: int, k: int) -> np.ndarray:
    """The compiled painter's sparse table (:func:`paint_workspace_size`), kept per thread (as
    :func:`_zeroed_table`)."""
    return paint_workspace_sized(paint_workspace_size(n_rows, k))


def paint_workspace_sized(need: int) -> np.ndarray:
    """:func:`paint_workspace` of at least ``need`` cells (a controller works the size out once)."""
    buf = getattr(_WORKSPACE, "paint", None)
    if buf is None or len(buf) < need:
        buf = _WORKSPACE.paint = np.empty(need)
    return buf


def fov_mask(phi_rad: np.ndarray, fov_rad: float) -> np.ndarray:
    """Directions outside a sensor's field of view ±fov/2."""
    if fov_rad >= TWO_PI - 1e-9:
        return np.zeros(len(phi_rad), dtype=bool)
    return np.abs(phi_rad) > fov_rad / 2 + 1e-9


def mu_obstacle(
    points_m: np.ndarray,
    centres_m: np.ndarray,
    radii_m: np.ndarray,
    phi_rad: np.ndarray,
    fov_rad: float,
    d_s: float,
    influence_m: float,
) -> np.ndarray:
    """Obstacle PMF tμ_o^{hi} at one height (K,), see :func:`mu_obstacle_heights`."""
    pts = pad_points([np.asarray(points_m, dtype=float).reshape(-1, 2)])
    circles = CircleRows([np.asarray(centres_m, dtype=float).reshape(-1, 2)], [np.asarray(radii_m, dtype=float)])
    return mu_obstacle_heights(pts, circles, phi_rad, fov_mask(phi_rad, fov_rad)[None], d_s, influence_m)[0]


def integrate(pmfs) -> np.ndarray:
    """Eq. (3): logical product (pointwise minimum) of the PMFs of all heights (a list, or rows of an array)."""
    return np.min(np.asarray(pmfs), axis=0)


def defuzzify_translation(
    mu_mix: np.ndarray,
    phi_rad: np.ndarray,
    phi_goal_rad: float,
    v_max: float,
    v_min: float,
    tie_tolerance: float = 0.0,
    phi_prev_rad: float | None = None,
    weight: np.ndarray | None = None,
) -> tuple[float, float, int]:
    """φ_out = argmax tμ_mix and eq. (4) v_out = tμ_mix(φ_out)(v_max − v_min) + v_min.

    ``weight`` (the travel hysteresis, :func:`travel_weight`): φ_out = argmax tμ_mix·weight instead; v is
    still eq. (4) of the unweighted grade. Ties — grades within ``tie_tolerance`` (relative) of the best — go
    to the direction closest to the previous step's ``phi_prev_rad`` when given (no chatter between two equal
    ways round an obstacle), else to the one closest to φ_g (docs/method.md §5.5)."""
    score = mu_mix if weight is None else mu_mix * weight
    ref = phi_goal_rad if phi_prev_rad is None else phi_prev_rad
    k = best_direction(score, phi_rad, ref, tie_tolerance, phi_goal_rad)
    return float(phi_rad[k]), float(mu_mix[k] * (v_max - v_min) + v_min), k


def best_direction(
    score: np.ndarray, phi_rad: np.ndarray, ref_rad: float, tie_tolerance: float = 0.0, goal_rad: float | None = None
) -> int:
    """The index of the best ``score``, mirror-symmetrically: ties (within ``tie_tolerance``, relative) go to
    the direction closest to ``ref_rad``; two equally close (one each side of it) to the one on the goal's side
    of it (``goal_rad``, default ``ref_rad``), then to the side whose scores sum higher (more open), and only
    in an exactly symmetric field to the left. A mirrored field thus gives the mirrored choice (§1.6)."""
    best = np.maximum.reduce(score)
    cand = (score >= best * (1.0 - max(tie_tolerance, 1e-9)) - 1e-12).nonzero()[0]  # 1e-9: rounding is a tie
    if len(cand) == 1:
        return int(cand[0])
    off = wrap(phi_rad[cand] - ref_rad)
    d = np.abs(off)
    near = cand[d <= d.min() + 1e-9]
    if len(near) == 1:
        return int(near[0])
    side = np.sign(wrap(phi_rad[near] - ref_rad))
    g = 0.0 if goal_rad is None else float(wrap(goal_rad - ref_rad))
    if abs(g) < 1e-9:
        rel = wrap(phi_rad - ref_rad)
        g = float(score[rel > 1e-9].sum() - score[rel < -1e-9].sum())
    pick = near[side == (1.0 if g >= 0 else -1.0)] if abs(g) > 1e-12 else near[side > 0]
    return int((pick if len(pick) else near)[0])


def fov_taper(phi_rad: np.ndarray, fov_rad: float, margin_rad: float) -> np.ndarray:
    """A weight over directions: 1 inside ±(fov/2 − margin), falling linearly to 0 at the FOV edge, 0 beyond.
    Travelling along the very edge of the view sweeps the model's far side through what the sensor cannot
    see; the margin keeps the way the robot goes inside what it sees (or remembers)."""
    if fov_rad >= TWO_PI - 1e-9 or margin_rad <= 0:
        return (~fov_mask(phi_rad, fov_rad)).astype(float)
    return np.clip((fov_rad / 2 - np.abs(phi_rad)) / margin_rad, 0.0, 1.0)


def travel_weight(
    phi_rad: np.ndarray, phi_prev_rad: float, hold: float, hold_half_width_rad: float, reverse_penalty: float
) -> np.ndarray:
    """The travel hysteresis (docs/method.md, "Chatter"): 1 + hold·max(0, 1 − d/half_width) − reverse_penalty
    where d = |φ − φ_prev| > 90°, d the angle to the previous step's travel direction. Multiplied into tμ_mix
    only to choose φ_out: a direction the obstacles close (grade 0) stays 0, the speed of eq. (4) stays
    the unweighted grade's."""
    d = angular_distance(phi_rad, phi_prev_rad)
    w = np.maximum(0.0, 1.0 - d / hold_half_width_rad)
    w *= hold
    w += 1.0
    if reverse_penalty > 0:
        w -= reverse_penalty * (d > 0.5 * math.pi + 1e-9)  # the margin: exactly 90° counts alike when mirrored
    return w


# ---------------------------------------------------------------------------------------------
# Rotational motion (paper §3.2)


def movable_widths(
    points_m: np.ndarray, phi_goal_rad: float, lookahead_m: float, range_m: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """L_a^{hi} of a batch of point sets (G, P, 2), padded far away (:func:`stack_points`): the width of the gap
    around the path ahead (docs/method.md §6.2). Returns (L_a, left, right), each (G,): the nearest lateral distance of
    points with along-track s in (0, lookahead] on each side (α, the sensor's range, where none)."""
    c, s = math.cos(phi_goal_rad), math.sin(phi_goal_rad)
    if kernels.enabled():
        pts = np.ascontiguousarray(points_m, dtype=float)
        if _is_vector(range_m) and len(range_m) == pts.shape[0]:
            rng = range_m
        else:  # a writable float copy (numba types read-only arrays apart)
            rng = np.array(np.broadcast_to(range_m, (pts.shape[0],)), dtype=float)
        return kernels.get().movable_widths(pts, c, s, float(lookahead_m), rng)
    x, y = points_m[..., 0], points_m[..., 1]
    along = x * c + y * s
    lateral = y * c - x * s
    # nan: not ahead; a padding point never is (at FAR_M it could lie within the look-ahead of one goal bearing)
    lat = np.where((along > 0) & (along <= lookahead_m) & (x < FAR_M), lateral, np.nan)
    left = np.minimum.reduce(np.where(lat > 0, lat, np.inf), axis=-1, initial=np.inf)  # nan compares False
    right = np.minimum.reduce(np.where(lat < 0, -lat, np.inf), axis=-1, initial=np.inf)
    left = np.where(left == np.inf, range_m, left)
    right = np.where(right == np.inf, range_m, right)
    return left + right, left, right


def movable_width(
    points_m: np.ndarray, phi_goal_rad: float, lookahead_m: float, range_m: float
) -> tuple[float, float, float]:
    """L_a^{hi} of one point set (N, 2), see :func:`movable_widths`. Returns (L_a, left, right)."""
    la, left, right = movable_widths(
        np.asarray(points_m, dtype=float).reshape(1, -1, 2), phi_goal_rad, lookahead_m, range_m
    )
    return float(la[0]), float(left[0]), float(right[0])


def robot_width(
    centres_m: np.ndarray,
    radii_m: np.ndarray,
    psi_rad: np.ndarray,
    phi_goal_rad: float,
    cos_sin_psi: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """L_r^{hi}(ψ): the model's extent across the goal direction when its front is turned to ψ (docs/method.md §6.3),
    max_c(n·R(ψ)o_c + r_c) − min_c(n·R(ψ)o_c − r_c), n the unit normal of φ_g. ``cos_sin_psi``: cos ψ and
    sin ψ, when the caller has them (a fixed grid)."""
    if kernels.enabled() and cos_sin_psi is not None and _is_vector(cos_sin_psi[0]) and _is_vector(cos_sin_psi[1]):
        return kernels.get().robot_width(
            np.ascontiguousarray(centres_m, dtype=float),
            np.ascontiguousarray(radii_m, dtype=float),
            cos_sin_psi[0],
            cos_sin_psi[1],
            -math.sin(phi_goal_rad),
            math.cos(phi_goal_rad),
        )
    psi = np.atleast_1d(psi_rad)
    cos_psi, sin_psi = cos_sin_psi if cos_sin_psi is not None else (np.cos(psi), np.sin(psi))
    nx, ny = -math.sin(phi_goal_rad), math.cos(phi_goal_rad)
    a = nx * centres_m[:, 0] + ny * centres_m[:, 1]  # n·o
    b = ny * centres_m[:, 0] - nx * centres_m[:, 1]  # n·(R(90°)o)
    proj = a[:, None] * cos_psi + b[:, None] * sin_psi  # (C, K): n·R(ψ)o_c
    r = radii_m[:, None]
    return (proj + r).max(axis=0) - (proj - r).min(axis=0)


def needs_rotation(movable_width_m: float, robot_width_goal_m: float, d_s: float, d_r: float) -> bool:
    """Eq. (5): facing the goal, the robot would not keep d_s: L_a < L_r(φ_g) + 2 d_s + d_r."""
    return movable_width_m < robot_width_goal_m + 2.0 * d_s + d_r


def mu_obstacle_rot(movable_width_m: float, robot_width_m: np.ndarray, d_s: float, d_r: float) -> np.ndarray:
    """Eq. (6): rμ_o^{hi}(ψ) = μ_e − μ_r = clip((L_a − L_r(ψ) − 2 d_s)/d_r, 0, 1) (a step when d_r = 0)."""
    if kernels.enabled() and _is_vector(robot_width_m):
        return kernels.get().mu_obstacle_rot(float(movable_width_m), robot_width_m, float(d_s), float(d_r))
    room = movable_width_m - robot_width_m - 2.0 * d_s
    if d_r <= 0:
        return (room >= 0).astype(float)
    return np.clip(room / d_r, 0.0, 1.0)


def orientation_score(mu_mix: np.ndarray, zeta_rad: float) -> np.ndarray:
    """Eq. (7): h(ψ) = ∫_{ψ−ζ}^{ψ+ζ} rμ_mix, a circular box filter of half-width ζ over the grid."""
    k = len(mu_mix)
    step = TWO_PI / k
    n = int(round(zeta_rad / step))
    if kernels.enabled() and _is_vector(mu_mix) and n <= k:
        return kernels.get().orientation_score(mu_mix, n, step)
    if n == 0:
        return mu_mix * step
    ext = np.concatenate([mu_mix[-n:], mu_mix, mu_mix[:n]])
    c = np.concatenate([[0.0], ext.cumsum()])
    return (c[2 * n + 1 :] - c[:k]) * step


def angular_speed(psi_ori_rad: float, omega_max: float, omega_min: float, grid_rad: float) -> float:
    """Eq. (8): ω = sign(ψ_ori)(|ψ_ori|/π (ω_max − ω_min) + ω_min); 0 within half a grid step."""
    if abs(psi_ori_rad) < grid_rad / 2:
        return 0.0
    return math.copysign(abs(psi_ori_rad) / math.pi * (omega_max - omega_min) + omega_min, psi_ori_rad)


def turn_clearance(
    centres_m: np.ndarray, radii_m: np.ndarray, points_m: np.ndarray, angles_rad: np.ndarray
) -> np.ndarray:
    """Clearance of the model turned in place by each angle to a set of points: min_{c,p}|p − R(θ)o_c| − r_c."""
    if len(points_m) == 0 or len(radii_m) == 0:
        return np.full(len(angles_rad), np.inf)
    c, s = np.cos(angles_rad)[:, None], np.sin(angles_rad)[:, None]
    ox = c * centres_m[:, 0] - s * centres_m[:, 1]  # (N, C)
    oy = s * centres_m[:, 0] + c * centres_m[:, 1]
    dx = points_m[None, None, :, 0] - ox[:, :, None]
    dy = points_m[None, None, :, 1] - oy[:, :, None]
    dist = np.sqrt(dx * dx + dy * dy)  # not np.hypot: libm's hypot costs several times more per element
    dist -= radii_m[None, :, None]
    return np.minimum.reduce(dist.reshape(len(angles_rad), -1), axis=1)


_TURN_ANGLES: dict[tuple[float, float], tuple[np.ndarray, np.ndarray]] = {}  # (sweep, step) -> cos, sin
_TURN_TABLES: dict[tuple, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}


def turn_angles(sweep_rad: float, step_rad: float = math.radians(1.0)) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of the n + 1 angles the turning limit checks a sweep at (:func:`turn_limit_factor`), cached:
    the sweep is ω·horizon, ω one of the grid's few values, so the angles repeat."""
    key = (float(sweep_rad), float(step_rad))
    cs = _TURN_ANGLES.get(key)
    if cs is None:
        n = max(1, int(math.ceil(abs(sweep_rad) / step_rad)))
        angles = sweep_rad * np.arange(n + 1) / n
        if len(_TURN_ANGLES) > 4096:
            _TURN_ANGLES.clear()
        cs = _TURN_ANGLES[key] = (np.cos(angles), np.sin(angles))
    return cs


def turn_table(
    phi_rad: np.ndarray, omega_max: float, omega_min: float, grid_rad: float, horizon_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For every orientation ψ_ori = φ_k of the grid: ω (eq. 8, :func:`angular_speed`) and the angles of its
    sweep ω·horizon that the turning limit checks (:func:`turn_angles`), end to end. Returns (ω per k, cos,
    sin, offsets: k's angles are [offsets[k], offsets[k + 1])), cached per grid and limits (the compiled
    control step's table, the same numbers as the reference computes step by step)."""
    key = (len(phi_rad), float(phi_rad[0]), float(omega_max), float(omega_min), float(grid_rad), float(horizon_s))
    table = _TURN_TABLES.get(key)
    if table is None:
        omega = np.array([angular_speed(float(a), omega_max, omega_min, grid_rad) for a in phi_rad])
        parts = [turn_angles(w * horizon_s) if w != 0.0 else (_NO_ANGLES, _NO_ANGLES) for w in omega.tolist()]
        offsets = np.zeros(len(parts) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([len(c) for c, _ in parts])
        cos = np.concatenate([c for c, _ in parts])
        sin = np.concatenate([s for _, s in parts])
        if len(_TURN_TABLES) > 64:
            _TURN_TABLES.clear()
        table = _TURN_TABLES[key] = (omega, cos, sin, offsets)
    return table


_NO_ANGLES = np.empty(0)


def turn_limit_factor(
    centres_m: np.ndarray,
    radii_m: np.ndarray,
    points_m: np.ndarray,
    sweep_rad: float,
    clearance_m: float,
    step_rad: float = math.radians(1.0),
) -> float:
    """Safe turning (docs/method.md §7.4): the share of ``sweep_rad`` the model can turn before its clearance to the
    points falls below ``clearance_m`` (or below what it has now, if that is less). 1 = no limit."""
    if sweep_rad == 0 or len(points_m) == 0 or len(radii_m) == 0:
        return 1.0
    if kernels.enabled():
        cs = turn_angles(sweep_rad, step_rad)
        return kernels.get().turn_limit(
            np.ascontiguousarray(centres_m, dtype=float),
            np.ascontiguousarray(radii_m, dtype=float),
            np.ascontiguousarray(points_m, dtype=float),
            cs[0],
            cs[1],
            float(clearance_m),
        )
    reach = float(np.max(np.hypot(centres_m[:, 0], centres_m[:, 1]) + radii_m)) + clearance_m
    # a point farther than ``reach`` from the centre keeps at least clearance_m from the model at every angle
    # (turning moves no circle farther from the centre), so it can limit nothing: leave it out (whether a
    # point right at ``reach`` is in or out changes nothing either, so no hypot is needed)
    x, y = points_m[:, 0], points_m[:, 1]
    near = points_m[x * x + y * y <= reach * reach]
    if len(near) == 0:
        return 1.0
    n = max(1, int(math.ceil(abs(sweep_rad) / step_rad)))
    angles = sweep_rad * np.arange(n + 1) / n
    clear = turn_clearance(centres_m, radii_m, near, angles)
    floor = min(clearance_m, float(clear[0]))
    bad = np.flatnonzero(clear[1:] < floor)
    return 1.0 if len(bad) == 0 else float(bad[0]) / n
