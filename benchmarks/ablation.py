"""What each of the project's additions to the paper's FPM does (docs/method.md, "Measured effect").

    python benchmarks/ablation.py [--seeds 48] [--workers 2]

Runs seeded clutter at two densities, the turn-swing scene and the paper's situations with the default
controller and with each addition switched off, and prints one row per variant.
"""

from __future__ import annotations

import argparse
import collections
import multiprocessing as mp
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground import Simulator, load_scene  # noqa: E402
from playground.clutter import clutter_scene  # noqa: E402

VARIANTS = {
    "default": {},
    "memory = 0 (no memory of what left the view)": {"memory_s": 0.0},
    "travel_tie_tolerance = 0.01 (travel hysteresis on)": {"travel_tie_tolerance": 0.01},
    "turn_clearance = 0.02 m (positive only)": {"turn_clearance_m": 0.02},
    "memory = 0 and turn_clearance = 0.02 m (closest to the paper)": {"memory_s": 0.0, "turn_clearance_m": 0.02},
}
DENSITIES = {"8 boxes, 6 m": dict(n_boxes=8, width_m=6.0), "12 boxes, 5 m": dict(n_boxes=12, width_m=5.0)}


def one(job):
    variant, density, seed = job
    scene = clutter_scene(seed, max_time_s=80.0, **DENSITIES[density]).with_params(controller=VARIANTS[variant])
    m = Simulator(scene).run().metrics()
    return variant, density, m["status"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=48)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    jobs = [(v, d, s) for v in VARIANTS for d in DENSITIES for s in range(a.seeds)]
    with mp.Pool(a.workers) as pool:
        results = pool.map(one, jobs, chunksize=4)
    tally = collections.defaultdict(collections.Counter)
    for v, d, status in results:
        tally[(v, d)][status] += 1
    head = " | ".join(f"{d}: reached / collided" for d in DENSITIES)
    print(f"| variant | {head} | turn_swing | paper A, B, C, D (outcome, min clearance m) |")
    print("|---|" + "---|" * (len(DENSITIES) + 2))
    for v, ch in VARIANTS.items():
        cells = [f"{tally[(v, d)]['reached']}/{a.seeds} / {tally[(v, d)]['collided']}" for d in DENSITIES]
        ts = Simulator(load_scene(ROOT / "scenes" / "turn_swing.yaml").with_params(controller=ch)).run().metrics()
        paper = []
        for s in "abcd":
            m = Simulator(load_scene(ROOT / "scenes" / f"paper_situation_{s}.yaml").with_params(controller=ch)).run()
            mm = m.metrics()
            paper.append(f"{mm['status']} {mm['min_clearance_m']:.2f}")
        print(f"| {v} | {' | '.join(cells)} | {ts['status']} | {', '.join(paper)} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
