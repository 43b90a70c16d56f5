"""What the short-term memory does with people who walk (docs/method.md §7.5), measured against the ground truth.

    python benchmarks/mover_memory_report.py [--modes by_height,footprint,circle] [--scenes movers]

For every bundled scene with movers and each mode, the episode runs twice: with the motion test
(``controller.motion_window`` at its default) and without it (``motion_window: 0``, moving things are
remembered like walls). Per run, from the step records and the simulator's ground truth:

- *ghosts*: remembered points (kept from earlier scans, out of view now) that lie more than 5 cm from every
  obstacle and every mover where they are now: places remembered as occupied that are free;
  the share of steps with at least one ghost, and the most ghosts in one step;
- *mover points flagged*: of the scan points within 5 cm of a mover that is walking, the share judged moving
  (the run again with ``Simulator(scene, explain=True)``, as the page runs it: every scan judged whole; the
  trajectory must be the same);
- *static points flagged*: of the scan points within 5 cm of a fixed obstacle and more than 1 m from every
  mover, the share judged moving (a false alarm: such a point would not be remembered);
- the outcome, and the least clearance to a mover.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from playground import Simulator, load_scene  # noqa: E402
from playground.resources import bundled_scene_names  # noqa: E402

NEAR_M = 0.05


def _seg_distance(p: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """(P,) distance of each point to the nearest segment (M, 4)."""
    if len(seg) == 0 or len(p) == 0:
        return np.full(len(p), np.inf)
    a, b = seg[None, :, 0:2], seg[None, :, 2:4]
    ab = b - a
    t = np.clip(((p[:, None, :] - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-18), 0.0, 1.0)
    q = a + t[..., None] * ab
    return np.sqrt(((p[:, None, :] - q) ** 2).sum(-1)).min(axis=1)


def _world(pose, pts):
    x, y, yaw = pose
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack((x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]))


def one(job):
    name, mode, window = job
    scene = load_scene(name).with_params(controller={"model": mode, **({} if window else {"motion_window_s": 0.0})})
    sim = Simulator(scene)
    ep = sim.run(keep_records=True)  # the controller as it runs anywhere: ghosts, outcome
    shown = Simulator(scene, explain=True).run(keep_records=True)  # as in the page: every scan judged whole
    same = np.array_equal(ep.trajectory, shown.trajectory)
    radii = np.array([m.radius_m for m in scene.movers])
    ghost_steps, ghost_max, mover_pts, mover_flag, static_pts, static_flag = 0, 0, 0, 0, 0, 0
    prev_xy = None
    for r, r_shown in zip(ep.records, shown.records):
        mxy = r.mover_xy if r.mover_xy is not None else np.empty((0, 2))
        walking = np.hypot(*(mxy - prev_xy).T) > 1e-6 if prev_xy is not None and len(mxy) else np.zeros(len(mxy), bool)
        prev_xy = mxy
        ghosts = 0
        for i, scan in enumerate(r.scans):
            seg = sim.sections[i].segments
            used = r.control.points_h[i]
            n_scan = len(scan.points_m)
            pts = _world(r.pose, used)
            d_static = _seg_distance(pts, seg)
            d_mover = (
                (np.hypot(pts[:, None, 0] - mxy[None, :, 0], pts[:, None, 1] - mxy[None, :, 1]) - radii[None]).min(1)
                if len(mxy)
                else np.full(len(pts), np.inf)
            )
            ghosts += int((np.minimum(d_static[n_scan:], d_mover[n_scan:]) > NEAR_M).sum())
            moving = r_shown.control.moving_h[i] if r_shown.control.moving_h else np.zeros(n_scan, bool)
            if len(mxy):
                dm = np.hypot(pts[:n_scan, None, 0] - mxy[None, :, 0], pts[:n_scan, None, 1] - mxy[None, :, 1])
                on_walker = ((dm - radii[None] <= NEAR_M) & walking[None]).any(1)
                far = (dm - radii[None]).min(1) > 1.0
            else:
                on_walker, far = np.zeros(n_scan, bool), np.ones(n_scan, bool)
            on_static = (d_static[:n_scan] <= NEAR_M) & far
            mover_pts += int(on_walker.sum())
            mover_flag += int((on_walker & moving).sum())
            static_pts += int(on_static.sum())
            static_flag += int((on_static & moving).sum())
        ghost_steps += ghosts > 0
        ghost_max = max(ghost_max, ghosts)
    m = ep.metrics()
    n = max(len(ep.records), 1)
    return dict(
        scene=name,
        mode=mode,
        test="on" if window else "off",
        status=m["status"],
        time_s=m["time_s"],
        min_mover_clearance_m=m["min_mover_clearance_m"],
        ghost_steps_pct=100.0 * ghost_steps / n,
        ghost_max=ghost_max,
        mover_flagged_pct=100.0 * mover_flag / max(mover_pts, 1),
        static_flagged_pct=100.0 * static_flag / max(static_pts, 1),
        static_pts=static_pts,
        static_flag=static_flag,
        explain_same=same,
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modes", default="by_height,footprint,circle")
    ap.add_argument("--scenes", default="movers", help="bundled scenes whose name contains this")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    names = [n for n in bundled_scene_names() if a.scenes in n and load_scene(n).movers]
    jobs = [(n, m, w) for n in names for m in a.modes.split(",") for w in (False, True)]
    with ProcessPoolExecutor(a.workers) as pool:
        rows = list(pool.map(one, jobs))
    print(
        "| scene | mode | motion test | outcome | time s | min mover clearance m | steps with a ghost | most ghosts "
        "in a step | walking-mover points flagged | static points flagged |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['scene']} | {r['mode']} | {r['test']} | {r['status']} | {r['time_s']:.2f} | "
            f"{r['min_mover_clearance_m']:.2f} | {r['ghost_steps_pct']:.1f} % | {r['ghost_max']} | "
            f"{r['mover_flagged_pct']:.1f} % | {r['static_flagged_pct']:.2f} % of {r['static_pts']} |"
        )
    for test in ("off", "on"):
        rs = [r for r in rows if r["test"] == test]
        ghost = [r["ghost_steps_pct"] for r in rs]
        outcomes = ", ".join(f"{s} {sum(r['status'] == s for r in rs)}" for s in ("reached", "collided", "timeout"))
        print(
            f"\nmotion test {test}: {len(rs)} runs, steps with a ghost (median over runs) {np.median(ghost):.1f} %, "
            f"max {max(ghost):.1f} %; most ghosts in a step {max(r['ghost_max'] for r in rs)}; walking-mover points "
            f"flagged (median) {np.median([r['mover_flagged_pct'] for r in rs]):.1f} %; static points flagged "
            f"{sum(r['static_flag'] for r in rs)} of {sum(r['static_pts'] for r in rs)}; {outcomes}; trajectories "
            f"the same with the page's explain on: {all(r['explain_same'] for r in rs)}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
