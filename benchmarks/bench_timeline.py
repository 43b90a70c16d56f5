"""Benchmark of the web playground's timeline (not a test): memory of a 90 s episode's timeline and the server's
time to answer a jump to any step.

    python benchmarks/bench_timeline.py [--scene paper_situation_c.yaml] [--model circle] [--jumps 300]

The circle model on paper situation C stops before obstacle 1 and times out: 90 s, 1,800 steps. Prints the
memory the episode's history holds (tracemalloc: every Python allocation the session made while running it, and
the checkpoints' pickled size) against the budget of 150 MB, then the medians (and 95th percentiles, maxima) of a
jump to a random step: the session's seek + snapshot (the core run again from the checkpoint before the step),
and the same plus the App's push of the panels and the 3-D scene (viser messages built and queued; no tab
connected), against the budget of 100 ms.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from playground.resources import default_scene_path  # noqa: E402
from playground.web.app import App, free_port  # noqa: E402


def stats(ms: list[float]) -> str:
    q = statistics.quantiles(ms, n=20)
    return f"median {statistics.median(ms):6.1f} ms   p95 {q[18]:6.1f} ms   max {max(ms):6.1f} ms"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(default_scene_path()))
    ap.add_argument("--model", default="circle")
    ap.add_argument("--jumps", type=int, default=300)
    ap.add_argument("--compare", action="store_true", help="Compare models: three runs on the timeline")
    a = ap.parse_args()
    app = App(a.scene, port=free_port(), start=False)
    try:
        app.set_param("model", a.model)
        if a.compare:
            app.set_compare(True)
        app.reset()
        tracemalloc.start()
        base = tracemalloc.get_traced_memory()[0]
        t0 = time.perf_counter()
        while not app.done:
            app.step_once()
        run_s = time.perf_counter() - t0
        held = tracemalloc.get_traced_memory()[0] - base
        tracemalloc.stop()
        n = app.steps
        tl = sum(h.timeline.nbytes() for _, _, h in app.runs)
        cps = sum(len(h.timeline.checkpoints) for _, _, h in app.runs)
        print(
            f"{app.sim.scene.name}, model {a.model}{' + compare' if a.compare else ''}: {n} steps "
            f"({n * app.sim.scene.sim.dt:.0f} s simulated, {app.sim.status}), run in {run_s:.1f} s"
        )
        print(
            f"memory held by the episode's history: {held / 1e6:.1f} MB (tracemalloc; budget 150 MB); "
            f"{cps} checkpoints, {tl / 1e6:.2f} MB pickled"
        )
        rng = random.Random(1)
        ks = [rng.randrange(0, n + 1) for _ in range(a.jumps)]
        seek_ms, push_ms = [], []
        for k in ks:
            t = time.perf_counter()
            app.seek(k)
            snap = app.snapshot()
            seek_ms.append((time.perf_counter() - t) * 1e3)
        for k in ks:
            t = time.perf_counter()
            app.seek(k)
            app.push(app.snapshot())
            push_ms.append((time.perf_counter() - t) * 1e3)
        worst = [k for k in range(app.history.timeline.EVERY - 1, n, app.history.timeline.EVERY)][: a.jumps // 3]
        worst_ms = []
        for k in worst:  # the farthest from a checkpoint, each jump from far away (no replay to go on from)
            app.seek(0)
            app.snapshot()
            t = time.perf_counter()
            app.seek(k)
            snap = app.snapshot()
            worst_ms.append((time.perf_counter() - t) * 1e3)
        assert snap.step == worst[-1]
        print(f"jump to a random step, seek + snapshot:        {stats(seek_ms)}   (budget 100 ms)")
        print(f"jump to a random step, + push to the page:     {stats(push_ms)}")
        print(f"jump to {app.history.timeline.EVERY - 1} steps past a checkpoint, seek + snapshot: {stats(worst_ms)}")
    finally:
        app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
