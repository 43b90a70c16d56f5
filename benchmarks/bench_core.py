"""Speed of the simulator core: median controller time per step and simulated steps per second.

    python benchmarks/bench_core.py [--repeats 5] [--against GIT_REF]

Scenes: the paper's situation C (2 heights x 481 beams, 360-direction grid), the paper's four situations A-D
run back to back (what `playground sweep` runs 250 times in the 1,000-episode target), and a generated field of
100 boxes. Each figure is the median over repeated full episodes in this one process. Targets (README.md "Speed", this
2-core machine, compiled kernels): controller <= 0.06 ms per step, >= 10,000 steps/s on the paper scene, >= 5,000
with 100 boxes. FPM_PLAYGROUND_KERNELS=numpy measures the numpy reference path instead.

``--against GIT_REF`` also runs the core of that commit (checked out into a temporary git worktree and imported
under another name) in the same process, interleaved with this one episode by episode, and prints the ratio
(baseline wall time / this wall time, median over pairs of runs, the baseline first in every other pair): both
see the same load on the machine.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground.clutter import clutter_scene  # noqa: E402
from playground.malloc_tuning import keep_freed_memory  # noqa: E402


def run_episode(sim, max_steps: int) -> tuple[int, float, list[float]]:
    sim.reset()
    ctrl = []
    t0 = time.perf_counter()
    n = 0
    while not sim.done and n < max_steps:
        rec = sim.step()
        ctrl.append(rec.controller_s)
        n += 1
    return n, time.perf_counter() - t0, ctrl


@contextmanager
def baseline(ref: str | None):
    """The package as of ``ref`` (None: no baseline, None is yielded), from a temporary git worktree that is
    removed afterwards."""
    if ref is None:
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="bench_baseline_") as tmp:
        mod, tree = load_baseline(ref, Path(tmp))
        try:
            yield mod
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True)


def load_baseline(ref: str, tmp: Path):
    """The package as of ``ref``, imported as ``playground_baseline`` from a worktree in ``tmp``."""
    tree = tmp / "tree"
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", "-f", str(tree), ref], check=True, capture_output=True
    )
    spec = importlib.util.spec_from_file_location(
        "playground_baseline",
        tree / "playground" / "__init__.py",
        submodule_search_locations=[str(tree / "playground")],
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules["playground_baseline"] = mod
    spec.loader.exec_module(mod)
    return mod, tree


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--max-steps", type=int, default=2000)
    ap.add_argument("--against", metavar="GIT_REF", help="also run this commit's core, interleaved, and print ratios")
    ap.add_argument(
        "--default-malloc",
        action="store_true",
        help="leave glibc's heap trimming as it is (playground/malloc_tuning.py: what the command line changes)",
    )
    a = ap.parse_args()
    if not a.default_malloc:
        keep_freed_memory()
    from playground import kernels

    if kernels.enabled():
        kernels.get()  # compiled or loaded from the cache before anything is timed
    print(f"kernels: {kernels.mode()}")
    scenes = ROOT / "playground" / "scenes"
    cases = [
        ("paper_situation_c", [scenes / "paper_situation_c.yaml"], 0.06, 10000),
        ("paper A-D in turn", [scenes / f"paper_situation_{s}.yaml" for s in "abcd"], None, None),
        (
            "clutter_100_boxes",
            [clutter_scene(7, n_boxes=100, length_m=20.0, width_m=10.0, max_time_s=60.0)],
            0.06,
            5000,
        ),
    ]
    with baseline(a.against) as base:
        head = f"{'scene':<20} {'steps':>6} {'ctrl ms (median)':>17} {'steps/s (median)':>17}"
        print(head + ("   vs " + a.against + " (x faster)" if base else "") + "   targets")
        for name, items, ctrl_target, sps_target in cases:

            def sims(pkg, items=items):
                return [pkg.Simulator(pkg.load_scene(s) if isinstance(s, Path) else s) for s in items]

            ours = sims(sys.modules["playground"])
            theirs = sims(base) if base else None
            sps, ctrl_ms, ratios, steps = [], [], [], 0
            for rep in range(a.repeats):
                n_tot, wall, ctrl = 0, 0.0, []
                # the baseline runs first every other repeat: whichever runs second does not always gain (or lose)
                first = bool(theirs) and rep % 2 == 1
                if first:
                    wall_b = sum(run_episode(sim, a.max_steps)[1] for sim in theirs)
                for sim in ours:
                    n, w, c = run_episode(sim, a.max_steps)
                    n_tot, wall, ctrl = n_tot + n, wall + w, ctrl + c
                if theirs:
                    if not first:
                        wall_b = sum(run_episode(sim, a.max_steps)[1] for sim in theirs)
                    ratios.append(wall_b / wall)
                sps.append(n_tot / wall)
                ctrl_ms.append(statistics.median(ctrl) * 1e3)
                steps = n_tot
            line = f"{name:<20} {steps:>6} {statistics.median(ctrl_ms):>17.3f} {statistics.median(sps):>17.0f}"
            if theirs:
                line += f"   {statistics.median(ratios):.2f}x (runs: {', '.join(f'{x:.2f}' for x in ratios)})"
            if ctrl_target is not None:
                line += f"   <= {ctrl_target} ms, >= {sps_target}/s"
            print(line + f"   (steps/s of the runs: {[round(v) for v in sps]})", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
