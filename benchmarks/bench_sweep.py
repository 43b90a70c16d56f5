"""The 1,000-episode target: the README's sweep of the paper's four situations, timed as a user runs it.

    python benchmarks/bench_sweep.py [--seeds 250] [--workers 2] [--pairs 2] [--against GIT_REF]

Runs ``playground sweep paper_situation_{a,b,c,d} --seeds N`` (4 N episodes; 1,000 with the default) as a separate
process, ``--pairs`` times, and prints each run's wall time: process start, imports, loading the kernels and the
workers included, as on the command line. Target (README.md "Speed", this 2-core machine): 1,000 episodes in
<= 60 s.

``--against GIT_REF`` runs that commit's command line too (from a temporary git worktree, its kernels compiled
into the shared cache before anything is timed), alternating with this checkout's, the baseline first in every
other pair, and says whether the two sweeps' rows agree (matched by scene and seed, the timing columns aside):
the machine's speed drifts by up to 2x within minutes, so only runs close in time compare.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = [ROOT / "playground" / "scenes" / f"paper_situation_{s}.yaml" for s in "abcd"]
TIMING = {"wall_time_s", "controller_ms_median", "controller_ms_mean", "controller_ms_max"}
LEFT_OUT = TIMING | {"scene_file"}  # the rows are matched by the scene's file name instead


def sweep(tree: Path, seeds: int, workers: int, out: Path) -> float:
    """Wall seconds of one sweep with the package of ``tree`` (PYTHONPATH first, ahead of any install)."""
    env = dict(os.environ, PYTHONPATH=str(tree) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cmd = [sys.executable, "-m", "playground", "sweep", *map(str, SCENES), "--seeds", str(seeds)]
    cmd += ["--workers", str(workers), "--no-progress", "--out", str(out)]
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def rows(path: Path) -> dict[tuple[str, str], dict[str, str]]:
    """A sweep's rows by (scene, seed), without the timing columns (the rows come in the order workers finish)."""
    with open(path, newline="") as f:
        return {
            (Path(r["scene_file"]).name, r["seed"]): {k: v for k, v in r.items() if k not in LEFT_OUT}
            for r in csv.DictReader(f)
        }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=250, help="seeds per scene (4 scenes)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--pairs", type=int, default=2, help="how many times each is run")
    ap.add_argument("--against", metavar="GIT_REF", help="also time this commit's sweep, alternating")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        tmp = Path(tmp)
        trees = {"this checkout": ROOT}
        if a.against:
            tree = tmp / "tree"
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "add", "--detach", "-f", str(tree), a.against],
                check=True,
                capture_output=True,
            )
            trees[a.against] = tree
        try:
            for tree in trees.values():  # compile or load the kernels before anything is timed
                env = dict(os.environ, PYTHONPATH=str(tree))
                warm = [sys.executable, "-c", "from playground import kernels; kernels.get()"]
                subprocess.run(warm, env=env, check=True, capture_output=True)
            times: dict[str, list[float]] = {n: [] for n in trees}
            outs: dict[str, Path] = {}
            names = list(trees)
            for i in range(a.pairs):
                for name in names if i % 2 else names[::-1]:  # the baseline first in every other pair
                    out = tmp / f"{len(times[name])}_{names.index(name)}.csv"
                    times[name].append(sweep(trees[name], a.seeds, a.workers, out))
                    outs.setdefault(name, out)
                    print(f"{name:<14} run {len(times[name])}: {times[name][-1]:6.1f} s", flush=True)
        finally:
            if a.against:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tmp / "tree")])
        n = 4 * a.seeds
        for name in names:
            t = times[name]
            runs = ", ".join(f"{x:.1f}" for x in t)
            print(f"{name:<14} {n} episodes, {a.workers} workers: median {statistics.median(t):.1f} s (runs {runs})")
        if a.against:
            same = rows(outs[names[0]]) == rows(outs[names[1]])
            print(f"the rows of the two sweeps (scene, seed; timing columns aside): {'the same' if same else 'DIFFER'}")
    print("target: 1,000 episodes in <= 60 s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
