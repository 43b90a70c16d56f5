"""Command line: ``playground run SCENE``, ``playground serve [SCENE]``, ``playground scenes``, and the batch
commands (``generate``, ``sweep``, ``report``). A SCENE is a file or the name of a bundled scene."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path

from .fileio import atomic_write
from .malloc_tuning import keep_freed_memory
from .mapimport import MapError
from .resources import bundled_scene_names, copy_bundled_scenes, default_scene_path, find_scene
from .scene import SceneError, load_scene


def _summary(m: dict) -> str:
    outcome = {
        "reached": "reached the goal",
        "collided": f"COLLIDED with {m['collided_with']}",
        "timeout": "did not reach the goal (time out)",
        "running": "still running",
    }[m["status"]]
    return (
        f"{m['scene']}: {outcome} after {m['time_s']:.2f} s\n"
        f"  path {m['path_length_m']:.2f} m, min clearance {m['min_clearance_m']:.3f} m, "
        f"max |yaw| {m['max_abs_yaw_deg']:.1f} deg, total |dyaw| {m['total_abs_dyaw_deg']:.1f} deg\n"
        f"  {m['steps']} steps in {m['wall_time_s']:.3f} s wall, controller median {m['controller_ms_median']:.3f} ms"
    )


def cmd_run(args: argparse.Namespace) -> int:
    from .sim import Simulator

    scene = load_scene(args.scene, overrides=args.set)
    episode = Simulator(scene).run()
    m = episode.metrics()
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        buf = io.StringIO(newline="")
        w = csv.writer(buf)
        w.writerow(episode.CSV_HEADER)
        for row in episode.csv_rows():
            w.writerow([f"{v:.6f}" if isinstance(v, float) else v for v in row])
        atomic_write(out, buf.getvalue())
    if args.json:
        print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in m.items()}))
    else:
        print(_summary(m))
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from .web.app import serve

    path = find_scene(args.scene)
    scene = load_scene(path)  # fail early, with the same clear message as `run`
    serve(path, scene=scene, host=args.host, port=args.port)
    return 0


def cmd_scenes(args: argparse.Namespace) -> int:
    if args.copy:
        written = copy_bundled_scenes(args.copy)
        print(f"copied {len(written)} scene(s) to {args.copy} (files already there were kept)")
        return 0
    for name in bundled_scene_names():
        print(name)
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="playground", description="FPM Playground: reactive obstacle avoidance by heights"
    )
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one episode headless and print its metrics")
    run.add_argument("scene", help="scene YAML file, or a bundled scene's name (see `playground scenes`)")
    run.add_argument("--json", action="store_true", help="print one JSON object with the metrics")
    run.add_argument("--out", help="write the trajectory as CSV")
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override a scene field by its path, e.g. controller.d_s=0.3 (repeatable)",
    )
    run.set_defaults(func=cmd_run)
    srv = sub.add_parser("serve", help="start the web playground")
    srv.add_argument(
        "scene",
        nargs="?",
        default=str(default_scene_path()),
        help="scene YAML file or bundled scene name (default: paper situation C)",
    )
    srv.add_argument("--host", default="127.0.0.1")
    srv.add_argument("--port", type=int, default=8080)
    srv.set_defaults(func=cmd_serve)
    sc = sub.add_parser("scenes", help="list the bundled scenes, or copy them into a folder to edit")
    sc.add_argument("--copy", metavar="DIR", help="copy every bundled scene into DIR (sub-folders kept)")
    sc.set_defaults(func=cmd_scenes)
    # batch evaluation: playground generate | sweep | report
    from . import mapscene
    from .batch import generate as _generate
    from .batch import report as _report
    from .batch import sweep as _sweep

    _generate.add_parser(sub)
    mapscene.add_parser(sub)
    from .web import export as _export

    _export.add_parser(sub)
    _sweep.add_parser(sub)
    _report.add_parser(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    keep_freed_memory()  # fewer page faults per step (playground/malloc_tuning.py); sweep workers inherit it
    try:
        return args.func(args)
    except (SceneError, MapError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
