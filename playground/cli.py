"""Command line: ``playground run SCENE.yaml``, ``playground serve [SCENE.yaml]``."""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

from .heap import keep_freed_memory
from .scene import SCENES_DIR, SceneError, load_scene

DEFAULT_SCENE = SCENES_DIR / "paper_situation_c.yaml"


def _summary(m: dict) -> str:
    outcome = {"reached": "reached the goal", "collided": f"COLLIDED with {m['collided_with']}",
               "timeout": "did not reach the goal (time out)", "running": "still running"}[m["status"]]
    return (f"{m['scene']}: {outcome} after {m['time_s']:.2f} s\n"
            f"  path {m['path_length_m']:.2f} m, min clearance {m['min_clearance_m']:.3f} m, "
            f"max |yaw| {m['max_abs_yaw_deg']:.1f} deg, total |dyaw| {m['total_abs_dyaw_deg']:.1f} deg\n"
            f"  {m['steps']} steps in {m['wall_time_s']:.3f} s wall, controller median {m['controller_ms_median']:.3f} ms")


def cmd_run(args: argparse.Namespace) -> int:
    from .sim import Simulator

    scene = load_scene(args.scene, overrides=args.set)
    episode = Simulator(scene).run()
    m = episode.metrics()
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_name(out.name + ".tmp")
        with tmp.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(episode.CSV_HEADER)
            for row in episode.csv_rows():
                w.writerow([f"{v:.6f}" if isinstance(v, float) else v for v in row])
        tmp.replace(out)
    if args.json:
        print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in m.items()}))
    else:
        print(_summary(m))
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from .web.app import serve

    scene = load_scene(args.scene)  # fail early, with the same clear message as `run`
    serve(Path(args.scene), scene=scene, host=args.host, port=args.port)
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="playground", description="FPM Playground: reactive obstacle avoidance by heights")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one episode headless and print its metrics")
    run.add_argument("scene", help="scene YAML file")
    run.add_argument("--json", action="store_true", help="print one JSON object with the metrics")
    run.add_argument("--out", help="write the trajectory as CSV")
    run.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                     help="override a scene field by its path, e.g. controller.d_s=0.3 (repeatable)")
    run.set_defaults(func=cmd_run)
    srv = sub.add_parser("serve", help="start the web playground")
    srv.add_argument("scene", nargs="?", default=str(DEFAULT_SCENE), help="scene YAML (default: paper situation C)")
    srv.add_argument("--host", default="127.0.0.1")
    srv.add_argument("--port", type=int, default=8080)
    srv.set_defaults(func=cmd_serve)
    # batch evaluation (issue 5): playground generate | sweep | report
    from .batch import generate as _generate, report as _report, sweep as _sweep

    _generate.add_parser(sub)
    _sweep.add_parser(sub)
    _report.add_parser(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    keep_freed_memory()  # fewer page faults per step (playground/heap.py); the sweep's workers inherit it
    try:
        return args.func(args)
    except SceneError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
