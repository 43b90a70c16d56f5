"""What each of the project's additions to the paper's FPM does (docs/method.md, "Measured effect").

    python benchmarks/ablation.py [--seeds 48] [--workers 2]
    python benchmarks/ablation.py --cylinder-fields [--count 100] [--model by_height] [--workers 2]

Runs seeded clutter at two densities, the turn-swing scene and the paper's situations with the default
controller and with each addition switched off, and prints one row per variant. ``--cylinder-fields``: the
anti-chatter additions (docs/method.md §7.9) one at a time off, on the cylinder-field suite
(playground/scenes/cylinder_fields/), split into the tuning (even) and held-out (odd) worlds, and on the two
scenes of tests/test_chatter.py (a row of posts, a box in the blind sector, a post field where the robot slid
into a post behind it), and the memory by time only (docs/method.md §7.5).
"""

from __future__ import annotations

import argparse
import collections
import math
import multiprocessing as mp
import sys
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground import Simulator, load_scene  # noqa: E402
from playground.clutter import clutter_scene  # noqa: E402
from playground.scene import scene_from_mapping  # noqa: E402

VARIANTS = {
    "default": {},
    "memory = 0 (no memory of what left the view)": {"memory_s": 0.0},
    "memory by time only, every point (memory_travel = 0, memory_spacing = 0)": {
        "memory_travel_m": 0.0,
        "memory_spacing_m": 0.0,
    },
    "travel_tie_tolerance = 0.01 (travel hysteresis on)": {"travel_tie_tolerance": 0.01},
    "turn_clearance = 0.02 m (positive only)": {"turn_clearance_m": 0.02},
    "memory = 0 and turn_clearance = 0.02 m (closest to the paper)": {"memory_s": 0.0, "turn_clearance_m": 0.02},
}
NO_HYSTERESIS = {"travel_hold": 0.0, "reverse_penalty": 0.0}
NO_TAPER = {"fov_margin_rad": 0.0}
NO_RECOVERY = {"stuck_window_s": 0.0}
NO_ACCEL = {"accel_max": 0.0, "alpha_max": 0.0}
BY_TIME = {"memory_travel_m": 0.0, "memory_spacing_m": 0.0}  # the memory before it remembered by travel (§7.5)
#: the anti-chatter additions (docs/method.md §7.9): (controller changes, robot.limits changes)
CHATTER_VARIANTS = {
    "default": ({}, {}),
    "no travel hysteresis / reversing penalty": (NO_HYSTERESIS, {}),
    "no view-edge taper": (NO_TAPER, {}),
    "no stuck recovery": (NO_RECOVERY, {}),
    "no acceleration limits": ({}, NO_ACCEL),
    "all four off (the controller before §7.9)": ({**NO_HYSTERESIS, **NO_TAPER, **NO_RECOVERY}, NO_ACCEL),
    "memory by time only (§7.5)": (BY_TIME, {}),
}
DENSITIES = {"8 boxes, 6 m": dict(n_boxes=8, width_m=6.0), "12 boxes, 5 m": dict(n_boxes=12, width_m=5.0)}


def one(job):
    variant, density, seed = job
    scene = clutter_scene(seed, max_time_s=80.0, **DENSITIES[density]).with_params(controller=VARIANTS[variant])
    m = Simulator(scene).run().metrics()
    return variant, density, m["status"]


def one_field(job):
    variant, model, index = job
    ctrl, limits = CHATTER_VARIANTS[variant]
    scene = load_scene(ROOT / "playground" / "scenes" / "cylinder_fields" / f"field_{index:03d}.yaml")
    scene = scene.with_params(controller={"model": model, **ctrl})
    if limits:
        scene = replace(scene, robot=replace(scene.robot, limits=replace(scene.robot.limits, **limits)))
    ep = Simulator(scene).run()
    m = ep.metrics()
    return variant, index, m["status"], m["chatter_max_s"], m["recoveries"]


def cylinder_fields(a) -> int:
    jobs = [(v, a.model, k) for v in CHATTER_VARIANTS for k in range(a.count)]
    with mp.Pool(a.workers) as pool:
        results = pool.map(one_field, jobs, chunksize=2)
    print(
        f"| variant ({a.model}, {a.count} worlds) | tuning (even): reached / timeout / collided | held-out (odd): "
        f"reached / timeout / collided | longest chatter run | worlds with a run > 2 s | recoveries |"
    )
    print("|---|---|---|---|---|---|")
    for v in CHATTER_VARIANTS:
        rs = [r for r in results if r[0] == v]
        cells = []
        for half in (0, 1):
            c = collections.Counter(r[2] for r in rs if r[1] % 2 == half)
            cells.append(f"{c['reached']} / {c['timeout']} / {c['collided']}")
        print(
            f"| {v} | {' | '.join(cells)} | {max(r[3] for r in rs):.2f} s | {sum(r[3] > 2.0 for r in rs)} | "
            f"{sum(r[4] for r in rs)} |",
            flush=True,
        )
    sys.path.insert(0, str(ROOT / "tests"))
    from test_chatter import blind_sector, posts_row

    print(
        "\n| variant | posts row, by_height | posts row, circle | blind sector, by_height | posts blind slide "
        "(tests/data, by_height) |\n|---|---|---|---|---|"
    )
    for v, (ctrl, limits) in CHATTER_VARIANTS.items():
        cells = []
        for mapping in (posts_row(ctrl, "by_height"), posts_row(ctrl, "circle"), blind_sector(ctrl)):
            if limits:
                mapping["robot"]["limits"] = {**mapping["robot"].get("limits", {}), **limits}
            cells.append(_outcome(scene_from_mapping(_file_keys(mapping), "ablation")))
        slide = load_scene(ROOT / "tests" / "data" / "posts_blind_slide.yaml").with_params(controller=ctrl)
        if limits:
            slide = replace(slide, robot=replace(slide.robot, limits=replace(slide.robot.limits, **limits)))
        cells.append(_outcome(slide))
        print(f"| {v} | {' | '.join(cells)} |", flush=True)
    return 0


def _outcome(scene) -> str:
    m = Simulator(scene).run().metrics()
    hit = f" {m['collided_with']}" if m["collided_with"] else ""
    return f"{m['status']}{hit} (chatter {m['chatter_max_s']:.2f} s)"


def _file_keys(mapping: dict) -> dict:
    """The controller keys of ``CHATTER_VARIANTS`` (dataclass names) as the scene file names them."""
    names = {
        "fov_margin_rad": "fov_margin_deg",
        "stuck_window_s": "stuck_window",
        "memory_travel_m": "memory_travel",
        "memory_spacing_m": "memory_spacing",
    }
    ctrl = {}
    for k, v in mapping["controller"].items():
        key = names.get(k, k)
        ctrl[key] = math.degrees(v) if key.endswith("_deg") and k.endswith("_rad") else v
    return {**mapping, "controller": ctrl}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=48)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cylinder-fields", action="store_true")
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--model", default="by_height")
    a = ap.parse_args()
    if a.cylinder_fields:
        return cylinder_fields(a)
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
        ts = Simulator(load_scene("turn_swing").with_params(controller=ch)).run().metrics()
        paper = []
        for s in "abcd":
            m = Simulator(load_scene(f"paper_situation_{s}").with_params(controller=ch)).run()
            mm = m.metrics()
            paper.append(f"{mm['status']} {mm['min_clearance_m']:.2f}")
        print(f"| {v} | {' | '.join(cells)} | {ts['status']} | {', '.join(paper)} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
