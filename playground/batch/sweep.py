"""``playground sweep``: every combination of ``--grid`` values × scenes × seeds, one episode each, one CSV
row each, and a summary.

An episode is what ``Simulator(load_scene(path, overrides)).run().metrics()`` gives (docs/method.md §10); the
grid values are ``--set`` overrides. Episodes run on local worker processes (default) or on a Dask distributed
cluster (``--scheduler tcp://HOST:8786``); either way a row is appended to the CSV and flushed as soon as its
episode finishes, so Ctrl-C keeps every finished row, and re-running the same command with the same ``--out``
skips the rows whose key (scene file, overrides, seed) is already there. docs/batch.md has the details.

The parts: :mod:`.jobs` (what the jobs are, running one), :mod:`.pool` (where they run), :mod:`.results`
(the CSV), :mod:`.summary` (the table printed at the end).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..scene import SceneError
from .jobs import Job, job_scene, make_jobs, parse_grid, run_job
from .pool import run_dask, run_processes, run_serial
from .results import ResultsFile, read_rows, row_key
from .summary import print_summary, summarise


@dataclass
class SweepResult:
    out: Path
    total: int  # episodes in the sweep (distinct jobs)
    skipped: int  # already in the CSV
    ran: int  # finished in this call
    interrupted: bool
    wall_s: float
    keys: set  # every key of the sweep


def _progress_bar(total: int) -> Any:
    """A tqdm bar on stderr, or None without the optional extra."""
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="ep", desc="sweep", dynamic_ncols=True, smoothing=0.05, file=sys.stderr)


def sweep(
    jobs: list[Job],
    out: str | Path,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    on_row: Callable[[dict], None] | None = None,
    leave_out_unplaced: bool = False,
) -> SweepResult:
    """Run the jobs not yet in ``out``; rows are appended as they finish. ``workers=1`` runs in this process;
    ``scheduler`` (an address or a ``distributed.Client``) runs on Dask. Ctrl-C stops the run and keeps the
    finished rows (``interrupted`` is then True); the caller decides the exit code. ``leave_out_unplaced``
    (route sweeps): a job whose start or goal the robot does not fit on (a route node placed for a smaller
    robot, too close to a wall) is left out, and said so, instead of failing the sweep."""
    t0 = time.perf_counter()
    # validate every (scene, overrides) combination before anything runs or is written: a typo fails at once;
    # a job without an explicit seed runs with the scene's own seed, kept here for its key
    own_seed, unplaced = {}, {}
    for k, j in {j.combination: j for j in jobs}.items():
        try:
            own_seed[k] = job_scene(j).sim.seed
        except SceneError as e:
            if not leave_out_unplaced or e.field_path not in ("robot.start", "robot.goal"):
                raise
            unplaced[k] = e.field_path
    if unplaced:
        jobs = [j for j in jobs if j.combination not in unplaced]
        starts = sum(1 for f in unplaced.values() if f == "robot.start")
        print(
            f"{len(unplaced)} route edge(s) left out: the robot does not fit at the start ({starts}) or goal "
            f"({len(unplaced) - starts}) node",
            file=sys.stderr,
        )
    results = ResultsFile(out)
    all_keys = set()
    todo = []
    for job in jobs:
        key = job.key(job.seed if job.seed is not None else own_seed[job.combination])
        if key not in all_keys and key not in results.done:
            todo.append(job)
        all_keys.add(key)
    skipped = len(all_keys & results.done)  # a job listed twice (two equal route edges) is one episode
    bar = _progress_bar(len(todo)) if progress and todo else None
    workers = workers or os.cpu_count() or 1
    if scheduler is not None:
        rows = run_dask(run_job, todo, scheduler)
    elif workers <= 1 or len(todo) <= 1:
        rows = run_serial(run_job, todo)
    else:
        rows = run_processes(run_job, todo, min(workers, len(todo)))
    ran = 0
    interrupted = False
    try:
        for row in rows:
            results.append(row)
            ran += 1
            if on_row is not None:
                on_row(row)
            if bar is not None:
                bar.update(1)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        try:
            rows.close()
        except KeyboardInterrupt:
            interrupted = True
        if bar is not None:
            bar.close()
        results.close()
    return SweepResult(Path(out), len(all_keys), skipped, ran, interrupted, time.perf_counter() - t0, all_keys)


# ----------------------------------------------------------------------------------------------
# CLI: playground sweep


def add_parser(sub: Any) -> None:
    parser = sub.add_parser(
        "sweep",
        help="run every combination of parameter values over scenes and seeds, "
        "append the metrics to a CSV (resumable), print a summary",
        description="Example: playground sweep scenes/suite --grid controller.model=circle,"
        "footprint,by_height --seeds 3 --out results.csv",
    )
    parser.add_argument("scenes", nargs="+", help="scene files or folders of them")
    parser.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="FIELD=V1,V2,...",
        help="a swept field and its values (repeatable: every combination runs)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="a fixed override for every episode, e.g. sensors.0.noise_std=0.01 (repeatable)",
    )
    parser.add_argument(
        "--seeds",
        type=int,
        default=None,
        help="run seeds 0..N-1 (overrides sim.seed; without sensor noise every seed re-runs the "
        "same episode); default: the scene's own seed",
    )
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per CPU)")
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:8786",
        help="run on this Dask distributed scheduler instead of local processes",
    )
    parser.add_argument(
        "--routes",
        metavar="GRAPH.geojson",
        default=None,
        help="one episode per edge of a Nav2 route graph (start on its first node facing the "
        "second, goal on the second), e.g. with a scene from playground import-map",
    )
    parser.add_argument("--out", required=True, help="results CSV (appended to; re-running resumes)")
    parser.add_argument(
        "--by",
        action="append",
        default=None,
        metavar="FIELD",
        help="group the summary by these (a swept field, scene, scene_file, model, seed; default: the swept fields)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=cmd_sweep)


def cmd_sweep(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise SceneError(None, "--workers", f"expected at least 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise SceneError(None, "--workers", "the Dask cluster has its own workers: give --workers or --scheduler")
    grid = parse_grid(args.grid)
    routes = None
    if args.routes:
        from ..mapscene import route_overrides

        routes = [overrides for _, overrides in route_overrides(args.routes)]
    jobs = make_jobs(args.scenes, grid, args.set, args.seeds, routes=routes)
    result = sweep(
        jobs,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.no_progress,
        leave_out_unplaced=routes is not None,
    )
    rows = [r for r in read_rows(args.out) if row_key(r) in result.keys]
    by = args.by or [f for f, _ in grid] or ["scene"]
    if rows:
        print_summary(summarise(rows, by), by)
    done = len({row_key(r) for r in rows})
    msg = (
        f"{result.ran} episodes run in {result.wall_s:.1f} s, {result.skipped} already in {args.out}; "
        f"{done}/{result.total} done"
    )
    if result.interrupted:
        print(f"interrupted: {msg}. Run the same command again to resume.", file=sys.stderr)
        return 130
    print(msg)
    return 0
