"""Paper situation C back to back for a while, in windows: the figures of the fast minutes and of the slow ones.

    python benchmarks/bench_windows.py [--seconds 120] [--window 9] [--fast 11000] [--against GIT_REF]

This 2-core machine's speed swings by 2x and more within minutes (README.md "Speed": the slow spells are a slower
core, not lost time slices), so one median over a few repeats mixes spells. Here episodes of situation C run back
to back for ``--seconds``; every ``--window`` episodes make a window, whose figures are the medians of its
episodes taken as `bench_core.py` takes them: the episode's steps over its wall time, and the median over its
steps of the controller's time (``StepRecord.controller_s``). Printed: every window, then the median of the
windows, and the medians over the windows at ``--fast`` steps/s or more (the fast minutes) and over the rest.

``--against GIT_REF`` runs that commit's core too (a temporary git worktree, imported under another name, as
`bench_core.py --against` does), window about window, and prints the same figures for it and the ratios of
each pair of neighbouring windows (its controller time over ours, our steps/s over its): both see the same
minutes of the machine.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_core import baseline  # noqa: E402

from playground.malloc_tuning import keep_freed_memory  # noqa: E402


def window(sim, n: int) -> tuple[float, float]:
    """``n`` episodes: (median steps/s, median of the episodes' median controller ms)."""
    sps, ctrl = [], []
    for _ in range(n):
        sim.reset()
        times = []
        t0 = time.perf_counter()
        while not sim.done:
            times.append(sim.step().controller_s)
        sps.append(len(times) / (time.perf_counter() - t0))
        ctrl.append(statistics.median(times) * 1e3)
    return statistics.median(sps), statistics.median(ctrl)


def summary(label: str, wins: list[tuple[float, float]], fast: float) -> str:
    def med(rows, i):
        return statistics.median(r[i] for r in rows) if rows else float("nan")

    quick = [w for w in wins if w[0] >= fast]
    slow = [w for w in wins if w[0] < fast]
    return (
        f"{label}: {len(wins)} windows, median {med(wins, 0):.0f} steps/s, controller {med(wins, 1):.4f} ms; "
        f"{len(quick)} at >= {fast:.0f} steps/s: {med(quick, 0):.0f} steps/s, controller {med(quick, 1):.4f} ms "
        f"(best {min((w[1] for w in quick), default=float('nan')):.4f}); the other {len(slow)}: "
        f"{med(slow, 0):.0f} steps/s, controller {med(slow, 1):.4f} ms; the best window "
        f"{max(w[0] for w in wins):.0f} steps/s"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=120.0)
    ap.add_argument("--window", type=int, default=9, help="episodes a window")
    ap.add_argument("--fast", type=float, default=11000.0, help="a window at this many steps/s or more is fast")
    ap.add_argument("--against", metavar="GIT_REF", help="also run this commit's core, window about window")
    a = ap.parse_args()
    keep_freed_memory()
    import playground
    from playground import kernels

    if not kernels.enabled():
        print("FPM_PLAYGROUND_KERNELS=numpy: this measures the compiled path", file=sys.stderr)
        return 2
    kernels.get()
    path = ROOT / "playground" / "scenes" / "paper_situation_c.yaml"
    with baseline(a.against) as base:
        pkgs = {"ours": playground}
        if base is not None:
            base.kernels.get()
            pkgs["theirs"] = base
        sims = {k: pkg.Simulator(pkg.load_scene(path)) for k, pkg in pkgs.items()}
        for sim in sims.values():
            sim.run()  # warm
        wins: dict[str, list[tuple[float, float]]] = {k: [] for k in sims}
        t_end = time.time() + a.seconds
        i = 0
        while time.time() < t_end:
            order = list(sims) if i % 2 == 0 else list(sims)[::-1]  # the baseline first every other time
            for k in order:
                wins[k].append(window(sims[k], a.window))
            w = wins["ours"][-1]
            line = f"{time.strftime('%H:%M:%S')}  ours {w[0]:6.0f} steps/s {w[1]:.4f} ms"
            if "theirs" in wins:
                b = wins["theirs"][-1]
                line += f"   {a.against} {b[0]:6.0f} steps/s {b[1]:.4f} ms"
            print(line, flush=True)
            i += 1
        print(summary("ours", wins["ours"], a.fast))
        if "theirs" in wins:
            print(summary(a.against, wins["theirs"], a.fast))
            pairs = list(zip(wins["ours"], wins["theirs"]))
            ctrl = [b[1] / o[1] for o, b in pairs]
            sps = [o[0] / b[0] for o, b in pairs]
            q = statistics.quantiles(ctrl, n=4) if len(ctrl) > 1 else [ctrl[0]] * 3
            print(
                f"pairs of windows: {len(pairs)}; controller {statistics.median(ctrl):.3f}x faster than {a.against} "
                f"(quartiles {q[0]:.3f}-{q[2]:.3f}), steps/s {statistics.median(sps):.3f}x"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
