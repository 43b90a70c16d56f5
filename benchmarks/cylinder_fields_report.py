"""Run the cylinder-field suite (playground/scenes/cylinder_fields/, made by playground.batch.cylinder_fields) in
each model mode and print, per mode: reached / timeout / collided, and the longest "chatter" run.

A chatter run is a stretch of consecutive steps in which the commanded travel direction φ_out
(``record.control.phi_out_rad``) reverses, |wrap(φ_out[k] − φ_out[k−1])| > 90°, at every step; its length is
the number of such steps × dt, in seconds. Every world is built to be passable (its clearance map has a route
for the robot with d_s to spare), so a time-out here is the controller's, not the world's.

    python benchmarks/cylinder_fields_report.py [--models circle,footprint,by_height] [--count 100]
        [--seeds-from 0] [--workers 2] [--generate] [--csv rows.csv]

Reads ``field_SSS.yaml`` for the seeds ``--seeds-from`` … ``+count−1`` from ``--dir`` (default: the bundled
suite); ``--generate`` makes them in memory instead (``cylinder_suite(count, first_seed=seeds_from)``).
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing as mp
import sys
import time
from pathlib import Path

import numpy as np

from playground.batch.cylinder_fields import SUITE_DIR, suite_world
from playground.scene import load_scene, scene_from_mapping
from playground.sim import Simulator

REVERSAL_RAD = math.pi / 2


def chatter(phi_out: np.ndarray) -> tuple[int, int]:
    """(longest run of consecutive reversing steps, number of reversing steps) of a φ_out series."""
    if len(phi_out) < 2:
        return 0, 0
    d = np.abs((np.diff(phi_out) + math.pi) % (2 * math.pi) - math.pi)
    rev = d > REVERSAL_RAD
    if not rev.any():
        return 0, 0
    # lengths of the runs of True: split at the False entries
    edges = np.flatnonzero(np.diff(np.concatenate([[0], rev.astype(np.int8), [0]])))
    runs = edges[1::2] - edges[::2]
    return int(runs.max()), int(rev.sum())


def run_one(job: tuple[str, str | None, int, int, bool]) -> dict:
    model, folder, index, seed, generate = job
    if generate:
        name, mapping = suite_world(index, seed)
        scene = scene_from_mapping(mapping, name)
    else:
        name = f"field_{seed:03d}.yaml"
        scene = load_scene(Path(folder) / name)
    scene = scene.with_params(controller={"model": model})
    sim = Simulator(scene)
    phi = []
    t0 = time.perf_counter()
    while not sim.done:
        phi.append(sim.step().control.phi_out_rad)
    wall = time.perf_counter() - t0
    run, total = chatter(np.asarray(phi))
    dt = scene.sim.dt
    return {
        "model": model,
        "world": name,
        "status": sim.status,
        "time_s": round(sim.t_s, 2),
        "steps": len(phi),
        "max_chatter_s": round(run * dt, 2),
        "reversal_steps": total,
        "wall_s": round(wall, 2),
    }


def table(rows: list[dict], models: list[str]) -> str:
    head = (
        "| model | worlds | reached | timeout | collided | max chatter run | worlds with a run >= 1 s | "
        "reversing steps (all worlds) | mean time to goal |"
    )
    out = [head, "|---|---|---|---|---|---|---|---|---|"]
    for m in models:
        rs = [r for r in rows if r["model"] == m]
        if not rs:
            continue
        n = {s: sum(r["status"] == s for r in rs) for s in ("reached", "timeout", "collided")}
        reached_t = [r["time_s"] for r in rs if r["status"] == "reached"]
        worst = max(rs, key=lambda r: r["max_chatter_s"])
        mean_t = f"{np.mean(reached_t):.1f} s" if reached_t else "-"
        out.append(
            f"| `{m}` | {len(rs)} | {n['reached']} | {n['timeout']} | {n['collided']} | "
            f"{worst['max_chatter_s']:.2f} s ({worst['world']}) | "
            f"{sum(r['max_chatter_s'] >= 1.0 for r in rs)} | {sum(r['reversal_steps'] for r in rs)} | "
            f"{mean_t} |"
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--models", default="circle,footprint,by_height")
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--seeds-from", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dir", default=str(SUITE_DIR), help="folder of field_SSS.yaml (default: the bundled suite)")
    ap.add_argument("--generate", action="store_true", help="make the worlds in memory instead of reading files")
    ap.add_argument("--csv", help="also write one row per episode here")
    a = ap.parse_args(argv)
    models = [m.strip() for m in a.models.split(",") if m.strip()]
    seeds = range(a.seeds_from, a.seeds_from + a.count)
    if not a.generate:
        missing = [s for s in seeds if not (Path(a.dir) / f"field_{s:03d}.yaml").is_file()]
        if missing:
            sys.exit(
                f"error: {len(missing)} worlds missing in {a.dir} (first: field_{missing[0]:03d}.yaml); use --generate"
            )
    jobs = [(m, a.dir, k, s, a.generate) for m in models for k, s in enumerate(seeds)]
    t0 = time.perf_counter()
    rows = []
    with mp.get_context("fork").Pool(a.workers) as pool:
        for i, r in enumerate(pool.imap_unordered(run_one, jobs, chunksize=1), 1):
            rows.append(r)
            if i % 20 == 0 or i == len(jobs):
                print(f"  {i}/{len(jobs)} episodes, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    rows.sort(key=lambda r: (models.index(r["model"]), r["world"]))
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    print(
        f"cylinder fields: {a.count} worlds (seeds {a.seeds_from}-{a.seeds_from + a.count - 1}), "
        f"{len(jobs)} episodes in {time.perf_counter() - t0:.0f} s with {a.workers} workers"
    )
    print(table(rows, models))


if __name__ == "__main__":
    main()
