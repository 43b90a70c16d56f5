"""Parameter sweeps: every combination of ``--grid`` values × scenes × seeds, one episode each.

An episode is exactly ``Simulator(load_scene(path, overrides)).run().metrics()`` (SPEC §8); the grid values
are ``--set`` overrides. Episodes run on local worker processes (default) or on a Dask distributed cluster
(``--scheduler tcp://HOST:8786``); either way a row is appended to the CSV and flushed as soon as its episode
finishes, so Ctrl-C keeps every finished row, and re-running the same command with the same ``--out`` skips
the rows whose key (scene file, overrides, seed) is already there.

The worker gets the scene file's *text* with the job (not just its path), so a cluster worker needs the
package, not a copy of the scenes (mesh assets must still resolve there). Runs are deterministic: the same
job gives the same row on any worker, except the wall-clock columns (:data:`TIMING_COLUMNS`).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import math
import os
import signal
import sys
import time
from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..scene import Scene, SceneError, apply_overrides, check_scene, parse_yaml, scene_from_mapping

KEY_COLUMNS = ("scene_file", "overrides", "seed")
INFO_COLUMNS = ("scene", "model", "expect", "outcome", "expect_met")
METRIC_COLUMNS = (
    "status", "reached", "collided", "collided_with", "time_s", "path_length_m", "min_clearance_m",
    "time_within_d_s", "total_abs_dyaw_deg", "max_abs_yaw_deg", "max_goal_bearing_err_deg", "turn_limited_steps",
    "steps", "wall_time_s", "controller_ms_median", "controller_ms_mean", "controller_ms_max",
)
COLUMNS = KEY_COLUMNS + INFO_COLUMNS + METRIC_COLUMNS
#: wall-clock measurements: the only columns that differ between two runs of the same job
TIMING_COLUMNS = frozenset({"wall_time_s", "controller_ms_median", "controller_ms_mean", "controller_ms_max"})
FLOAT_COLUMNS = frozenset({"time_s", "path_length_m", "min_clearance_m", "time_within_d_s", "total_abs_dyaw_deg",
                           "max_abs_yaw_deg", "max_goal_bearing_err_deg", "wall_time_s", "controller_ms_median",
                           "controller_ms_mean", "controller_ms_max"})
INT_COLUMNS = frozenset({"seed", "turn_limited_steps", "steps"})
BOOL_COLUMNS = frozenset({"reached", "collided", "expect_met"})
SEP = ";"  # between the overrides of one row


# ----------------------------------------------------------------------------------------------
# Jobs


@dataclass(frozen=True)
class Job:
    """One episode: a scene file (its text travels with the job), overrides in the order applied, a seed
    (``None``: the scene's own ``sim.seed``)."""

    scene_file: str  # as written in the CSV key
    path: str  # absolute path: error messages, and where relative mesh paths resolve
    text: str
    overrides: tuple[str, ...]
    seed: int | None

    @property
    def overrides_text(self) -> str:
        return SEP.join(self.overrides)

    def key(self, seed: int) -> tuple[str, str, str]:
        return (self.scene_file, self.overrides_text, str(seed))


def parse_grid(items: list[str]) -> list[tuple[str, list[str]]]:
    """``["controller.d_s=0.1,0.2", ...]`` → ``[("controller.d_s", ["0.1", "0.2"]), ...]``."""
    out: list[tuple[str, list[str]]] = []
    for item in items:
        if "=" not in item:
            raise SceneError(None, f"--grid {item}", "expected --grid FIELD.PATH=V1,V2,... e.g. controller.d_s=0.1,0.2")
        field, values = item.split("=", 1)
        field = field.strip()
        vals = [v.strip() for v in values.split(",")]
        if not field or any(not v for v in vals):
            raise SceneError(None, f"--grid {item}", "expected a field path and a comma-separated list of values")
        if any(SEP in v for v in vals):
            raise SceneError(None, f"--grid {item}", f"values may not contain {SEP!r}")
        if any(field == f for f, _ in out):
            raise SceneError(None, f"--grid {item}", f"{field} is given twice")
        out.append((field, vals))
    return out


def expand_scenes(items: Iterable[str | Path]) -> list[Path]:
    """Scene files; a folder stands for the ``*.yaml`` files in it (sorted)."""
    out: list[Path] = []
    for it in items:
        p = Path(it)
        if p.is_dir():
            found = sorted(p.glob("*.yaml")) + sorted(p.glob("*.yml"))
            if not found:
                raise SceneError(p, "", "expected scene files (*.yaml) in this folder, found none")
            out += found
        elif p.is_file():
            out.append(p)
        else:
            raise SceneError(p, "", "file not found")
    return out


def _scene_key(p: Path) -> str:
    """The scene file as written in the key: relative to the working folder when inside it."""
    a = p.resolve()
    try:
        return a.relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return a.as_posix()


def make_jobs(scenes: Iterable[str | Path], grid: list[tuple[str, list[str]]] | None = None,
              sets: list[str] | None = None, seeds: int | list[int] | None = None) -> list[Job]:
    """Every combination: scenes × grid values × seeds. ``sets`` are fixed overrides for every episode.
    Overrides are applied in field-path order, so the key does not depend on the order of the flags."""
    grid = grid or []
    fixed = []
    for s in sets or []:
        if "=" not in s:
            raise SceneError(None, f"--set {s}", "expected --set FIELD.PATH=VALUE")
        fixed.append((s.split("=", 1)[0].strip(), s.split("=", 1)[1].strip()))
    fields = [f for f, _ in fixed] + [f for f, _ in grid]
    dup = {f for f in fields if fields.count(f) > 1}
    if dup:
        raise SceneError(None, ", ".join(sorted(dup)), "is given more than once (in --set and --grid)")
    if isinstance(seeds, int):
        if seeds < 1:
            raise SceneError(None, "--seeds", f"expected at least 1, got {seeds}")
        seed_list: list[int | None] = list(range(seeds))
    elif seeds is None:
        seed_list = [None]
    else:
        seed_list = list(seeds)
    files = [(p, _read(p)) for p in expand_scenes(scenes)]
    combos = []
    for combo in itertools.product(*[[(f, v) for v in vals] for f, vals in grid]):
        ov = sorted(fixed + list(combo), key=lambda fv: fv[0])
        combos.append(tuple(f"{f}={v}" for f, v in ov))
    # seeds outermost, scenes innermost: every stretch of the run is a sample of the whole sweep, so the
    # progress bar's ETA is fair early on and an interrupted sweep has covered every scene and value
    return [Job(_scene_key(p), str(p.resolve()), text, overrides, seed)
            for seed in seed_list for overrides in combos for p, text in files]


def _read(p: Path) -> str:
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(p, "", f"cannot read the file ({e})") from None


# ----------------------------------------------------------------------------------------------
# The worker side


_SCENES: dict[tuple[str, str, tuple[str, ...]], Scene] = {}


def job_scene(job: Job) -> Scene:
    """The scene of a job, as ``load_scene(path, overrides)`` would give it, from the text carried by the job
    (cached per worker: the seeds of one combination share it)."""
    k = (job.path, job.text, job.overrides)
    sc = _SCENES.get(k)
    if sc is None:
        path = Path(job.path)
        raw = parse_yaml(job.text, path)
        if job.overrides:
            apply_overrides(raw, list(job.overrides), path)
        sc = scene_from_mapping(raw, path, path.parent)
        check_scene(sc)
        if len(_SCENES) > 256:
            _SCENES.clear()
        _SCENES[k] = sc
    if job.seed is not None and job.seed != sc.sim.seed:
        sc = sc.with_params(sim={"seed": job.seed})
    return sc


def outcome_of(m: dict) -> str:
    return "reached" if m["reached"] else ("collided" if m["collided"] else "not_reached")


def run_job(job: Job) -> dict[str, Any]:
    """Run one episode and return its CSV row (a dict over :data:`COLUMNS`)."""
    from ..malloc_tuning import keep_freed_memory
    from ..sim import Simulator

    keep_freed_memory()  # once per process; a Dask worker was not started by our command line
    scene = job_scene(job)
    m = Simulator(scene).run().metrics()
    outcome = outcome_of(m)
    row: dict[str, Any] = {
        "scene_file": job.scene_file, "overrides": job.overrides_text, "seed": scene.sim.seed,
        "scene": scene.name, "model": scene.controller.model, "expect": scene.expect or "",
        "outcome": outcome, "expect_met": "" if scene.expect is None else (outcome == scene.expect),
    }
    for c in METRIC_COLUMNS:
        row[c] = m.get(c, "")
    return row


# ----------------------------------------------------------------------------------------------
# The CSV


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else ("-inf" if v < 0 else "nan"))
    return str(v)


def parse_row(row: dict[str, str]) -> dict[str, Any]:
    """A CSV row with its numbers and booleans typed again."""
    out: dict[str, Any] = {}
    for k, v in row.items():
        if k in FLOAT_COLUMNS:
            out[k] = float(v) if v != "" else math.nan
        elif k in INT_COLUMNS:
            out[k] = int(v) if v != "" else None
        elif k in BOOL_COLUMNS:
            out[k] = {"True": True, "False": False}.get(v)
        else:
            out[k] = v
    return out


def read_rows(path: str | Path) -> list[dict[str, Any]]:
    """Every complete row of a sweep CSV, typed."""
    p = Path(path)
    if not p.exists():
        return []
    with p.open(newline="", encoding="utf-8") as f:
        rd = csv.DictReader(f)
        return [parse_row(r) for r in rd if None not in r.values() and None not in r]


def overrides_dict(text: str) -> dict[str, str]:
    return dict(item.split("=", 1) for item in text.split(SEP) if item) if text else {}


class ResultsFile:
    """Append-only CSV of rows, one flushed line per finished episode. Opening an existing file checks its
    header, drops a last line cut short (a kill in the middle of a write) and reads the keys already done."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.done: set[tuple[str, str, str]] = set()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists() and self.path.stat().st_size > 0:
            self._repair()
            with self.path.open(newline="", encoding="utf-8") as f:
                rd = csv.reader(f)
                header = next(rd, None)
                if header is not None and tuple(header) != COLUMNS:
                    raise SceneError(self.path, "", "expected a sweep CSV with the columns "
                                     f"{', '.join(COLUMNS)}; this file has other columns (use another --out)")
                for r in rd:
                    if len(r) == len(COLUMNS):
                        self.done.add((r[0], r[1], r[2]))
            self._f = self.path.open("a", newline="", encoding="utf-8")
            self._w = csv.writer(self._f)
        else:
            self._f = self.path.open("w", newline="", encoding="utf-8")
            self._w = csv.writer(self._f)
            self._w.writerow(COLUMNS)
            self._flush()

    def _repair(self) -> None:
        data = self.path.read_bytes()
        if not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1
            with self.path.open("r+b") as f:
                f.truncate(cut)

    def _flush(self) -> None:
        self._f.flush()
        os.fsync(self._f.fileno())

    def append(self, row: dict[str, Any]) -> None:
        self._w.writerow([_cell(row.get(c)) for c in COLUMNS])
        self._flush()
        self.done.add((row["scene_file"], row["overrides"], str(row["seed"])))

    def close(self) -> None:
        self._f.close()


# ----------------------------------------------------------------------------------------------
# Runners: each yields rows as episodes finish


def _run_serial(jobs: list[Job]) -> Iterator[dict[str, Any]]:
    for j in jobs:
        yield run_job(j)


def _worker_main(conn: Any) -> None:
    """A local worker process: run each job it is sent, send back ``(True, row)`` or ``(False, error)``."""
    # Ctrl-C goes to the whole process group: the parent handles it (keeps the rows, stops the workers)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            job = conn.recv()
        except EOFError:  # the parent is gone
            return
        if job is None:
            return
        try:
            reply: tuple[bool, Any] = (True, run_job(job))
        except Exception as e:  # noqa: BLE001 - handed to the parent, which raises it
            import traceback
            e.add_note(f"(in a sweep worker process)\n{traceback.format_exc()}")
            reply = (False, e)
        try:
            conn.send(reply)
        except Exception as e:  # noqa: BLE001 - an error that does not pickle: send its text
            conn.send((False, RuntimeError(f"{type(reply[1]).__name__}: {reply[1]} ({e})")))


def _run_processes(jobs: list[Job], workers: int) -> Iterator[dict[str, Any]]:
    """Run ``jobs`` on ``workers`` forked processes, two jobs in flight per process, rows as they finish.

    A pool of its own (a pipe per worker, no threads, no shared queues): interrupted at any moment it stops
    its workers and leaves nothing behind that the interpreter waits for at exit. concurrent.futures'
    ProcessPoolExecutor could hang there, after the summary was printed, when Ctrl-C landed inside one of its
    lock sections or a worker was stopped while writing to its shared result queue.
    """
    import multiprocessing as mp
    import threading
    from multiprocessing.connection import wait

    from .. import sim  # noqa: F401 - imported before the fork, so workers start warm

    # Ctrl-C only sets a flag; the loop turns it into KeyboardInterrupt at a point of its own
    stop = threading.Event()
    old_handler = None
    if threading.current_thread() is threading.main_thread():
        old_handler = signal.signal(signal.SIGINT, lambda *_: stop.set())
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    procs: dict[Any, Any] = {}  # the parent's end of a worker's pipe -> the worker's process
    in_flight: dict[Any, int] = {}  # per worker: jobs sent and not answered yet
    it = iter(jobs)
    clean = False

    def died(conn: Any) -> RuntimeError:
        p = procs[conn]
        p.join(timeout=1)
        return RuntimeError(f"a sweep worker process died (exit code {p.exitcode}) while it ran an episode; the "
                            "rows finished so far are kept")

    def send_next(conn: Any) -> None:
        job = next(it, None)
        if job is None:
            return
        try:
            conn.send(job)
        except (BrokenPipeError, ConnectionResetError):
            raise died(conn) from None
        in_flight[conn] += 1

    try:
        for i in range(workers):  # the caller asks for no more workers than jobs
            here, there = ctx.Pipe()
            p = ctx.Process(target=_worker_main, args=(there,), daemon=True, name=f"sweep-worker-{i}")
            p.start()
            there.close()
            procs[here], in_flight[here] = p, 0
        # one job each, then a second that waits in each worker's pipe, so a worker never idles while the
        # parent writes a row
        for _ in range(2):
            for conn in procs:
                send_next(conn)
        while True:
            active = [conn for conn, n in in_flight.items() if n]
            if not active:
                break
            if stop.is_set():
                raise KeyboardInterrupt
            by_sentinel = {procs[conn].sentinel: conn for conn in active}
            for r in wait(active + list(by_sentinel), timeout=0.1):
                conn = by_sentinel.get(r, r)
                if not in_flight[conn]:
                    continue  # its reply and its exit were both ready: handled once
                try:
                    ok, value = conn.recv()
                except (EOFError, ConnectionResetError):
                    raise died(conn) from None
                if not ok:
                    raise value
                in_flight[conn] -= 1
                yield value
                if stop.is_set():
                    raise KeyboardInterrupt
                send_next(conn)
        for conn in procs:
            try:
                conn.send(None)  # done: the worker returns
            except OSError:
                pass  # already gone; joined below
        clean = True
    finally:
        for p in procs.values():
            if not clean and p.is_alive():
                p.terminate()
        for p in procs.values():
            p.join(timeout=5)
            if p.is_alive():
                p.kill()
                p.join()
        if old_handler is not None:
            signal.signal(signal.SIGINT, old_handler)


def _run_dask(jobs: list[Job], scheduler: Any) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SystemExit("error: --scheduler needs dask's distributed package: pip install 'fpm-playground[batch]'")
    own = not isinstance(scheduler, Client)
    client = Client(scheduler, set_as_default=False) if own else scheduler
    futures = []
    try:
        futures = [client.submit(run_job, j, pure=False) for j in jobs]
        for fut in as_completed(futures, loop=client.loop):
            yield fut.result()
    finally:
        if futures:
            client.cancel([f for f in futures if not f.done()])
        if own:
            client.close()


# ----------------------------------------------------------------------------------------------
# The sweep


@dataclass
class SweepResult:
    out: Path
    total: int  # jobs in the sweep
    skipped: int  # already in the CSV
    ran: int  # finished in this call
    interrupted: bool
    wall_s: float
    keys: set  # every key of the sweep


def sweep(jobs: list[Job], out: str | Path, workers: int | None = None, scheduler: Any = None,
          progress: bool = True, on_row: Callable[[dict], None] | None = None) -> SweepResult:
    """Run the jobs not yet in ``out``; rows are appended as they finish. ``workers=1`` runs in this process;
    ``scheduler`` (an address or a ``distributed.Client``) runs on Dask. Ctrl-C stops the run and keeps the
    finished rows (``interrupted`` is then True); the caller decides the exit code."""
    t0 = time.perf_counter()
    # validate every (scene, overrides) combination before anything runs or is written: a typo fails at once
    for j in {(j.path, j.text, j.overrides): j for j in jobs}.values():
        job_scene(j)
    res = ResultsFile(out)
    all_keys = set()
    todo = []
    seen = set()
    for j in jobs:
        # a job without an explicit seed runs with the scene's own seed: resolve it for the key
        seed = j.seed if j.seed is not None else job_scene(j).sim.seed
        k = j.key(seed)
        all_keys.add(k)
        if k in res.done or k in seen:
            continue
        seen.add(k)
        todo.append(j)
    skipped = len(jobs) - len(todo)
    bar = None
    if progress and todo:
        try:
            from tqdm import tqdm
        except ImportError:  # an optional extra: run without a bar
            tqdm = None
    if progress and todo and tqdm is not None:
        bar = tqdm(total=len(todo), unit="ep", desc="sweep", dynamic_ncols=True, smoothing=0.05,
                   file=sys.stderr)
    n = 0
    interrupted = False
    if scheduler is not None:
        rows = _run_dask(todo, scheduler)
    elif (workers or os.cpu_count() or 1) <= 1 or len(todo) <= 1:
        rows = _run_serial(todo)
    else:
        rows = _run_processes(todo, min(workers or os.cpu_count() or 1, len(todo)))
    try:
        for row in rows:
            res.append(row)
            n += 1
            if on_row is not None:
                on_row(row)
            if bar is not None:
                bar.update(1)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        close = getattr(rows, "close", None)
        if close is not None:
            try:
                close()
            except KeyboardInterrupt:
                interrupted = True
        if bar is not None:
            bar.close()
        res.close()
    return SweepResult(Path(out), len(jobs), skipped, n, interrupted, time.perf_counter() - t0, all_keys)


# ----------------------------------------------------------------------------------------------
# Summary


def _mean(xs: list[float]) -> float:
    xs = [x for x in xs if x is not None and not math.isnan(x)]
    return sum(xs) / len(xs) if xs else math.nan


def group_value(row: dict[str, Any], field: str) -> str:
    if field in row and field not in ("overrides",):
        return str(row[field])
    ov = overrides_dict(row.get("overrides", ""))
    return ov.get(field, "(scene)")


def summarise(rows: list[dict[str, Any]], by: list[str]) -> list[dict[str, Any]]:
    """Per group: episodes, success rate, collisions, mean time to goal (reached episodes), mean rotation
    (total |Δyaw|), worst (smallest) clearance, and how often the scene's ``expect:`` was met."""
    groups: dict[tuple, list] = defaultdict(list)
    for r in rows:
        groups[tuple(group_value(r, f) for f in by)].append(r)
    out = []
    for g, rs in groups.items():
        reached = [r for r in rs if r["reached"]]
        with_expect = [r for r in rs if r.get("expect_met") is not None]
        out.append({
            **dict(zip(by, g)),
            "episodes": len(rs),
            "success_rate": len(reached) / len(rs),
            "collisions": sum(1 for r in rs if r["collided"]),
            "mean_time_s": _mean([r["time_s"] for r in reached]),
            "mean_rotation_deg": _mean([r["total_abs_dyaw_deg"] for r in rs]),
            "mean_rotation_reached_deg": _mean([r["total_abs_dyaw_deg"] for r in reached]),
            "min_clearance_m": min((r["min_clearance_m"] for r in rs), default=math.nan),
            "expect_met": (sum(1 for r in with_expect if r["expect_met"]) / len(with_expect)) if with_expect else None,
        })
    return out


def _num_or_text(v: str) -> tuple:
    try:
        return (0, float(v), "")
    except ValueError:
        return (1, 0.0, v)


def print_summary(summary: list[dict[str, Any]], by: list[str], file: Any = None) -> None:
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:  # an optional extra: plain lines
        for s in sorted(summary, key=lambda s: tuple(_num_or_text(s[f]) for f in by)):
            print(" ".join(f"{f}={s[f]}" for f in by), f"episodes={s['episodes']}",
                  f"success={100 * s['success_rate']:.0f}%", f"collisions={s['collisions']}",
                  f"mean_time_s={s['mean_time_s']:.1f}", f"mean_rotation_deg={s['mean_rotation_deg']:.0f}",
                  f"min_clearance_m={s['min_clearance_m']:.3f}", file=file or sys.stdout)
        return

    t = Table(title="sweep summary", title_justify="left")
    for f in by:
        t.add_column(f)
    for name in ("episodes", "success", "collisions", "mean time to goal", "mean rotation", "rotation (reached)",
                 "min clearance", "expect met"):
        t.add_column(name, justify="right")
    for s in sorted(summary, key=lambda s: tuple(_num_or_text(s[f]) for f in by)):
        t.add_row(*[s[f] for f in by], str(s["episodes"]), f"{100 * s['success_rate']:.0f}%", str(s["collisions"]),
                  "-" if math.isnan(s["mean_time_s"]) else f"{s['mean_time_s']:.1f} s",
                  f"{s['mean_rotation_deg']:.0f} deg",
                  "-" if math.isnan(s["mean_rotation_reached_deg"]) else f"{s['mean_rotation_reached_deg']:.0f} deg",
                  f"{s['min_clearance_m']:.3f} m",
                  "-" if s["expect_met"] is None else f"{100 * s['expect_met']:.0f}%")
    out = file or sys.stdout
    Console(file=out, width=None if getattr(out, "isatty", lambda: False)() else 160).print(t)


# ----------------------------------------------------------------------------------------------
# CLI: playground sweep


def add_parser(sub: Any) -> None:
    sw = sub.add_parser("sweep", help="run every combination of parameter values over scenes and seeds, "
                        "append the metrics to a CSV (resumable), print a summary",
                        description="Example: playground sweep scenes/suite --grid controller.model=circle,"
                        "footprint,by_height --seeds 3 --out results.csv")
    sw.add_argument("scenes", nargs="+", help="scene files or folders of them")
    sw.add_argument("--grid", action="append", default=[], metavar="FIELD=V1,V2,...",
                    help="a swept field and its values (repeatable: every combination runs)")
    sw.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="a fixed override for every episode, e.g. sensors.0.noise_std=0.01 (repeatable)")
    sw.add_argument("--seeds", type=int, default=None,
                    help="run seeds 0..N-1 (overrides sim.seed; without sensor noise every seed re-runs the "
                    "same episode); default: the scene's own seed")
    sw.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per CPU)")
    sw.add_argument("--scheduler", default=None, metavar="tcp://HOST:8786",
                    help="run on this Dask distributed scheduler instead of local processes")
    sw.add_argument("--out", required=True, help="results CSV (appended to; re-running resumes)")
    sw.add_argument("--by", action="append", default=None, metavar="FIELD",
                    help="group the summary by these (a swept field, scene, scene_file, model, seed; "
                    "default: the swept fields)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)


def cmd_sweep(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise SceneError(None, "--workers", f"expected at least 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise SceneError(None, "--workers", "the Dask cluster has its own workers: give --workers or --scheduler")
    grid = parse_grid(args.grid)
    jobs = make_jobs(args.scenes, grid, args.set, args.seeds)
    res = sweep(jobs, args.out, workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    rows = [r for r in read_rows(args.out) if (r["scene_file"], r["overrides"], str(r["seed"])) in res.keys]
    by = args.by or [f for f, _ in grid] or ["scene"]
    if rows:
        print_summary(summarise(rows, by), by)
    done = len({(r["scene_file"], r["overrides"], str(r["seed"])) for r in rows})
    msg = (f"{res.ran} episodes run in {res.wall_s:.1f} s, {res.skipped} already in {args.out}; "
           f"{done}/{res.total} done")
    if res.interrupted:
        print(f"interrupted: {msg}. Run the same command again to resume.", file=sys.stderr)
        return 130
    print(msg)
    return 0
