"""The numba kernels themselves (imported by :func:`playground.kernels.get`, after the cache directory is set).

Each kernel repeats its numpy reference's floating-point operations in the same order (no fastmath, no
contraction into fused multiply-adds), so the two paths give the same numbers: see the reference named in
each docstring.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types

TWO_PI = 2.0 * math.pi
FAR_M = 1e9  # fpm.FAR_M
_JIT = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)

# ---------------------------------------------------------------------------------------------
# Constant arrays packed into three buffers (kernels.pack): views of array j of a buffer (float64, int64 or bool) by its
# entry in the table that starts the int64 buffer ``ip`` (where it starts in its buffer, rows, columns)


@njit(**_JIT)
def _view1(buf, ip, j):
    o = ip[3 * j]
    return buf[o : o + ip[3 * j + 1]]


@njit(**_JIT)
def _view2(buf, ip, j):
    o, r, c = ip[3 * j], ip[3 * j + 1], ip[3 * j + 2]
    return buf[o : o + r * c].reshape((r, c))


# ---------------------------------------------------------------------------------------------
# LRF (reference: sensors.LrfArray.scan / _cast)


@njit(**_JIT)
def _cast_interval(lo, width, res, n_beams, offset, ax, ay, ex, ey, cross, cos, sin, ranges):
    i0 = max(math.floor(lo / res), 0.0)
    i1 = min(math.ceil((lo + width) / res), n_beams - 1.0)
    b0 = int(offset) + int(i0)
    n = int(i1) - int(i0) + 1
    if n <= 0:
        return
    # views from the first beam (indices from 0: numba's wraparound test on offset + i would stop vectorising)
    cs, sn, rg = cos[b0 : b0 + n], sin[b0 : b0 + n], ranges[b0 : b0 + n]
    for i in range(n):
        bc, bs = cs[i], sn[i]
        denom = bc * ey - bs * ex
        inv = 1.0 / denom
        t = cross * inv
        u = (ax * bs - ay * bc) * inv
        ok = (abs(denom) > 1e-12) & (t > 0) & (u >= -1e-12) & (u <= 1 + 1e-12) & (t < rg[i])
        rg[i] = t if ok else rg[i]


#: the constant arrays of the LRF kernels, in the order kernels.pack packs them (sensors.LrfArray; no booleans)
LRF_ARRAYS = ("segments", "seg_ex", "seg_ey", "seg_side", "reach", "seg_params", "cos", "sin", "beam_range", "offsets")


@njit(**_JIT)
def _lrf_arrays(fp, ip):
    """The LRF kernels' constant arrays out of their pack (LRF_ARRAYS)."""
    return (
        _view2(fp, ip, 0), _view1(fp, ip, 1), _view1(fp, ip, 2), _view1(fp, ip, 3), _view2(fp, ip, 4),
        _view2(fp, ip, 5), _view1(fp, ip, 6), _view1(fp, ip, 7), _view1(fp, ip, 8), _view1(ip, ip, 9),
    )  # fmt: skip


@njit(**_JIT)
def lrf_cast(x, y, yaw, cand, fp, ip, ranges):
    """:func:`_cast` with the constant arrays packed (LRF_ARRAYS)."""
    segments, seg_ex, seg_ey, seg_side, reach, seg_params, cos, sin, _, _ = _lrf_arrays(fp, ip)
    _cast(x, y, yaw, cand, segments, seg_ex, seg_ey, seg_side, reach, seg_params, cos, sin, ranges)


@njit(**_JIT)
def _cast(x, y, yaw, cand, segments, seg_ex, seg_ey, seg_side, reach, seg_params, cos, sin, ranges):
    """Cast every beam against the candidate segments ``cand`` (indices) that the sensor is in reach of and
    faces; ``ranges`` (all beams, inf) keeps the nearest crossing of each beam."""
    c, s = math.cos(yaw), math.sin(yaw)
    for j in cand:
        if not (reach[j, 0] <= x and reach[j, 2] >= x and reach[j, 1] <= y and reach[j, 3] >= y):
            continue
        rax = segments[j, 0] - x
        ray = segments[j, 1] - y
        rbx = segments[j, 2] - x
        rby = segments[j, 3] - y
        cross = rax * seg_ey[j] - ray * seg_ex[j]
        side = seg_side[j]
        if not (cross * side < 0 or side == 0):
            continue
        ax = c * rax + (s * ray) * 1.0
        ay = c * ray + (s * rax) * -1.0
        bx = c * rbx + (s * rby) * 1.0
        by = c * rby + (s * rbx) * -1.0
        ta = math.atan2(ay, ax)
        tb = math.atan2(by, bx)
        span = (tb - ta + math.pi) % TWO_PI - math.pi
        start = ta + span if span < 0 else ta
        width = abs(span)
        first, res, n_beams, offset = seg_params[j, 0], seg_params[j, 1], seg_params[j, 2], seg_params[j, 3]
        ex, ey = bx - ax, by - ay
        lo = start - first
        _cast_interval(lo, width, res, n_beams, offset, ax, ay, ex, ey, cross, cos, sin, ranges)
        # an interval that runs past ±π also covers beams on the other side (rare)
        if start + width > math.pi:
            _cast_interval(lo - TWO_PI, width, res, n_beams, offset, ax, ay, ex, ey, cross, cos, sin, ranges)
        if start < -math.pi:
            _cast_interval(lo + TWO_PI, width, res, n_beams, offset, ax, ay, ex, ey, cross, cos, sin, ranges)


@njit(**_JIT)
def lrf_finish(ranges, fp, ip):
    """:func:`_finish` with the constant arrays packed (LRF_ARRAYS)."""
    _, _, _, _, _, _, cos, sin, beam_range, offsets = _lrf_arrays(fp, ip)
    return _finish(ranges, beam_range, cos, sin, offsets)


@njit(**_JIT)
def _finish(ranges, beam_range, cos, sin, offsets):
    """Hits (range < the sensor's), ranges clipped to the range, the hit points (robot frame) and where each
    sensor's points start (``cut``, len(offsets)): :func:`_finish_into` new arrays."""
    n = len(ranges)
    out = np.empty(n)
    hit = np.empty(n, dtype=np.bool_)
    pts = np.empty((n, 2))
    cut = np.empty(len(offsets), dtype=np.int64)
    n_hit = _finish_into(ranges, beam_range, cos, sin, offsets, out, hit, pts, cut)
    return out, hit, pts[:n_hit], cut


@njit(**_JIT)
def _finish_into(ranges, beam_range, cos, sin, offsets, out, hit, pts, cut):
    """:func:`_finish` into ``out`` (the clipped ranges; may be ``ranges`` itself), ``hit``, ``pts`` (room for every
    beam's point: the first ones are the hits) and ``cut``; returns how many hits."""
    n = len(ranges)
    n_hit = 0
    for b in range(n):
        r = ranges[b]
        h = r < beam_range[b]
        hit[b] = h
        out[b] = r if h else beam_range[b]
        n_hit += h
    i = 0
    for o in range(len(offsets) - 1):  # sensor by sensor, over views from its first beam (offsets rise to n)
        cut[o] = i
        b0, b1 = min(offsets[o], n), min(offsets[o + 1], n)
        out_o, hit_o, cos_o, sin_o = out[b0:b1], hit[b0:b1], cos[b0:b1], sin[b0:b1]
        for b in range(b1 - b0):
            if hit_o[b]:
                r = out_o[b]
                pts[i, 0] = r * cos_o[b]
                pts[i, 1] = r * sin_o[b]
                i += 1
    if len(offsets) > 0:
        cut[len(offsets) - 1] = i
    return n_hit


@njit(**_JIT)
def lrf_scan(x, y, yaw, cand, fp, ip, ranges, hit, pts, cut):
    """:func:`_cast` into ``ranges`` (every beam's; filled with inf first) and :func:`_finish_into` in place, in one
    call: the scan of a scene with no movers and no noise (nothing to add between the two). Writes the clipped
    ranges, ``hit``, the hit points into the first rows of ``pts`` (room for every beam) and ``cut``; returns how
    many hits (four arrays written into, none handed back: each array handed back costs a call into Python,
    docs/method.md §13). The constant arrays come packed (LRF_ARRAYS)."""
    segments, seg_ex, seg_ey, seg_side, reach, seg_params, cos, sin, beam_range, offsets = _lrf_arrays(fp, ip)
    n = len(cos)
    if ranges.shape[0] != n or hit.shape[0] != n or pts.shape[0] != n or cut.shape[0] != len(offsets):
        raise ValueError("lrf_scan: ranges, hit and pts need a row per beam, cut one per LRF and one more")
    ranges[:] = np.inf
    if len(cand) > 0:
        _cast(x, y, yaw, cand, segments, seg_ex, seg_ey, seg_side, reach, seg_params, cos, sin, ranges)
    return _finish_into(ranges, beam_range, cos, sin, offsets, ranges, hit, pts, cut)


@njit(**_JIT)
def near_points(stacked, within_m):
    """fpm.near_points: each height's points nearer than ``within_m`` first (in order), padded with far
    points, when that leaves out more than a quarter of the points; else ``stacked`` itself."""
    n_h, n_p = stacked.shape[0], stacked.shape[1]
    w2 = within_m * within_m
    near = np.empty((n_h, n_p), dtype=np.bool_)
    n = 0
    for h in range(n_h):
        cnt = 0
        for p in range(n_p):
            x, y = stacked[h, p, 0], stacked[h, p, 1]
            ok = x * x + y * y < w2
            near[h, p] = ok
            cnt += ok
        if cnt > n:
            n = cnt
    if n > 0.75 * n_p:
        return stacked
    m = max(n, 1)
    out = np.full((n_h, m, 2), FAR_M)
    for h in range(n_h):
        i = 0
        for p in range(n_p):
            if near[h, p]:
                out[h, i, 0] = stacked[h, p, 0]
                out[h, i, 1] = stacked[h, p, 1]
                i += 1
    return out


# ---------------------------------------------------------------------------------------------
# Obstacle PMF (reference: fpm.notch_bins, fpm.paint_max, fpm.mu_obstacle_heights)


_LOG2 = np.array([0] + [int(math.floor(math.log2(n))) for n in range(1, 4097)], dtype=np.int64)


@njit(**_JIT)
def _floor_log2(n):
    lev = 0
    while (2 << lev) <= n:
        lev += 1
    return lev


#: how far (rad) a guessed end of a notch must lie from a bin for the guess to be sure: six times the error of a
#: guessed end (the difference of two guesses, each within 1.7e-6 rad: tests/test_kernels.py measures it), and
#: far more than the test's tolerance (1e-11 of |q|, below 1e-10 rad for any notch here)
GUESS_MARGIN_RAD = 2e-5


@njit(**_JIT)
def _atan_guess(t):
    """atan(t) for t in [0, 1] to 1.7e-6 rad (an odd polynomial): only to guess where a notch's run of bins ends."""
    s = t * t
    p = -0.011719112171159727
    p = p * s + 0.05264729432265447
    p = p * s - 0.1164264329271902
    p = p * s + 0.19354035850398013
    p = p * s - 0.3326228255612458
    p = p * s + 0.999977219021901
    return p * t


@njit(**_JIT)
def _atan2_guess(y, x):
    """atan2(y, x) to 1.7e-6 rad, without branches (so that a loop over pairs vectorises)."""
    ax, ay = abs(x), abs(y)
    steep = ay > ax
    big = ay if steep else ax
    small = ax if steep else ay
    r = _atan_guess(small / (big if big > 0.0 else 1.0))
    r = 0.5 * math.pi - r if steep else r
    r = math.pi - r if x < 0.0 else r
    return -r if y < 0.0 else r


@njit(**_JIT)
def _bin(j, k):
    """Bin j (unwrapped, in [−K, 2K)) as an index in [0, K), with no integer division and no branch."""
    return j + k * ((j < 0) - (j >= k))


@njit(**_JIT)
def _blocks(ux, uy, j, k, qx, qy, limit):
    """Whether bin j (unwrapped, in [−K, 2K)) is blocked: u_j·q >= limit (fpm.notch_bins)."""
    jj = _bin(j, k)
    return ux[jj] * qx + uy[jj] * qy >= limit


@njit(**_JIT)
def _run_guess(x, y, cx, cy, reach, inv_step):
    """A (point, circle) pair's q = p − c, |q|², sqrt(max(0, |q|² − R²)) and its run of blocked bins guessed in
    bins, unrounded (fpm.notch_bins: β ± w, w = atan2(R, sqrt(|q|² − R²)), measured from −π), by
    :func:`_atan2_guess`; qx is 1 where q = 0 (β = 0)."""
    qx = x - cx
    qy = y - cy
    q2 = qx * qx + qy * qy
    v = q2 - reach * reach
    cc = math.sqrt(v if v > 0.0 else 0.0)
    qx = 1.0 if q2 == 0.0 else qx
    mid = (_atan2_guess(qy, qx) + math.pi) * inv_step
    half = _atan2_guess(reach, cc) * inv_step
    return qx, qy, q2, cc, mid - half, mid + half


@njit(**_JIT)
def obstacle_pmf(points, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, table):
    """:func:`_obstacle_pmf_into` a new (H, K) array."""
    mu = np.empty((points.shape[0], len(ux)))
    _obstacle_pmf_into(mu, points, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, table)
    return mu


@njit(**_JIT)
def _obstacle_pmf_into(mu, points, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, table):
    """tμ_o^{hi} of every height into ``mu`` (H, K) (reference: fpm.mu_obstacle_heights on fpm.notch_bins and
    fpm.paint_max): each height's points with its own circles (``blocks``: the (start, end) circle rows of each
    height, end = start where a height has none), the depth a(p) from the clearance to the height's circles, the
    blocked run of bins of each (point, circle) pair of depth > 0 (its ends guessed with :func:`_atan2_guess`, then
    corrected bin by bin with fpm.notch_bins' test, so the very bins of the reference), marked straight into the
    sparse table of fpm.paint_max (each run's start taken modulo K: a run is at most K/2 + 1 bins, so a row of K +
    K/2 + 4 bins holds it, and its end past K folds back onto the start at the end), 1 − the max depth per bin, 0
    outside the field of view. Points at ``within`` or farther from the robot's centre are left out first (pass
    d_inf + the model's reach, or inf: such a point has depth 0 and paints nothing). ``table``: a flat workspace of
    at least (floor(log2 K) + 2) · H · (K + K/2 + 4) + 1 (overwritten; a level is zeroed when first used; the last
    cell takes the writes of the pairs that block no bin, so that the loop over pairs has no branch). Every pair
    writes its two cells, with no merging of repeated runs: the max of the depths is the same in any order."""
    n_h, n_p = points.shape[0], points.shape[1]
    k = len(ux)
    inv_step = k / TWO_PI
    width = k + k // 2 + 4
    size = n_h * width
    dummy = (_floor_log2(k) + 2) * size  # the cell after every level: a pair that blocks no bin writes there
    if len(table) <= dummy:
        raise ValueError("obstacle_pmf: the table is smaller than fpm.paint_workspace makes it")
    n_log = len(_LOG2)
    n_lev = 1
    table[:size] = 0.0
    scale = influence - d_s
    w2 = within * within
    work = np.empty((6, n_p))  # the scratch rows, one allocation of each kind (docs/method.md §13)
    near_x, near_y, clear, xs, ys, dep = work[0], work[1], work[2], work[3], work[4], work[5]
    iwork = np.empty((2, n_p), dtype=np.int64)
    j1s, j2s = iwork[0], iwork[1]
    sure = np.empty(n_p, dtype=np.bool_)
    margin = GUESS_MARGIN_RAD * inv_step
    for h in range(n_h):
        s, e = blocks[h, 0], blocks[h, 1]
        if e == s:
            continue
        n_near = 0
        for p in range(n_p):  # the points nearer than ``within``: the others have depth 0 (fpm.near_points)
            x, y = points[h, p, 0], points[h, p, 1]
            if x * x + y * y < w2:
                near_x[n_near] = x
                near_y[n_near] = y
                n_near += 1
        clear[:n_near] = np.inf
        for c in range(s, e):  # the clearance of the height's model to each point: vectorised over points
            cx, cy, r = cxy[c, 0], cxy[c, 1], cr[c]
            for p in range(n_near):
                dx = near_x[p] - cx
                dy = near_y[p] - cy
                gap = math.sqrt(dx * dx + dy * dy) - r
                clear[p] = gap if gap < clear[p] else clear[p]
        n = 0
        for p in range(n_near):  # the points of depth > 0
            a = (influence - clear[p]) / scale
            if a > 1.0:
                a = 1.0
            if a > 0.0:  # (depth 0 or nan paints nothing)
                xs[n] = near_x[p]
                ys[n] = near_y[p]
                dep[n] = a
                n += 1
        row = h * width
        for c in range(s, e):
            cx, cy, reach = cxy[c, 0], cxy[c, 1], cr[c] + d_s
            top = 0  # the highest level of the sparse table these pairs use
            for i in range(n):  # each pair's guessed run and its two cells of the table: no branches, vectorised
                qx, qy, q2, cc, lo_f, hi_f = _run_guess(xs[i], ys[i], cx, cy, reach, inv_step)
                fl = math.floor(lo_f)
                hi = math.floor(hi_f)
                f_lo = lo_f - fl
                f_hi = hi_f - hi
                lo = fl + 1.0 if f_lo > 0.0 else fl  # ceil
                ln = int(hi - lo) + 1
                # sure: both ends more than GUESS_MARGIN_RAD from a bin, so no guess error moves them
                ok = (f_lo > margin) & (f_lo < 1.0 - margin) & (f_hi > margin) & (f_hi < 1.0 - margin)
                sure[i] = ok & (ln < n_log)
                paints = ln > 0
                ln = ln if paints & (ln < n_log) else 1
                lev = _LOG2[ln]
                top = lev if lev > top else top
                j1 = lev * size + row + _bin(int(lo), k)
                j1s[i] = j1 if paints else dummy
                j2s[i] = j1 + ln - (1 << lev) if paints else dummy
            for i in range(n):  # the exact ends where the guess was not sure (about 1 pair in 200), bin by bin
                if sure[i]:
                    continue
                qx, qy, q2, cc, lo_f, hi_f = _run_guess(xs[i], ys[i], cx, cy, reach, inv_step)
                limit = cc - tolerance * math.sqrt(q2)
                lo, hi = int(math.ceil(lo_f)), int(math.floor(hi_f))
                if _blocks(ux, uy, lo - 1, k, qx, qy, limit):  # the run starts earlier: walk down to its start
                    lo -= 1
                    while _blocks(ux, uy, lo - 1, k, qx, qy, limit):
                        lo -= 1
                else:  # walk up to the first blocked bin, at most one past the guessed end
                    while lo <= hi + 1 and not _blocks(ux, uy, lo, k, qx, qy, limit):
                        lo += 1
                if _blocks(ux, uy, hi + 1, k, qx, qy, limit):  # the run ends later: walk up to its end
                    hi += 1
                    while _blocks(ux, uy, hi + 1, k, qx, qy, limit):
                        hi += 1
                else:
                    while hi >= lo and not _blocks(ux, uy, hi, k, qx, qy, limit):
                        hi -= 1
                if hi < lo:  # narrower than a bin, between two bins: blocks none
                    j1s[i] = j2s[i] = dummy
                    continue
                ln = hi - lo + 1
                lev = _LOG2[ln] if ln < n_log else _floor_log2(ln)
                top = lev if lev > top else top
                j1 = lev * size + row + _bin(lo, k)
                j1s[i] = j1
                j2s[i] = j1 + ln - (1 << lev)
            while n_lev <= top:  # first use of a level: zero it
                table[n_lev * size : (n_lev + 1) * size] = 0.0
                n_lev += 1
            for i in range(n):  # the runs into the table: the max of the depths on each run's two cells
                a = dep[i]
                j = j1s[i]
                table[j] = a if a > table[j] else table[j]
                j = j2s[i]
                table[j] = a if a > table[j] else table[j]
    for lev in range(n_lev - 1, 0, -1):
        half_b = 1 << (lev - 1)
        below = table[(lev - 1) * size : lev * size]
        this = table[lev * size : (lev + 1) * size]
        for j in range(size):
            v = this[j]
            b = below[j]
            below[j] = v if v > b else b
        shifted = below[half_b:]  # (indices from 0: numba's wraparound test on j + half_b would stop vectorising)
        for j in range(size - half_b):
            v = this[j]
            b = shifted[j]
            shifted[j] = v if v > b else b
    tail = width - k
    for r in range(n_h):
        o = r * width
        for j in range(k):
            v = table[o + j]
            if j < tail:
                v = max(v, table[o + k + j])
            mu[r, j] = 0.0 if outside_fov[r, j] else 1.0 - v


# ---------------------------------------------------------------------------------------------
# L_a (reference: fpm.movable_widths) and the turning limit (fpm.turn_clearance, fpm.turn_limit_factor)


@njit(**_JIT)
def movable_widths(points, c, s, lookahead, range_m):
    n_g = points.shape[0]
    la, left, right = np.empty(n_g), np.empty(n_g), np.empty(n_g)
    _movable_widths_into(la, left, right, points, c, s, lookahead, range_m)
    return la, left, right


@njit(**_JIT)
def _movable_widths_into(la, left, right, points, c, s, lookahead, range_m):
    """:func:`movable_widths` into ``la``, ``left`` and ``right`` (G each)."""
    n_g, n_p = points.shape[0], points.shape[1]
    for g in range(n_g):
        lf = np.inf
        rt = np.inf
        for p in range(n_p):
            x, y = points[g, p, 0], points[g, p, 1]
            along = x * c + y * s
            if along > 0 and along <= lookahead and x < FAR_M:  # (a padding point is never ahead)
                lat = y * c - x * s
                if lat > 0:
                    if lat < lf:
                        lf = lat
                elif lat < 0:
                    if -lat < rt:
                        rt = -lat
        if lf == np.inf:
            lf = range_m[g]
        if rt == np.inf:
            rt = range_m[g]
        left[g] = lf
        right[g] = rt
        la[g] = lf + rt


@njit(**_JIT)
def turn_limit(centres, radii, points, cos_a, sin_a, clearance_m):
    """The turning-limit factor from the clearances at the angles (cos_a, sin_a) (n + 1 of them) of the points
    that can limit it: within the model's reach + ``clearance_m`` of the centre (fpm.turn_limit_factor)."""
    reach = -np.inf
    for ci in range(len(radii)):
        reach = max(reach, math.hypot(centres[ci, 0], centres[ci, 1]) + radii[ci])
    reach += clearance_m
    n_pts = points.shape[0]
    near = np.empty(n_pts, dtype=np.int64)
    m = 0
    r2 = reach * reach
    for p in range(n_pts):
        x, y = points[p, 0], points[p, 1]
        if x * x + y * y <= r2:
            near[m] = p
            m += 1
    if m == 0:
        return 1.0
    n_a = len(cos_a)
    n = n_a - 1
    floor = clearance_m
    for i in range(n_a):
        c, s = cos_a[i], sin_a[i]
        best = np.inf
        for ci in range(len(radii)):
            ox = c * centres[ci, 0] - s * centres[ci, 1]
            oy = s * centres[ci, 0] + c * centres[ci, 1]
            r = radii[ci]
            for q in range(m):
                p = near[q]
                dx = points[p, 0] - ox
                dy = points[p, 1] - oy
                d = math.sqrt(dx * dx + dy * dy) - r
                if d < best:
                    best = d
        if i == 0:
            if best < floor:
                floor = best
        elif best < floor:
            return (i - 1) / n
    return 1.0


# ---------------------------------------------------------------------------------------------
# The small per-step PMFs (references: fpm.mu_goal, fpm.orientation_score, fpm.robot_width, fpm.mu_obstacle_rot)
# and the memory (memory.PointMemory.update, memory.moving_points)


@njit(**_JIT)
def _angular_distance1(a, b):
    """fpm.angular_distance of two angles: min(|a − b|, 2π − |a − b|)."""
    d = abs(a - b)
    e = TWO_PI - d
    return d if d <= e else e


#: the constant arrays of control_step and translation_step, in the order kernels.pack packs them (translation_step
#: reads the first eight, the scalars and the table); the last, "table", is not constant but the obstacle PMF's
#: workspace (fpm.paint_workspace_size of the controller's heights and grid): each controller's own, where an argument
#: of its own would cost a call 0.1–0.2 µs (docs/method.md §13)
CONTROL_ARRAYS = (
    "cxy", "cr", "blocks", "ux", "uy", "outside_fov", "taper", "phi", "alpha", "width_facing", "rot_multi", "circ_xy",
    "circ_r", "circ_blocks", "cos_phi", "sin_phi", "omega_k", "turn_cos", "turn_sin", "turn_off", "turn_matters",
    "scalars", "table",
)  # fmt: skip

#: the numbers of control_step and translation_step that change only with the parameters, the limits and the model,
#: in the order of the pack's "scalars" array (float64; True/False as 1/0): translation_step reads the first nine
#: and the goal PMF's two (ε, η).
#: As one array in the pack they cost nothing to pass; as 22 arguments they cost about 1 µs a call to unbox.
CONTROL_SCALARS = (
    "within", "d_s", "influence", "tolerance", "recovery_s", "hold", "hold_rad", "penalty", "travel_tie", "footprint",
    "lookahead", "d_r", "rot_travel", "zeta_n", "step", "tie_tolerance", "turn_on", "keep", "accel_max", "alpha_max",
    "v_max", "v_min", "epsilon", "eta",
)  # fmt: skip
_SCALARS = CONTROL_ARRAYS.index("scalars")  # the numbers' place in the pack
_TABLE = CONTROL_ARRAYS.index("table")  # the workspace's


@njit(**_JIT)
def _translation_arrays(fp, ip, bp):
    """The translation's constant arrays out of their pack (CONTROL_ARRAYS' first eight)."""
    return (
        _view2(fp, ip, 0), _view1(fp, ip, 1), _view2(ip, ip, 2), _view1(fp, ip, 3), _view1(fp, ip, 4),
        _view2(bp, ip, 5), _view2(fp, ip, 6), _view1(fp, ip, 7),
    )  # fmt: skip


@njit(**_JIT)
def _translation_scalars(fp, ip):
    """The translation's constant numbers out of the pack's scalars (CONTROL_SCALARS' first nine)."""
    k = _view1(fp, ip, _SCALARS)
    return k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8]


@njit(**_JIT)
def _goal_heights(fp, ip, distance):
    """fpm.goal_heights (eqs. 1–2) with ε and η from the pack's scalars: the triangle's top g_a = min(1, D/ε) and
    foot g_b = η·g_a, the same operations."""
    k = _view1(fp, ip, _SCALARS)
    g_a = min(1.0, distance / k[22])
    return g_a, k[23] * g_a


@njit(**_JIT)
def translation_step(
    points, phi_g, dist, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref, fp, ip, bp
):  # fmt: skip
    """:func:`_translation_into` new arrays: returns tμ_o^{hi}, (tμ_o, tμ_g, tμ_mix, weight) as rows, k and the
    state after the step. The constant arrays and numbers packed (kernels.pack) in the order of CONTROL_ARRAYS
    and CONTROL_SCALARS, the obstacle PMF's workspace with them; ``dist``: the goal's distance
    (:func:`_goal_heights`)."""
    cxy, cr, blocks, ux, uy, outside_fov, taper, phi = _translation_arrays(fp, ip, bp)
    table = _view1(fp, ip, _TABLE)
    g_a, g_b = _goal_heights(fp, ip, dist)
    within, d_s, influence, tolerance, recovery_s, hold, hold_rad, penalty, tie_tolerance = _translation_scalars(fp, ip)
    mu_h = np.empty((points.shape[0], len(phi)))
    out = np.empty((4, len(phi)))
    k, state = _translation_into(
        mu_h, out, points, phi_g, g_a, g_b, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref, table,
        within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, taper, phi, recovery_s, hold,
        hold_rad, penalty, tie_tolerance,
    )  # fmt: skip
    return mu_h, out, k, state


@njit(**_JIT)
def _translation_into(
    mu_h, out, points, phi_g, g_a, g_b, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref, table, within,
    cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, taper, phi, recovery_s, hold, hold_rad, penalty,
    tie_tolerance
):  # fmt: skip
    """The translational decision of one control step from the points (reference: the translation part of
    Controller.step, fpm.mu_obstacle_heights (:func:`obstacle_pmf`), Controller._travel_hysteresis,
    fpm.travel_weight and fpm.defuzzify_translation; docs/method.md §5, §7.9): tμ_o^{hi} painted, times the
    view-edge ``taper`` (an empty array: none), tμ_o (eq. 3), tμ_g (eqs. 1–2), tμ_mix; where ``may_start`` (stuck,
    no recovery running, a last travel direction ``hold_yaw``), the stuck recovery's start: the best way more than
    90° from the way it got stuck on; the travel weight (around ``hold_yaw``, halved within 90° of ``stuck_yaw``
    while a recovery runs; none without ``hold_yaw``) and φ_out = argmax tμ_mix·weight with fpm.best_direction's
    ties around ``ref``. World yaws are nan for None. The arguments from ``within`` on change only with the
    scene and the parameters (the controller keeps them as one tuple). Writes tμ_o^{hi} into ``mu_h`` (H, K) and
    (tμ_o, tμ_g, tμ_mix, weight) into the rows of ``out`` (4, K); returns k and (hold_yaw, stuck_yaw,
    recovery_until, started) after the step. k = −1 where the ties
    need the reference's side sums (an exact tie on both sides of ``ref`` with the goal at ``ref``: the caller asks
    fpm.best_direction), −2 where the recovery's choice does (the caller runs the reference's step)."""
    k_n = len(phi)
    n_rows = points.shape[0]
    _obstacle_pmf_into(mu_h, points, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, table)
    if taper.shape[0] > 0:
        for r in range(n_rows):
            for i in range(k_n):
                mu_h[r, i] *= taper[r, i]
    out[1] = mu_goal(phi, phi_g, g_a, g_b)
    _integrate_mix(mu_h, out[1], out[0], out[2])
    started = False
    if may_start:  # Controller._travel_hysteresis: a way out on the other side, if there is one
        away = _wrap1(hold_yaw - yaw)
        cand = np.empty(k_n)
        for i in range(k_n):
            cand[i] = out[2, i] if _angular_distance1(phi[i], away) > 0.5 * math.pi + 1e-9 else 0.0
        k = _best_direction(cand, phi, phi_g, 0.0, phi_g)
        if k < 0:
            return -2, (hold_yaw, stuck_yaw, recovery_until, False)
        if cand[k] > 0:
            stuck_yaw = hold_yaw
            hold_yaw = yaw + phi[k]
            recovery_until = t_s + recovery_s
            started = True
    weighted = hold_yaw == hold_yaw and (hold > 0 or penalty > 0)  # Controller._weight_args
    prev_rel = _wrap1(hold_yaw - yaw) if weighted else 0.0
    back_rel = _wrap1(stuck_yaw - yaw) if t_s < recovery_until and stuck_yaw == stuck_yaw else np.nan
    score = np.empty(k_n)
    for i in range(k_n):
        wt = 1.0
        if weighted:
            d = _angular_distance1(phi[i], prev_rel)
            x = 1.0 - d / hold_rad
            wt = 0.0 if not x > 0.0 else x  # np.maximum(0, ·)
            wt *= hold
            wt += 1.0
            if penalty > 0:
                wt -= penalty if d > 0.5 * math.pi + 1e-9 else 0.0
            if back_rel == back_rel and _angular_distance1(phi[i], back_rel) < 0.5 * math.pi - 1e-9:
                wt *= 0.5
        out[3, i] = wt
        score[i] = out[2, i] * wt if weighted else out[2, i]
    k = _best_direction(score, phi, ref, tie_tolerance, phi_g)
    return k, (hold_yaw, stuck_yaw, recovery_until, started)


@njit(**_JIT)
def _integrate_mix(rows, goal, integrated, mixed):
    """Eq. (3), the logical product of the rows (fpm.integrate), into ``integrated``, and its logical product
    with the goal PMF (np.minimum(goal, integrated)) into ``mixed``; whether any direction is open (> 0)."""
    open_any = False
    for i in range(rows.shape[1]):
        v = rows[0, i]
        for r in range(1, rows.shape[0]):
            if rows[r, i] < v:
                v = rows[r, i]
        integrated[i] = v
        open_any = open_any or v != 0.0
        m = goal[i]
        mixed[i] = m if m < v else v
    return open_any


@njit(**_JIT)
def _best_direction(score, phi, ref, tie_tolerance, goal):
    """fpm.best_direction, or −1 where its last tie rule needs the side sums (numpy's pairwise sum)."""
    k_n = len(score)
    best = score[0]
    for i in range(1, k_n):
        if score[i] > best:
            best = score[i]
    floor = best * (1.0 - max(tie_tolerance, 1e-9)) - 1e-12
    n_c = 0
    first = -1
    dmin = np.inf
    for i in range(k_n):
        if score[i] >= floor:
            n_c += 1
            if first < 0:
                first = i
            d = abs(_wrap1(phi[i] - ref))
            if d < dmin:
                dmin = d
    if n_c == 1:
        return first
    n_near = 0
    near0 = -1
    for i in range(k_n):
        if score[i] >= floor and abs(_wrap1(phi[i] - ref)) <= dmin + 1e-9:
            n_near += 1
            if near0 < 0:
                near0 = i
    if n_near == 1:
        return near0
    g = _wrap1(goal - ref)
    if abs(g) < 1e-9:
        return -1
    want = 1.0 if g >= 0 else -1.0  # (|g| > 1e-12 here)
    for i in range(k_n):
        if score[i] >= floor and abs(_wrap1(phi[i] - ref)) <= dmin + 1e-9:
            o = _wrap1(phi[i] - ref)
            sg = 1.0 if o > 0 else (-1.0 if o < 0 else 0.0)
            if sg == want:
                return i
    return near0


@njit(**_JIT)
def _wrap1(a):
    """angles.wrap of one angle."""
    return (a + math.pi) % TWO_PI - math.pi


@njit(**_JIT)
def _on_side(phi_i, phi_g, side):
    """Whether the front turned to ``phi_i`` lies on ``side`` (±1) of the goal direction (np.sign(wrap(·)) == side)."""
    w = _wrap1(phi_i - phi_g)
    return (w > 0.0 and side == 1.0) or (w < 0.0 and side == -1.0)


@njit(**_JIT)
def rotation_step(
    groups, c, s, lookahead, alpha, width_facing, rot_multi, d_s, d_r, circ_xy, circ_r, circ_blocks, cos_phi,
    sin_phi, phi, phi_g, rmu_g, zeta_n, step, tie_tolerance, target_yaw, turn_side, yaw
):  # fmt: skip
    """:func:`_rotation_into` new arrays: returns (la, left, right) as rows, need, rμ_o per group, (rμ_o, rμ_mix,
    h) as rows, k, and the new target_yaw and turn_side."""
    rmu_o_g = np.empty((groups.shape[0], len(phi)))
    pmf = np.empty((3, len(phi)))
    g_out = np.empty((3, groups.shape[0]))
    need = np.empty(groups.shape[0], dtype=np.bool_)
    k, target, side = _rotation_into(
        g_out, need, rmu_o_g, pmf, groups, c, s, lookahead, alpha, width_facing, rot_multi, d_s, d_r, circ_xy, circ_r,
        circ_blocks, cos_phi, sin_phi, phi, phi_g, rmu_g, zeta_n, step, tie_tolerance, target_yaw, turn_side, yaw,
    )  # fmt: skip
    return g_out, need, rmu_o_g, pmf, k, target, side


@njit(**_JIT)
def _rotation_into(
    g_out, need, rmu_o_g, pmf, groups, c, s, lookahead, alpha, width_facing, rot_multi, d_s, d_r, circ_xy, circ_r,
    circ_blocks, cos_phi, sin_phi, phi, phi_g, rmu_g, zeta_n, step, tie_tolerance, target_yaw, turn_side, yaw
):  # fmt: skip
    """The rotational decision of one control step (reference: the rotation part of Controller.step and
    Controller._choose_orientation, docs/method.md §6, §7.2): L_a per group (``c``, ``s``: cos and sin of φ_g),
    eq. (5), rμ_o per group (eq. 6, over the group's circles ``circ_blocks``), rμ_o, rμ_mix with ``rmu_g``, h
    (eq. 7) and ψ_ori's index with its tie rules. ``target_yaw`` nan and ``turn_side`` 0 stand for None.
    Writes (la, left, right) per group into the rows of ``g_out`` (3, G), whether each group needs rotation into
    ``need`` (G), rμ_o per group into ``rmu_o_g`` (G, K) and (rμ_o, rμ_mix, h) into the rows of ``pmf`` (3, K);
    returns k and the new target_yaw and turn_side."""
    n_g = groups.shape[0]
    k_n = len(phi)
    la, left, right = g_out[0], g_out[1], g_out[2]
    _movable_widths_into(la, left, right, groups, c, s, lookahead, alpha)
    rmu_o_g[:] = 1.0
    any_need = False
    for g in range(n_g):
        need[g] = rot_multi[g] and la[g] < width_facing[g] + 2.0 * d_s + d_r
        if need[g]:
            any_need = True
            b0, b1 = circ_blocks[g, 0], circ_blocks[g, 1]
            rw = robot_width(circ_xy[b0:b1], circ_r[b0:b1], cos_phi, sin_phi, -s, c)
            _mu_obstacle_rot_into(rmu_o_g[g], la[g], rw, d_s, d_r)
    open_any = _integrate_mix(rmu_o_g, rmu_g, pmf[0], pmf[1])
    _orientation_score_into(pmf[2], pmf[1], zeta_n, step)
    h = pmf[2]
    if any_need and not open_any:  # no orientation keeps d_s: hold the orientation (Controller.step)
        k = 0
        for i in range(1, k_n):
            if abs(phi[i]) < abs(phi[k]):
                k = i
        return k, np.nan, turn_side
    best = h[0]
    for i in range(1, k_n):
        if h[i] > best:
            best = h[i]
    if not any_need:  # the best, ties to the one closest to the goal
        k = -1
        dk = np.inf
        for i in range(k_n):
            if h[i] >= best - 1e-12:
                d = abs(_wrap1(phi[i] - phi_g))
                if d < dk:
                    dk, k = d, i
        return k, np.nan, 0.0
    floor = best * (1.0 - tie_tolerance) - 1e-12
    if turn_side == 0.0:  # fixed when the turn starts: the front turns toward the nearer side of the gap
        i = -1
        mg = np.inf
        for g in range(n_g):
            m = la[g] - width_facing[g] if need[g] else np.inf
            if i < 0 or m < mg:
                i, mg = g, m
        turn_side = -1.0 if right[i] < left[i] else 1.0
    on_side = False  # the pool: the near-best on the turn's side, if there are any, else all the near-best
    for i in range(k_n):
        if h[i] >= floor and _on_side(phi[i], phi_g, turn_side):
            on_side = True
            break
    k = -1
    if target_yaw == target_yaw:  # closest to the previous step's choice
        ref = _wrap1(target_yaw - yaw)
        dk = np.inf
        for i in range(k_n):
            if h[i] >= floor and (not on_side or _on_side(phi[i], phi_g, turn_side)):
                d = abs(_wrap1(phi[i] - ref))
                if d < dk:
                    dk, k = d, i
    else:
        hk = -np.inf
        for i in range(k_n):
            if h[i] >= floor and (not on_side or _on_side(phi[i], phi_g, turn_side)):
                if k < 0 or h[i] > hk:
                    hk, k = h[i], i
    return k, _wrap1(yaw + phi[k]), turn_side


@njit(**_JIT)
def control_step(
    rows, g_out, need, points, phi_g, dist, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref, target_yaw,
    turn_side, dt, vel_x, vel_y, omega_prev, fp, ip, bp
):  # fmt: skip
    """The whole decision of one control step from the stacked points (reference: Controller.step from the points
    on): :func:`translation_step`, then :func:`rotation_step` on the same points (one group of all of them when
    ``footprint``) with rμ_g peaked at φ_g, or at φ_out when ``rot_travel``, then ω of eq. (8) from ``omega_k``
    and, when ``turn_on`` and ω ≠ 0, the turning limit of every group whose ``turn_matters`` (docs/method.md §7.4:
    fpm.turn_limit_factor over the sweep's angles ``turn_cos``/``turn_sin`` [turn_off[k], turn_off[k + 1]),
    clearance ``keep``). Every PMF goes into a row of ``rows`` (H + G + 8, K; G = 1 when ``footprint``, else H):
    tμ_o^{hi} (H rows), tμ_o, tμ_g, tμ_mix, the weight, rμ_g, rμ_o per group (G rows), rμ_o, rμ_mix and h (one
    array filled in place, where each array handed back to Python would cost a call into it); (la, left, right) per
    group into the rows of ``g_out`` (3, G) and whether each group needs rotation into ``need`` (G; all False
    where the rotation is not run). Returns the translation's k and state, the rotation's k, the new target_yaw
    and turn_side, ω and the turning limit's factor, and the command after the acceleration limits
    (:func:`accelerate`, from the time step ``dt`` and the last command (vel_x, vel_y), ``omega_prev``: (v, φ, ω,
    vx, vy), nan where the caller must apply them itself: where the translation's k is not ≥ 0). Where the
    translation's k is −2 (the recovery's choice is the reference's to make), or −1 (a tie for the reference to
    break) with ``rot_travel``, the rotation is not run (its k is −1: the caller runs it, or the whole step, in the
    reference's way). The constant arrays and numbers come packed (kernels.pack), in the order of CONTROL_ARRAYS
    and CONTROL_SCALARS. ``dist``: the goal's distance (:func:`_goal_heights`); cos and sin of φ_g are libm's, as
    Python's math takes them."""
    cxy, cr, blocks, ux, uy, outside_fov, taper, phi = _translation_arrays(fp, ip, bp)
    table = _view1(fp, ip, _TABLE)
    g_a, g_b = _goal_heights(fp, ip, dist)
    c, s = math.cos(phi_g), math.sin(phi_g)
    within, d_s, influence, tolerance, recovery_s, hold, hold_rad, penalty, travel_tie = _translation_scalars(fp, ip)
    k_s = _view1(fp, ip, _SCALARS)
    footprint, lookahead, d_r, rot_travel = k_s[9] != 0.0, k_s[10], k_s[11], k_s[12] != 0.0
    zeta_n, step, tie_tolerance, turn_on, keep = int(k_s[13]), k_s[14], k_s[15], k_s[16] != 0.0, k_s[17]
    accel_max, alpha_max, v_max, v_min = k_s[18], k_s[19], k_s[20], k_s[21]
    alpha, width_facing, rot_multi = _view1(fp, ip, 8), _view1(fp, ip, 9), _view1(bp, ip, 10)
    circ_xy, circ_r, circ_blocks = _view2(fp, ip, 11), _view1(fp, ip, 12), _view2(ip, ip, 13)
    cos_phi, sin_phi, omega_k, turn_cos, turn_sin = (
        _view1(fp, ip, 14), _view1(fp, ip, 15), _view1(fp, ip, 16), _view1(fp, ip, 17), _view1(fp, ip, 18)
    )  # fmt: skip
    turn_off, turn_matters = _view1(ip, ip, 19), _view1(bp, ip, 20)
    n_h, n_p = points.shape[0], points.shape[1]
    groups = points.reshape((1, n_h * n_p, 2)) if footprint else points
    n_g = groups.shape[0]
    if rows.shape[0] != n_h + n_g + 8 or rows.shape[1] != len(phi):
        raise ValueError("control_step: rows must be (H + G + 8, K)")
    if g_out.shape[0] != 3 or g_out.shape[1] != n_g or need.shape[0] != n_g:
        raise ValueError("control_step: g_out must be (3, G) and need (G,)")
    out = rows[n_h : n_h + 4]
    k_t, state = _translation_into(
        rows[:n_h], out, points, phi_g, g_a, g_b, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref,
        table, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, taper, phi, recovery_s, hold,
        hold_rad, penalty, travel_tie,
    )  # fmt: skip
    rmu_g = rows[n_h + 4]
    none = (np.nan, np.nan, np.nan, np.nan, np.nan)
    if k_t == -2 or (rot_travel and k_t < 0):
        rmu_g[:] = out[1]
        need[:] = False
        return k_t, state, -1, target_yaw, turn_side, 0.0, 1.0, none
    peak = phi[k_t] if rot_travel else phi_g
    rmu_g[:] = out[1] if peak == phi_g else mu_goal(phi, peak, g_a, g_b)
    k, target, side = _rotation_into(
        g_out, need, rows[n_h + 5 : n_h + 5 + n_g], rows[n_h + 5 + n_g :], groups, c, s, lookahead, alpha, width_facing,
        rot_multi, d_s, d_r, circ_xy, circ_r, circ_blocks, cos_phi, sin_phi, phi, phi_g, rmu_g, zeta_n, step,
        tie_tolerance, target_yaw, turn_side, yaw,
    )  # fmt: skip
    omega = omega_k[k]
    factor = 1.0
    if omega != 0.0 and turn_on:
        a0, a1 = turn_off[k], turn_off[k + 1]
        for g in range(n_g):
            if factor == 0.0:
                break
            b0, b1 = circ_blocks[g, 0], circ_blocks[g, 1]
            if not turn_matters[g] or b1 == b0:
                continue
            f = turn_limit(circ_xy[b0:b1], circ_r[b0:b1], groups[g], turn_cos[a0:a1], turn_sin[a0:a1], keep)
            factor = f if f < factor else factor
    cmd = none
    if k_t >= 0:  # Controller._translation_result's v, then Controller._accelerate
        v = out[2, k_t] * (v_max - v_min) + v_min
        cmd = accelerate(v, phi[k_t], omega * factor, factor < 1.0, out[0], yaw, dt, vel_x, vel_y, omega_prev,
                         accel_max, alpha_max, v_max, v_min, phi[0], step, len(phi))  # fmt: skip
    return k_t, state, k, target, side, omega, factor, cmd


@njit(**_JIT)
def _dl_mul(x, y):
    """x·y as hi + lo exactly (Dekker's product on Veltkamp's split; no fused multiply-add)."""
    t = x * 134217729.0  # 2**27 + 1
    xh = t - (t - x)
    xl = x - xh
    t = y * 134217729.0
    yh = t - (t - y)
    yl = y - yh
    z = x * y
    return z, xh * yh - z + xh * yl + xl * yh + xl * yl


@njit(**_JIT)
def py_hypot(x, y):
    """Python's math.hypot(x, y), bit for bit: CPython's vector_norm (scaled, lossless squares and sums, one
    differential correction). libm's hypot, which numba's math.hypot calls, differs from it in the last bit for
    about 1 pair in 170 (tests/test_kernels.py compares them)."""
    ax, ay = abs(x), abs(y)
    if math.isinf(ax) or math.isinf(ay):
        return math.inf
    if math.isnan(ax) or math.isnan(ay):
        return math.nan
    big = ax if ax > ay else ay
    if big == 0.0:
        return big
    _, max_e = math.frexp(big)
    if max_e < -1023:  # subnormal: ldexp(1, -max_e) would overflow
        return 2.2250738585072014e-308 * py_hypot(ax / 2.2250738585072014e-308, ay / 2.2250738585072014e-308)
    scale = math.ldexp(1.0, -max_e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for v in (ax, ay):
        v *= scale
        hi, lo = _dl_mul(v, v)
        z = csum + hi  # dl_fast_sum(csum, hi)
        frac2 += (csum - z) + hi
        csum = z
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _dl_mul(-h, h)
    z = csum + hi
    frac2 += (csum - z) + hi
    csum = z
    frac1 += lo
    v = csum - 1.0 + (frac1 + frac2)
    h += v / (2.0 * h)
    return h / scale


@njit(**_JIT)
def accelerate(
    v, phi_out, omega, turn_limited, mu_o, yaw, dt, vel_x, vel_y, omega_prev, accel_max, alpha_max, v_max, v_min,
    phi0, step, k_n
):  # fmt: skip
    """Controller._accelerate (docs/method.md §7.9): the command (v, φ_out, ω) after the acceleration limits, from
    the last command's velocity (vel_x, vel_y) (world frame) and ω; ``dt`` the time since the last command.
    Returns (speed, φ_cmd, ω, vx, vy): the last two are the new command's velocity, world frame."""
    ax, ay = v * math.cos(yaw + phi_out), v * math.sin(yaw + phi_out)
    if accel_max > 0 and dt > 0:
        dx, dy = ax - vel_x, ay - vel_y
        d = py_hypot(dx, dy)
        room = accel_max * dt
        if d > room:
            ax, ay = vel_x + dx * room / d, vel_y + dy * room / d
    speed = py_hypot(ax, ay)
    if speed > 1e-9:
        phi_cmd = _wrap1(math.atan2(ay, ax) - yaw)
        k = int(round((phi_cmd - phi0) / step)) % k_n
        grade = mu_o[k]
        cap = grade * (v_max - v_min) + v_min if grade > 0 else 0.0
        if speed > cap:  # brake at once: toward an obstacle, or toward the unseen
            ax, ay = ax * cap / speed, ay * cap / speed
            speed = cap
    else:
        phi_cmd, speed, ax, ay = phi_out, 0.0, 0.0, 0.0
    w = omega
    if alpha_max > 0 and dt > 0:
        room = alpha_max * dt
        w = min(max(omega, omega_prev - room), omega_prev + room)
        if turn_limited and (w * omega < 0 or abs(w) > abs(omega)):
            w = omega  # the turning limit cut ω for clearance: that binds over the acceleration
    return speed, phi_cmd, w, ax, ay


@njit(**_JIT)
def wrap(a):
    """angles.wrap: (a + π) mod 2π − π, the floored modulo of numpy and Python."""
    out = np.empty(len(a))
    for i in range(len(a)):
        out[i] = _wrap1(a[i])
    return out


@njit(**_JIT)
def mu_goal(phi, phi_goal, g_a, g_b):
    q = (g_a - g_b) / math.pi
    out = np.empty(len(phi))
    for i in range(len(phi)):
        d = abs(phi[i] - phi_goal)
        e = TWO_PI - d
        out[i] = g_a - q * (d if d <= e or e != e else e)
    return out


@njit(**_JIT)
def orientation_score(mu, n, step):
    out = np.empty(len(mu))
    _orientation_score_into(out, mu, n, step)
    return out


@njit(**_JIT)
def _orientation_score_into(out, mu, n, step):
    """:func:`orientation_score` into ``out`` (K)."""
    k = len(mu)
    if n == 0:
        for i in range(k):
            out[i] = mu[i] * step
        return
    c = np.empty(k + 2 * n + 1)
    c[0] = 0.0
    acc = 0.0
    # the cumulative sum over ext = mu[-n:], mu, mu[:n], in that order (n <= k: the caller's reference case else)
    tail = mu[k - n :]
    for j in range(n):
        acc += tail[j]
        c[j + 1] = acc
    body = c[n + 1 :]
    for j in range(k):
        acc += mu[j]
        body[j] = acc
    rest = c[n + k + 1 :]
    for j in range(n):
        acc += mu[j]
        rest[j] = acc
    for i in range(k):
        out[i] = (c[2 * n + 1 + i] - c[i]) * step


@njit(**_JIT)
def robot_width(centres, radii, cos_psi, sin_psi, nx, ny):
    n_c = len(radii)
    k = len(cos_psi)
    a = np.empty(n_c)
    b = np.empty(n_c)
    for ci in range(n_c):
        a[ci] = nx * centres[ci, 0] + ny * centres[ci, 1]
        b[ci] = ny * centres[ci, 0] - nx * centres[ci, 1]
    out = np.empty(k)
    for i in range(k):
        hi = -np.inf
        lo = np.inf
        for ci in range(n_c):
            p = a[ci] * cos_psi[i] + b[ci] * sin_psi[i]
            hi = max(hi, p + radii[ci])
            lo = min(lo, p - radii[ci])
        out[i] = hi - lo
    return out


@njit(**_JIT)
def mu_obstacle_rot(la, widths, d_s, d_r):
    out = np.empty(len(widths))
    _mu_obstacle_rot_into(out, la, widths, d_s, d_r)
    return out


@njit(**_JIT)
def _mu_obstacle_rot_into(out, la, widths, d_s, d_r):
    """:func:`mu_obstacle_rot` into ``out``."""
    for i in range(len(widths)):
        room = la - widths[i] - 2.0 * d_s
        if d_r <= 0:
            out[i] = 1.0 if room >= 0 else 0.0
        else:
            v = room / d_r
            out[i] = 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)


@njit(**_JIT)
def _seen_free_many(x, y, m, ranges, first, res, full, tol, free, fs, sure):
    """memory.seen_free of the first ``m`` points (x, y), already moved into the scan's frame, into ``free``: the
    beams either side of each bearing both reach past the point by more than ``tol``. The bearings come from
    :func:`_atan2_guess` in one pass without branches (vectorised); where a guess lies within GUESS_MARGIN_RAD of
    a beam or of an end of the field of view, which no error of the guess could then cross, libm's arctangent
    decides (docs/method.md §13 on where it and numpy's may differ). ``fs``, ``sure``: scratch of at least ``m``."""
    n = ranges.shape[0]
    inv_res = 1.0 / res
    margin = GUESS_MARGIN_RAD * inv_res
    for i in range(m):
        f = (_atan2_guess(y[i], x[i]) - first) * inv_res
        d = f - math.floor(f)
        ok = (d >= margin) & (d <= 1.0 - margin)
        if not full:
            ok = ok & (abs(f) >= margin) & (abs(f - (n - 1)) >= margin)
        fs[i] = f
        sure[i] = ok
    for i in range(m):
        xi, yi = x[i], y[i]
        f = fs[i] if sure[i] else (math.atan2(yi, xi) - first) / res
        k = math.floor(f)
        if full:
            j = int(k) % n
            j1 = (j + 1) % n
        else:
            if not (f >= 0.0 and f <= n - 1.0):
                free[i] = False
                continue
            j = int(min(max(k, 0.0), n - 2.0))
            j1 = j + 1
        free[i] = min(ranges[j], ranges[j1]) > math.sqrt(xi * xi + yi * yi) + tol


@njit(**_JIT)
def moving_points(
    pts, cand, ranges_now, ranges_ref, cos, sin, range_m, first, res, full, c1, s1, tx1, ty1, c2, s2, tx2, ty2, tol,
    spread, min_evidence, reach, every
):  # fmt: skip
    """memory.moving_points for the points ``cand`` of ``pts`` (a mask over ``cand``): (c1, s1, tx1, ty1) takes
    the scan's frame into the reference one, (c2, ...) back; the reference scan's points are its ranges below
    ``range_m`` along the beams (cos, sin). Evidence is looked for only within ``spread`` of a candidate (all of
    it when ``every``): farther evidence counts for no candidate, so the answer is the same."""
    n_p, n_r, n_c = pts.shape[0], ranges_ref.shape[0], cand.shape[0]
    moving = np.empty(n_c, dtype=np.bool_)
    n_f, n_i, n_b = _motion_scratch(n_p, n_r, n_c)
    _moving_points_into(
        moving, np.empty(n_f), np.empty(n_i, dtype=np.int64), np.empty(n_b, dtype=np.bool_), pts, cand, ranges_now,
        ranges_ref, cos, sin, range_m, first, res, full, c1, s1, tx1, ty1, c2, s2, tx2, ty2, tol, spread,
        min_evidence, reach, every,
    )  # fmt: skip
    return moving


@njit(**_JIT)
def _motion_scratch(n_p, n_r, n_c):
    """How many floats, ints and bools of scratch :func:`_moving_points_into` takes for n_p points, n_r beams of the
    reference scan and n_c candidates."""
    n_m = max(n_p, n_r)
    return 4 * n_c + 2 * (n_p + n_r) + 3 * n_m, n_c + 1 + n_m, 2 * n_m


@njit(**_JIT)
def _moving_points_into(
    moving, fw, iw, bw, pts, cand, ranges_now, ranges_ref, cos, sin, range_m, first, res, full, c1, s1, tx1, ty1, c2,
    s2, tx2, ty2, tol, spread, min_evidence, reach, every
):  # fmt: skip
    """:func:`moving_points` into ``moving`` (n_c), its scratch carved out of ``fw``, ``iw`` and ``bw`` (floats, ints
    and bools, at least :func:`_motion_scratch` of each: one allocation of each kind for every height of a step
    instead of a dozen arrays each time, docs/method.md §13)."""
    n_p = pts.shape[0]
    n_r = ranges_ref.shape[0]
    n_c = cand.shape[0]
    moving[:] = False
    if ranges_now.shape[0] < 2 or n_c == 0:
        return
    n_m = max(n_p, n_r)
    sp2 = spread * spread
    r2 = reach * reach
    # the candidates in runs of consecutive points (a wall's, a person's), each run's box grown by the spread:
    # a cheap first test before the distance to each candidate of the run
    starts = iw[: n_c + 1]
    n_runs = 0
    for k in range(n_c):
        if k == 0 or cand[k] != cand[k - 1] + 1:
            starts[n_runs] = k
            n_runs += 1
    starts[n_runs] = n_c
    boxes = fw[: 4 * n_runs].reshape((n_runs, 4))
    for r in range(n_runs):
        x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
        for k in range(starts[r], starts[r + 1]):
            x0, x1 = min(x0, pts[cand[k], 0]), max(x1, pts[cand[k], 0])
            y0, y1 = min(y0, pts[cand[k], 1]), max(y1, pts[cand[k], 1])
        boxes[r, 0], boxes[r, 1], boxes[r, 2], boxes[r, 3] = x0 - spread, y0 - spread, x1 + spread, y1 + spread
    # a disc round all the boxes, in the reference scan's frame: a beam's point outside it is near no candidate
    # (1e-6 m more than the boxes need, far beyond the rounding of the two frame changes)
    bx0, by0 = boxes[:n_runs, 0].min(), boxes[:n_runs, 1].min()
    bx1, by1 = boxes[:n_runs, 2].max(), boxes[:n_runs, 3].max()
    mx, my = 0.5 * (bx0 + bx1), 0.5 * (by0 + by1)
    disc_x, disc_y = c1 * mx - s1 * my + tx1, s1 * mx + c1 * my + ty1
    disc_r = 0.5 * math.sqrt((bx1 - bx0) ** 2 + (by1 - by0) ** 2) + 1e-6
    disc_r2 = disc_r * disc_r
    o = 4 * n_c
    ev = fw[o : o + 2 * (n_p + n_r)].reshape((n_p + n_r, 2))
    o += 2 * (n_p + n_r)
    # the places that can be evidence (near a candidate), then whether the other scan saw each free, in batches
    sel = iw[n_c + 1 : n_c + 1 + n_m]
    bx, by, fs = fw[o : o + n_m], fw[o + n_m : o + 2 * n_m], fw[o + 2 * n_m : o + 3 * n_m]
    free, sure = bw[:n_m], bw[n_m : 2 * n_m]
    m = 0
    for i in range(n_p):
        px, py = pts[i, 0], pts[i, 1]
        if not px * px + py * py <= r2:
            continue
        if not every and not _near_runs(px, py, pts, cand, starts, boxes, n_runs, sp2):
            continue
        sel[m] = i
        bx[m] = c1 * px - s1 * py + tx1  # in the reference scan's frame
        by[m] = s1 * px + c1 * py + ty1
        m += 1
    _seen_free_many(bx, by, m, ranges_ref, first, res, full, tol, free, fs, sure)
    n_e = 0
    for q in range(m):
        if free[q]:
            ev[n_e, 0] = pts[sel[q], 0]
            ev[n_e, 1] = pts[sel[q], 1]
            n_e += 1
    m = 0
    for i in range(n_r):
        if not ranges_ref[i] < range_m:
            continue
        qx, qy = ranges_ref[i] * cos[i], ranges_ref[i] * sin[i]
        if not every and (qx - disc_x) ** 2 + (qy - disc_y) ** 2 > disc_r2:
            continue
        x = c2 * qx - s2 * qy + tx2
        y = s2 * qx + c2 * qy + ty2
        if not x * x + y * y <= r2:
            continue
        if not every and not _near_runs(x, y, pts, cand, starts, boxes, n_runs, sp2):
            continue
        sel[m] = i
        bx[m] = x  # in the present scan's frame
        by[m] = y
        m += 1
    _seen_free_many(bx, by, m, ranges_now, first, res, full, tol, free, fs, sure)
    for q in range(m):
        if free[q]:
            ev[n_e, 0] = bx[q]
            ev[n_e, 1] = by[q]
            n_e += 1
    if n_e < min_evidence:
        return
    for k in range(n_c):
        i = cand[k]
        count = 0
        for e in range(n_e):
            dx = pts[i, 0] - ev[e, 0]
            dy = pts[i, 1] - ev[e, 1]
            if dx * dx + dy * dy <= sp2:
                count += 1
        moving[k] = count >= min_evidence


@njit(**_JIT)
def _frame_change(x0, y0, yaw0, x, y, yaw):
    """memory.frame_change: (c, s, tx, ty) taking a point of the robot frame at (x0, y0, yaw0) into the one at
    (x, y, yaw) (the same libm cos and sin, the same operations)."""
    c, s = math.cos(yaw0 - yaw), math.sin(yaw0 - yaw)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return c, s, cy * (x0 - x) + sy * (y0 - y), cy * (y0 - y) - sy * (x0 - x)


@njit(**_JIT)
def remember_all(
    stored, counts, cut_prev, pts, cut, ranges_last, ranges_ref, fp, ip, vet_on, x0, y0, yaw0, x1, y1, yaw1, t_s,
    s_now, lx, ly, lyaw, rfx, rfy, rfyaw, out_counts
):  # fmt: skip
    """PointMemory.update of every height in one call (references: PointMemory._forget and the numpy update).

    The memory's state is one array, the block (2H + 1, M, 2) this kernel returns and takes back at the next step:
    row h < H the points height h uses (robot frame), row H + h their (time, odometry path length) pairs, row 2H
    the points forgotten for moving, height after height.

    Per height h: the stored points (``stored[h, :counts[h]]``, robot frame at the previous step, with their times
    and path lengths ``stored[H + h, :counts[h]]``) moved into the present frame; of the first ones, the
    last scan's (``cut_prev[h + 1] − cut_prev[h]`` of them), those that leave the view now within the memory's
    radius are vetted by moving_points against the reference scan (when ``vet_on``), and the moving ones
    forgotten; ``spacing`` > 0 thins what is remembered (_thin). What is used now: the scan's points
    (``pts[cut[h]:cut[h + 1]]``) and the stored points that are out of view, near enough and young enough (in
    time or in travel).

    The beams of every LRF end to end: ``ranges_last``, ``ranges_ref`` (the last and the reference scan; empty
    when not ``vet_on``), ``cos``, ``sin``, LRF h's from ``beam_cut[h]``; ``lrf[h]`` its constants (range², limited
    field of view, cos of half the field, range, first beam angle, resolution, full circle); the memory's numbers
    (the radius it keeps points within, squared, memory_s, memory_travel, the thinning's spacing, the motion
    test's tolerance, spread, least evidence and reach). ``lrf``, ``beam_cut``, ``cos``, ``sin`` and the numbers
    come packed in that order (kernels.pack: ``fp``, ``ip``; memory.PointMemory._beam_block). ``t_s``, ``s_now``:
    the time and the odometry path length now.

    Returns the new block: rows 0 to H − 1 the points used now, stacked as fpm.stack_points stacks them (M the most
    any height uses, at least 1; each row padded at FAR_M), rows H to 2H − 1 their times and path lengths (0 in
    the padding), row 2H the points forgotten for moving (present frame; M is at least their number, FAR_M
    after them). Into ``out_counts`` (2H + 1): how many points each height uses, then where each height's
    forgotten points start, then how many there are in all. One array handed back and one written into, instead
    of four handed back: each array handed back costs a call into Python (docs/method.md §13).

    The poses (odometry): (x0, y0, yaw0) the previous step's, (x1, y1, yaw1) this step's, (lx, ly, lyaw) the last
    scan's and (rfx, rfy, rfyaw) the reference scan's (memory.frame_change between them, as the reference does)."""
    lrf, beam_cut, cos, sin = _view2(fp, ip, 0), _view1(ip, ip, 1), _view1(fp, ip, 2), _view1(fp, ip, 3)
    nums = _view1(fp, ip, 4)
    keep2, memory_s, memory_travel, spacing = nums[0], nums[1], nums[2], nums[3]
    tol, spread, min_evidence, reach = nums[4], nums[5], int(nums[6]), nums[7]
    c, s, tx, ty = _frame_change(x0, y0, yaw0, x1, y1, yaw1)
    c1, s1, tx1, ty1 = _frame_change(lx, ly, lyaw, rfx, rfy, rfyaw)
    c2, s2, tx2, ty2 = _frame_change(rfx, rfy, rfyaw, lx, ly, lyaw)
    n_h = len(cut) - 1
    n_prev = stored.shape[1]
    n_fresh_all, n_fresh_max, n_beams_max = 0, 0, 0
    for h in range(n_h):
        n_fresh_all += cut_prev[h + 1] - cut_prev[h]
        n_fresh_max = max(n_fresh_max, cut_prev[h + 1] - cut_prev[h])
        n_beams_max = max(n_beams_max, beam_cut[h + 1] - beam_cut[h])
    # every scratch array of the step carved out of one allocation of each kind (docs/method.md §13): the moved
    # points, their times and path lengths (4 of H × n_prev), the forgotten points, the motion test's and the
    # thinning's; whether each stored point is kept; the candidates of the motion test
    m_f, m_i, m_b = _motion_scratch(n_fresh_max, n_beams_max, n_fresh_max)
    size = n_h * n_prev
    fw = np.empty(4 * size + 2 * n_fresh_all + m_f + n_fresh_max)
    iw = np.empty(n_fresh_max + m_i + n_prev + n_fresh_max, dtype=np.int64)
    bw = np.empty(size + n_fresh_max + m_b, dtype=np.bool_)
    rx, ry = fw[:size].reshape((n_h, n_prev)), fw[size : 2 * size].reshape((n_h, n_prev))
    tw, sw = fw[2 * size : 3 * size].reshape((n_h, n_prev)), fw[3 * size : 4 * size].reshape((n_h, n_prev))
    dropped = fw[4 * size : 4 * size + 2 * n_fresh_all].reshape((n_fresh_all, 2))
    motion_f = fw[4 * size + 2 * n_fresh_all : 4 * size + 2 * n_fresh_all + m_f]
    thin_f = fw[4 * size + 2 * n_fresh_all + m_f :]
    cand_all, motion_i, thin_i = iw[:n_fresh_max], iw[n_fresh_max : n_fresh_max + m_i], iw[n_fresh_max + m_i :]
    keep = bw[:size].reshape((n_h, n_prev))
    moving_all, motion_b = bw[size : size + n_fresh_max], bw[size + n_fresh_max :]
    n_d = 0
    n_max = 1
    for h in range(n_h):
        n_s = counts[h]
        n_fresh = cut_prev[h + 1] - cut_prev[h]
        range2, limited_fov, cos_half_fov = lrf[h, 0], lrf[h, 1] != 0.0, lrf[h, 2]
        cand = cand_all
        n_c = 0
        for i in range(n_s):
            px, py = stored[h, i, 0], stored[h, i, 1]
            x = c * px - s * py + tx
            y = s * px + c * py + ty
            r2 = x * x + y * y
            out = r2 >= range2
            if limited_fov:
                out = out or x < math.sqrt(r2) * cos_half_fov
            near = out and r2 <= keep2
            if near and i < n_fresh and vet_on:  # no reference scan: nothing to vet (still thinned)
                cand[n_c] = i
                n_c += 1
            t_i, s_i = stored[n_h + h, i, 0], stored[n_h + h, i, 1]
            young = (t_s - t_i) <= memory_s or (s_now - s_i) <= memory_travel
            rx[h, i], ry[h, i], keep[h, i] = x, y, near and young
            tw[h, i], sw[h, i] = t_i, s_i
        out_counts[n_h + h] = n_d
        if n_c > 0:
            cand = cand_all[:n_c]
            moving = moving_all[:n_c]
            b0, b1 = beam_cut[h], beam_cut[h + 1]
            _moving_points_into(
                moving, motion_f, motion_i, motion_b, stored[h, :n_fresh], cand, ranges_last[b0:b1],
                ranges_ref[b0:b1], cos[b0:b1], sin[b0:b1], lrf[h, 3], lrf[h, 4], lrf[h, 5], lrf[h, 6] != 0.0, c1, s1,
                tx1, ty1, c2, s2, tx2, ty2, tol, spread, min_evidence, reach, False,
            )  # fmt: skip
            for k in range(n_c):
                if moving[k]:
                    i = cand[k]
                    keep[h, i] = False
                    dropped[n_d, 0] = rx[h, i]
                    dropped[n_d, 1] = ry[h, i]
                    n_d += 1
        if spacing > 0.0:
            _thin(rx[h, :n_s], ry[h, :n_s], keep[h, :n_s], tw[h, :n_s], sw[h, :n_s], n_fresh, spacing, thin_i, thin_f)
        n_u = cut[h + 1] - cut[h]
        for i in range(n_s):
            n_u += keep[h, i]
        out_counts[h] = n_u
        n_max = n_u if n_u > n_max else n_max
    out_counts[2 * n_h] = n_d
    n_max = n_d if n_d > n_max else n_max  # (the row of the forgotten points holds them all)
    dest = np.empty((2 * n_h + 1, n_max, 2))
    for h in range(n_h):
        j = 0
        for i in range(cut[h], cut[h + 1]):
            dest[h, j, 0] = pts[i, 0]
            dest[h, j, 1] = pts[i, 1]
            dest[n_h + h, j, 0] = t_s
            dest[n_h + h, j, 1] = s_now
            j += 1
        for i in range(counts[h]):
            if keep[h, i]:
                dest[h, j, 0] = rx[h, i]
                dest[h, j, 1] = ry[h, i]
                dest[n_h + h, j, 0] = tw[h, i]
                dest[n_h + h, j, 1] = sw[h, i]
                j += 1
        for i in range(j, n_max):  # the rest of the row: padding far away (fpm.stack_points), times 0
            dest[h, i, 0] = FAR_M
            dest[h, i, 1] = FAR_M
            dest[n_h + h, i, 0] = 0.0
            dest[n_h + h, i, 1] = 0.0
    gone = dest[2 * n_h]
    for i in range(n_d):
        gone[i, 0] = dropped[i, 0]
        gone[i, 1] = dropped[i, 1]
    for i in range(n_d, n_max):
        gone[i, 0] = FAR_M
        gone[i, 1] = FAR_M
    return dest


@njit(**_JIT)
def _thin(rx, ry, keep, t, sv, n_fresh, spacing, iw, fw):
    """Thin the remembered points to one per ``spacing`` (reference: memory.thin). A newly remembered point (kept
    among the first ``n_fresh``) closer than ``spacing`` to an older remembered one is dropped, and that older
    one's times ``t``, ``sv`` become the newer sighting's; of the rest, nearest to the robot first, each closer
    than ``spacing`` to one taken before it is dropped. Scratch: ``iw`` at least len(rx) + n_fresh ints, ``fw`` at
    least n_fresh floats."""
    sp2 = spacing * spacing
    n_new = 0
    x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
    for i in range(n_fresh):
        if keep[i]:
            n_new += 1
            x0, y0 = min(x0, rx[i]), min(y0, ry[i])
            x1, y1 = max(x1, rx[i]), max(y1, ry[i])
    if n_new == 0:
        return
    # the older points that can be that close to a new one: inside the new ones' box grown by twice the spacing
    grow = 2.0 * spacing
    x0, y0, x1, y1 = x0 - grow, y0 - grow, x1 + grow, y1 + grow
    olds = iw[: len(rx) - n_fresh]
    n_old = 0
    for j in range(n_fresh, len(rx)):
        if keep[j] and x0 <= rx[j] <= x1 and y0 <= ry[j] <= y1:
            olds[n_old] = j
            n_old += 1
    new = iw[len(rx) - n_fresh : len(rx) - n_fresh + n_new]
    r2 = fw[:n_new]
    n_new = 0
    for i in range(n_fresh):
        if not keep[i]:
            continue
        x, y = rx[i], ry[i]
        seen = False
        for o in range(n_old):
            j = olds[o]
            dx = rx[j] - x
            dy = ry[j] - y
            if dx * dx + dy * dy < sp2:
                t[j], sv[j] = t[i], sv[i]
                seen = True
        if seen:
            keep[i] = False
        else:
            new[n_new] = i
            r2[n_new] = x * x + y * y
            n_new += 1
    order = np.argsort(r2[:n_new], kind="mergesort")  # stable: equal ranges keep the scan's order
    acc = iw[len(rx) - n_fresh + n_new : len(rx) - n_fresh + 2 * n_new]
    n_acc = 0
    for o in range(n_new):
        i = new[order[o]]
        x, y = rx[i], ry[i]
        for a in range(n_acc):
            dx = rx[acc[a]] - x
            dy = ry[acc[a]] - y
            if dx * dx + dy * dy < sp2:
                keep[i] = False
                break
        if keep[i]:
            acc[n_acc] = i
            n_acc += 1


@njit(**_JIT)
def _near_runs(x, y, pts, cand, starts, boxes, n_runs, sp2):
    """Whether (x, y) lies within sqrt(sp2) of one of the points ``pts[cand]`` (runs ``starts``, boxes grown by the
    spread: only the runs whose box holds (x, y) are looked at)."""
    for r in range(n_runs):
        if boxes[r, 0] <= x <= boxes[r, 2] and boxes[r, 1] <= y <= boxes[r, 3]:
            for k in range(starts[r], starts[r + 1]):
                dx = x - pts[cand[k], 0]
                dy = y - pts[cand[k], 1]
                if dx * dx + dy * dy <= sp2:
                    return True
    return False


# ---------------------------------------------------------------------------------------------
# 3-D ground truth (reference: World.clearance through shapely's STRtree.query_nearest)


@njit(**_JIT)
def _point_segment(px, py, ax, ay, bx, by):
    """GEOS Distance::pointToSegment."""
    if ax == bx and ay == by:
        return math.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
    len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay)
    r = ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / len2
    if r <= 0.0:
        return math.sqrt((px - ax) * (px - ax) + (py - ay) * (py - ay))
    if r >= 1.0:
        return math.sqrt((px - bx) * (px - bx) + (py - by) * (py - by))
    s = ((ay - py) * (bx - ax) - (ax - px) * (by - ay)) / len2
    return abs(s) * math.sqrt(len2)


@njit(**_JIT)
def _orient(ax, ay, bx, by, px, py):
    v = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    return 1 if v > 0 else (-1 if v < 0 else 0)


@njit(**_JIT)
def _on_segment(ax, ay, bx, by, px, py):
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@njit(**_JIT)
def _segment_segment(ax, ay, bx, by, cx, cy, dx, dy):
    """Distance between segments AB and CD: 0 when they cross or touch, else the least of the four point-segment
    distances (GEOS Distance::segmentToSegment)."""
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return 0.0
    if (
        (o1 == 0 and _on_segment(ax, ay, bx, by, cx, cy))
        or (o2 == 0 and _on_segment(ax, ay, bx, by, dx, dy))
        or (o3 == 0 and _on_segment(cx, cy, dx, dy, ax, ay))
        or (o4 == 0 and _on_segment(cx, cy, dx, dy, bx, by))
    ):
        return 0.0
    d = _point_segment(ax, ay, cx, cy, dx, dy)
    d = min(d, _point_segment(bx, by, cx, cy, dx, dy))
    d = min(d, _point_segment(cx, cy, ax, ay, bx, by))
    return min(d, _point_segment(dx, dy, ax, ay, bx, by))


@njit(**_JIT)
def _ring_parity(px, py, xy, v0, v1):
    """Even–odd crossings of a ray from (px, py) towards +x with the closed ring ``xy[v0:v1]``: True if odd."""
    odd = False
    for v in range(v0, v1 - 1):
        x0, y0 = xy[v, 0], xy[v, 1]
        x1, y1 = xy[v + 1, 0], xy[v + 1, 1]
        if (y0 > py) != (y1 > py):
            xc = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            if px < xc:
                odd = not odd
    return odd


@njit(**_JIT)
def _inside(px, py, xy, ring_start, r0, r1):
    """Even–odd: whether (px, py) is inside the area bounded by rings r0 … r1 − 1 (closed rings of ``xy``)."""
    inside = False
    for r in range(r0, r1):
        if _ring_parity(px, py, xy, ring_start[r], ring_start[r + 1]):
            inside = not inside
    return inside


@njit(**_JIT)
def _vertices_to_edges(axy, a0, a1, bxy, b0, b1, limit, found):
    """GEOS point-to-segment distances of vertices a0 … a1 − 1 of ``axy`` to the edges (v, v + 1),
    b0 <= v < b1 − 1, of ``bxy``: (limit, found) lowered by each. An edge whose bounds are farther from the vertex
    than ``limit`` is left out (its distance is more than the least one)."""
    for q in range(a0, a1):
        px, py = axy[q, 0], axy[q, 1]
        for e in range(b0, b1 - 1):
            ax, ay, bx, by = bxy[e, 0], bxy[e, 1], bxy[e + 1, 0], bxy[e + 1, 1]
            gx = max(min(ax, bx) - px, px - max(ax, bx), 0.0)
            gy = max(min(ay, by) - py, py - max(ay, by), 0.0)
            if gx > limit or gy > limit:
                continue
            d = _point_segment(px, py, ax, ay, bx, by)
            if d < found:
                found = d
            if d < limit:
                limit = d
    return limit, found


@njit(**_JIT)
def _edges_cross(axy, a0, a1, bxy, b0, b1):
    """Whether an edge of ring rows a0 … a1 − 1 of ``axy`` crosses or touches one of rows b0 … b1 − 1 of ``bxy``."""
    for q in range(a0, a1 - 1):
        ax, ay, bx, by = axy[q, 0], axy[q, 1], axy[q + 1, 0], axy[q + 1, 1]
        for e in range(b0, b1 - 1):
            cx, cy, dx, dy = bxy[e, 0], bxy[e, 1], bxy[e + 1, 0], bxy[e + 1, 1]
            if (
                max(ax, bx) < min(cx, dx)
                or max(cx, dx) < min(ax, bx)
                or max(ay, by) < min(cy, dy)
                or max(cy, dy) < min(ay, by)
            ):
                continue
            if _segment_segment(ax, ay, bx, by, cx, cy, dx, dy) == 0.0:
                return True
    return False


@njit(**_JIT)
def clearance_all(x, y, yaw, fp, ip, bp):
    """:func:`_clearance_all` with its arrays packed (kernels.pack, world.World._joined): part_xy, part_ring, parts,
    parts_cut, obs_xy, obs_ring, obs_geom, obs_area, obs_box, cut."""
    return _clearance_all(
        x, y, yaw, _view2(fp, ip, 0), _view1(ip, ip, 1), _view1(ip, ip, 2), _view1(ip, ip, 3), _view2(fp, ip, 4),
        _view1(ip, ip, 5), _view1(ip, ip, 6), _view1(bp, ip, 7), _view2(fp, ip, 8), _view1(ip, ip, 9),
    )  # fmt: skip


@njit(**_JIT)
def _clearance_all(x, y, yaw, part_xy, part_ring, parts, parts_cut, obs_xy, obs_ring, obs_geom, obs_area, obs_box, cut):
    """:func:`_clearance_pieces` of every slab in one call (reference: World.clearance's loop over the slabs): slab k's
    parts are ``parts[parts_cut[k]:parts_cut[k + 1]]``, its pieces g = cut[k] … cut[k + 1] − 1 of the slabs'
    pieces packed end to end (world.PackedPieces.joined). Returns (distance, part, piece, slab): the part as an
    index into the slab's parts, the piece into all the slabs' (−1s and inf without pieces). A slab wins only by
    a smaller distance than the slabs before it, as in the reference's loop; the best distance so far is carried
    from slab to slab, which only leaves out pieces that could not win."""
    c, s = math.cos(yaw), math.sin(yaw)
    best, best_p, best_g, best_k = np.inf, -1, -1, -1
    for k in range(len(cut) - 1):
        d, i, g = _clearance_pieces(
            c, s, x, y, part_xy, part_ring, parts[parts_cut[k] : parts_cut[k + 1]], obs_xy, obs_ring, obs_geom,
            obs_area, obs_box, cut[k], cut[k + 1], best, -1, -1,
        )  # fmt: skip
        if i >= 0 and d < best:
            best, best_p, best_g, best_k = d, i, g, k
    return best, best_p, best_g, best_k


@njit(**_JIT)
def _clearance_pieces(
    c, s, x, y, part_xy, part_ring, parts, obs_xy, obs_ring, obs_geom, obs_area_rings, obs_box, g0, g1, best,
    best_p, best_g
):  # fmt: skip
    """The smallest distance between the robot's posed parts ``parts`` (indices; each part one closed ring of
    ``part_xy``, robot frame, rows part_ring[i] … part_ring[i + 1] − 1) and the obstacle pieces g0 … g1 − 1 (piece
    g: rings obs_geom[g] … obs_geom[g + 1] − 1 of ``obs_xy``, of which those flagged in ``obs_area_rings`` bound its
    area; ``obs_box`` its bounds), starting from a best distance ``best`` (of part ``best_p`` and piece ``best_g``)
    that only a smaller distance replaces; (c, s): cos and sin of the yaw. Returns (distance, part, piece).

    The distance of two shapes whose boundaries do not meet is the least distance of a vertex of one to an edge
    of the other (GEOS takes the same minimum, edge pair by edge pair); they meet when two edges cross, or when
    one holds a vertex of the other (then the distance is 0). Pieces and edges whose bounds are farther than the
    best distance so far are left out."""
    n_parts = len(parts)
    if g1 <= g0:
        return best, best_p, best_g
    # the parts posed, and their bounds
    n_v = 0
    for i in range(n_parts):
        p = parts[i]
        n_v += part_ring[p + 1] - part_ring[p]
    pxy = np.empty((n_v, 2))
    start = np.empty(n_parts + 1, dtype=np.int64)
    pbox = np.empty((n_parts, 4))
    v = 0
    for i in range(n_parts):
        p = parts[i]
        start[i] = v
        x0 = y0 = np.inf
        x1 = y1 = -np.inf
        for q in range(part_ring[p], part_ring[p + 1]):
            qx, qy = part_xy[q, 0], part_xy[q, 1]
            wx = c * qx - s * qy + x
            wy = s * qx + c * qy + y
            pxy[v, 0] = wx
            pxy[v, 1] = wy
            x0, y0, x1, y1 = min(x0, wx), min(y0, wy), max(x1, wx), max(y1, wy)
            v += 1
        pbox[i, 0], pbox[i, 1], pbox[i, 2], pbox[i, 3] = x0, y0, x1, y1
    start[n_parts] = v
    # an upper bound first (a vertex to a vertex), so that the bounds leave out the far pieces at once
    bound = np.inf
    for i in range(n_parts):
        vx, vy = pxy[start[i], 0], pxy[start[i], 1]
        for g in range(g0, g1):
            if obs_geom[g] == obs_geom[g + 1]:
                continue
            q = obs_ring[obs_geom[g]]
            d = math.sqrt((vx - obs_xy[q, 0]) ** 2 + (vy - obs_xy[q, 1]) ** 2)
            if d < bound:
                bound = d
    for i in range(n_parts):
        a0, a1 = start[i], start[i + 1]
        for g in range(g0, g1):
            r0, r1 = obs_geom[g], obs_geom[g + 1]
            # the distance between the bounds: no more than the distance between the shapes
            gx = max(obs_box[g, 0] - pbox[i, 2], pbox[i, 0] - obs_box[g, 2], 0.0)
            gy = max(obs_box[g, 1] - pbox[i, 3], pbox[i, 1] - obs_box[g, 3], 0.0)
            if r0 == r1 or gx > bound or gy > bound or gx >= best or gy >= best:
                continue
            overlap = gx == 0.0 and gy == 0.0
            d = 0.0
            if overlap:  # only then can edges cross or one hold the other
                for r in range(r0, r1):
                    if _edges_cross(pxy, a0, a1, obs_xy, obs_ring[r], obs_ring[r + 1]):
                        d = -1.0
                        break
                if d == 0.0 and _inside_area(pxy[a0, 0], pxy[a0, 1], obs_xy, obs_ring, obs_area_rings, r0, r1):
                    d = -1.0
                if d == 0.0:
                    for r in range(r0, r1):
                        q = obs_ring[r]
                        if _inside(obs_xy[q, 0], obs_xy[q, 1], pxy, start, i, i + 1):
                            d = -1.0
                            break
            if d < 0.0:
                d = 0.0
            else:
                d = _edge_min(pxy, a0, a1, obs_xy, obs_ring, r0, r1, min(best, bound))
            if d < best:
                best, best_p, best_g = d, i, g
            if d < bound:
                bound = d
    return best, best_p, best_g


@njit(**_JIT)
def _edge_min(pxy, a0, a1, obs_xy, obs_ring, r0, r1, limit):
    """The least vertex-to-edge distance either way between the part (rows a0 … a1 − 1) and the piece's rings
    r0 … r1 − 1, of those whose edge's bounds are within ``limit`` (the least one when it is; else some distance
    above ``limit``, or inf)."""
    found = np.inf
    for r in range(r0, r1):
        limit, found = _vertices_to_edges(pxy, a0, a1 - 1, obs_xy, obs_ring[r], obs_ring[r + 1], limit, found)
        limit, found = _vertices_to_edges(obs_xy, obs_ring[r], obs_ring[r + 1], pxy, a0, a1, limit, found)
    return found


@njit(**_JIT)
def _inside_area(px, py, xy, ring_start, area, r0, r1):
    """As :func:`_inside`, counting only the rings marked in ``area``."""
    inside = False
    for r in range(r0, r1):
        if area[r] and _ring_parity(px, py, xy, ring_start[r], ring_start[r + 1]):
            inside = not inside
    return inside


# ---------------------------------------------------------------------------------------------
# Compilation up front, announced when nothing is cached

f8, i8, b1 = types.float64, types.int64, types.boolean
A1 = types.Array(f8, 1, "C")
A2 = types.Array(f8, 2, "C")
A3 = types.Array(f8, 3, "C")
I1 = types.Array(i8, 1, "C")
I2 = types.Array(i8, 2, "C")
B1 = types.Array(b1, 1, "C")
B2 = types.Array(b1, 2, "C")

#: each kernel with the one signature the package calls it with (the wrappers make their inputs match)
SIGNATURES = {
    # x, y, yaw, cand, the pack (LRF_ARRAYS) | ranges
    lrf_cast: (f8, f8, f8, I1, A1, I1, A1),
    lrf_finish: (A1, A1, I1),
    lrf_scan: (f8, f8, f8, I1, A1, I1, A1, B1, A2, I1),  # | ranges, hit, pts, cut (written into)
    # points, within, cxy, cr, blocks, d_s, influence, ux, uy, tolerance, outside_fov, table
    obstacle_pmf: (A3, f8, A2, A1, I2, f8, f8, A1, A1, f8, B2, A1),
    movable_widths: (A3, f8, f8, f8, A1),
    turn_limit: (A2, A1, A2, A1, A1, f8),
    near_points: (A3, f8),
    wrap: (A1,),
    mu_goal: (A1, f8, f8, f8),
    orientation_score: (A1, i8, f8),
    robot_width: (A2, A1, A1, A1, f8, f8),
    mu_obstacle_rot: (f8, A1, f8, f8),
    # points, phi_g, dist, hold_yaw, stuck_yaw, yaw, t_s, recovery_until, may_start, ref | the pack
    # (CONTROL_ARRAYS, CONTROL_SCALARS, the workspace)
    translation_step: (A3, *(f8,) * 7, b1, f8) + (A1, I1, B1),
    # groups, c, s, lookahead, alpha, width_facing, rot_multi, d_s, d_r, circ_xy, circ_r, circ_blocks, cos_phi,
    # sin_phi, phi, phi_g, rmu_g, zeta_n, step, tie_tolerance, target_yaw, turn_side, yaw
    rotation_step: (A3, f8, f8, f8, A1, A1, B1, f8, f8, A2, A1, I2, A1, A1, A1, f8, A1, i8, f8, f8, f8, f8, f8),
    # rows, g_out, need, translation_step's first 10, target_yaw, turn_side, dt, vel_x, vel_y, omega_prev | the pack
    control_step: (A2, A2, B1, A3, *(f8,) * 7, b1, f8, *(f8,) * 2, *(f8,) * 4) + (A1, I1, B1),
    moving_points: (A2, I1, A1, A1, A1, A1, f8, f8, f8, b1, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, i8, f8, b1),
    # stored (the block), counts, cut_prev, pts, cut, ranges_last, ranges_ref, the pack (lrf, beam_cut, cos, sin, the
    # numbers), vet_on | the previous and this step's poses, t_s, s_now | the last scan's and the reference's poses |
    # out_counts
    remember_all: (A3, I1, I1, A2, I1, A1, A1, A1, I1, b1) + (f8,) * 8 + (f8,) * 6 + (I1,),
    clearance_all: (f8, f8, f8, A1, I1, B1),
    py_hypot: (f8, f8),
    # v, phi_out, omega, turn_limited, mu_o, yaw, dt, vel_x, vel_y, omega_prev, accel_max, alpha_max, v_max, v_min,
    # phi0, step, k_n
    accelerate: (f8, f8, f8, b1, A1, *(f8,) * 11, i8),
}


#: the arguments (by position) a kernel writes its results into, rather than handing them back (what a recording of
#: its calls must keep besides what it returns: benchmarks/bench_kernels.py); scratch space is not listed
OUTPUTS = {lrf_scan: (6, 7, 8, 9), control_step: (0, 1, 2), remember_all: (24,)}


def _cached(disp, sig) -> bool:
    try:
        return disp._cache.load_overload(sig, disp.targetctx) is not None
    except Exception:  # noqa: BLE001 - numba's cache internals: if they change, assume nothing is cached
        return False


def warm_up(announce=None) -> None:
    """Compile (or load from numba's cache) every kernel for its signature; call ``announce()`` first when
    something has to be compiled."""
    missing = [d for d, args in SIGNATURES.items() if not _cached(d, args)]
    if missing and announce is not None:
        announce()
    for d, args in SIGNATURES.items():
        d.compile(args)
        d.disable_compile()  # a call with other types is a bug in a wrapper: an error, not a silent compile
