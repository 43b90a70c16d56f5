"""Speed of the simulator core: median controller time per step and simulated steps per second.

    python benchmarks/bench_core.py [--repeats 5]

Scenes: the paper's situation C (2 heights x 481 beams, 360-direction grid) and a generated field of
100 boxes. Each figure is the median over repeated full episodes in this one process. Targets (issue 2, this
2-core machine): controller <= 0.3 ms per step, >= 2,500 steps/s on the paper scene, >= 1,000 with 100 boxes.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground import Simulator, load_scene  # noqa: E402
from playground.clutter import clutter_scene  # noqa: E402


def measure(scene, repeats: int, max_steps: int) -> dict:
    sim = Simulator(scene)
    ctrl_ms, sps = [], []
    for _ in range(repeats):
        sim.reset()
        ctrl = []
        t0 = time.perf_counter()
        n = 0
        while not sim.done and n < max_steps:
            rec = sim.step()
            ctrl.append(rec.controller_s)
            n += 1
        wall = time.perf_counter() - t0
        sps.append(n / wall)
        ctrl_ms.append(statistics.median(ctrl) * 1e3)
    return {"steps": n, "controller_ms_median": statistics.median(ctrl_ms), "steps_per_s_median": statistics.median(sps),
            "steps_per_s_all": [round(v) for v in sps]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--max-steps", type=int, default=2000)
    a = ap.parse_args()
    cases = [
        ("paper_situation_c", load_scene(ROOT / "scenes" / "paper_situation_c.yaml"), 0.3, 2500),
        ("clutter_100_boxes", clutter_scene(7, n_boxes=100, length_m=20.0, width_m=10.0, max_time_s=60.0), 0.3, 1000),
    ]
    print(f"{'scene':<20} {'steps':>6} {'ctrl ms (median)':>17} {'steps/s (median)':>17}   targets")
    for name, scene, ctrl_target, sps_target in cases:
        m = measure(scene, a.repeats, a.max_steps)
        print(f"{name:<20} {m['steps']:>6} {m['controller_ms_median']:>17.3f} {m['steps_per_s_median']:>17.0f}   "
              f"<= {ctrl_target} ms, >= {sps_target}/s   (runs: {m['steps_per_s_all']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
