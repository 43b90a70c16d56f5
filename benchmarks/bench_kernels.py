"""Each compiled kernel alone, on the inputs a real episode gives it: median time per call and per step.

    python benchmarks/bench_kernels.py [--scene paper_situation_c] [--repeats 40] [--against GIT_REF]

One episode of the scene is run with every call that Python makes into playground/_kernels_nb.py recorded
(its arguments copied); then, in each of ``--repeats`` rounds, the episode runs once more unrecorded and each
kernel is called again on all of its recorded inputs. Printed: the median time per call (numba's handling of
the call included), the calls per step and the time per step, and the whole step's median for scale. The
replayed inputs come one after another, not fresh from the step before as in an episode, so a kernel alone can
take a little longer than inside the step: the sum is no exact share of the step (py-spy gives that). Each
round also runs the episode with every kernel call answered from the recording, which times the Python between
the calls alone (the step less the kernels and numba's handling of the calls), and once more per kernel with that
kernel called 1 + EXTRA_CALLS times where the step calls it once: the difference over EXTRA_CALLS ("in step",
us/step) is what the kernel costs inside a real step, its inputs fresh from the step before, though still a
floor, since the extra calls find them in the cache the first one warmed (the replayed inputs, one after another,
are colder: "us/step" overstates a kernel as much as "in step" understates it); under callgrind
(``valgrind --tool=callgrind``, kernels built with ``NUMBA_CPU_NAME=generic``) that replay counts the Python's
instructions exactly, the measure for a change of a few per cent there.

``--against GIT_REF`` also loads that commit's kernels (from a temporary git worktree, compiled into the same
cache on the first run) and calls them on the same inputs, alternating with these (which goes first changes
from round to round), so both see
the same load on the machine: it prints the median ratio (theirs / ours) with its quartiles, and whether the two
return the same values on every input. A kernel whose signature differs there is reported, not compared. This
is the measure for a change inside a kernel: whole episodes on this machine drift by up to ±30 % within minutes
(README.md "Speed"), far more than most such changes.
"""

from __future__ import annotations

import argparse
import copy
import importlib
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_core import baseline  # noqa: E402

from playground import kernels  # noqa: E402
from playground.malloc_tuning import keep_freed_memory  # noqa: E402
from playground.scene import load_scene  # noqa: E402
from playground.sim import Simulator  # noqa: E402


def record_calls(mod, sim: Simulator, results: dict | None = None) -> tuple[int, dict[str, list[tuple]]]:
    """Run the episode with every kernel that Python calls on ``mod`` recorded; returns (steps, calls by name),
    and puts what each call returned into ``results`` (by name, in order) if given, with what it wrote into its
    output arguments (``mod.OUTPUTS``). Calls between kernels inside compiled code are not seen (they are part of
    their caller's time)."""
    calls: dict[str, list[tuple]] = defaultdict(list)
    names = [d.__name__ for d in mod.SIGNATURES]
    originals = {n: getattr(mod, n) for n in names}
    # one memo for every copy: an array passed again (a constant of the scene, the PMF's workspace) is copied
    # once and shared by the recorded calls, as it is shared by the steps (the memo keeps the originals alive,
    # so no later array can take an earlier one's id)
    memo: dict = {}

    outputs = {d.__name__: pos for d, pos in getattr(mod, "OUTPUTS", {}).items()}

    def recorder(name, f):
        def call(*args):
            recorded = copy.deepcopy(args, memo)
            calls[name].append(recorded)
            out = f(*args)
            for i in outputs.get(name, ()):  # what it wrote: a later call may take that very array as an input
                recorded[i][...] = args[i]
            if results is not None:
                written = tuple(args[i].copy() for i in outputs.get(name, ()))
                results.setdefault(name, []).append((out, written))
            return out

        return call

    for n, f in originals.items():
        setattr(mod, n, recorder(n, f))
    try:
        steps = run_episode(sim)
    finally:
        for n, f in originals.items():
            setattr(mod, n, f)
    return steps, calls


def run_replayed(mod, sim: Simulator, results: dict[str, list]) -> float:
    """The episode's wall time with every kernel call answered from ``results`` (in the recorded order): the
    Python between the calls alone, without the kernels and without numba's handling of the calls (but with
    the copies of what a kernel wrote into its output arguments: :func:`replay_copies` times them)."""
    originals = {n: getattr(mod, n) for n in results}
    at = dict.fromkeys(results, 0)
    outputs = {d.__name__: pos for d, pos in getattr(mod, "OUTPUTS", {}).items()}

    def player(name):
        answers = results[name]
        pos = outputs.get(name, ())

        def call(*args):
            i = at[name]
            at[name] = i + 1
            out, written = answers[i]
            for j, w in zip(pos, written):
                args[j][...] = w
            return out

        return call

    for n in results:
        setattr(mod, n, player(n))
    try:
        t0 = time.perf_counter()
        run_episode(sim)
        return time.perf_counter() - t0
    finally:
        for n, f in originals.items():
            setattr(mod, n, f)


def replay_copies(results: dict[str, list]) -> float:
    """How long :func:`run_replayed`'s copies into the output arguments take (to take off its time)."""
    t0 = time.perf_counter()
    for answers in results.values():
        for _, written in answers:
            for w in written:
                np.empty_like(w)[...] = w
    return time.perf_counter() - t0


def same(a, b) -> bool:
    """Whether two kernel results are equal, value for value (nan equal to nan)."""
    if isinstance(a, tuple):
        return isinstance(b, tuple) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    return a == b or (a != a and b != b)


def run_episode(sim: Simulator) -> int:
    sim.reset()
    steps = 0
    while not sim.done:
        sim.step()
        steps += 1
    return steps


EXTRA_CALLS = 4  # the in-step measure's extra calls of a kernel per call the step makes


def run_doubled(mod, sim: Simulator, name: str) -> float:
    """One episode with the kernel ``name`` called 1 + EXTRA_CALLS times wherever the step calls it once (the last
    call's answer is used; the kernels are pure functions of their inputs, but for the outputs they overwrite):
    wall seconds."""
    f = getattr(mod, name)

    def twice(*args):
        for _ in range(EXTRA_CALLS):
            f(*args)
        return f(*args)

    setattr(mod, name, twice)
    try:
        t0 = time.perf_counter()
        run_episode(sim)
        return time.perf_counter() - t0
    finally:
        setattr(mod, name, f)


def timed(f, inputs) -> float:
    t0 = time.perf_counter()
    for args in inputs:
        f(*args)
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="paper_situation_c", help="a bundled scene's name, or a scene file")
    ap.add_argument("--repeats", type=int, default=40)
    ap.add_argument("--against", metavar="GIT_REF", help="also time this commit's kernels on the same inputs")
    a = ap.parse_args()
    keep_freed_memory()
    if not kernels.enabled():
        print("FPM_PLAYGROUND_KERNELS=numpy: there are no compiled kernels to time", file=sys.stderr)
        return 2
    ours = kernels.get()
    path = Path(a.scene)
    if not path.exists():
        path = next((ROOT / "playground" / "scenes").rglob(f"{a.scene}.yaml"))
    sim = Simulator(load_scene(path))
    results: dict[str, list] = {}
    steps, calls = record_calls(ours, sim, results)
    names = sorted(calls, key=lambda n: -len(calls[n]))
    with baseline(a.against) as base:
        theirs = None
        if base is not None:
            theirs = importlib.import_module(base.__name__ + "._kernels_nb")
            print(f"loading (or compiling) the kernels of {a.against} ...", flush=True)
            theirs.warm_up()
        compared = {}  # name -> the baseline's kernel, where it takes the same arguments
        for name in names if theirs else ():
            g = getattr(theirs, name, None)
            try:
                if g is not None:
                    g(*calls[name][0])
                    compared[name] = g
            except TypeError:
                pass
        # each round: one whole episode unrecorded, then every kernel on its inputs (and the baseline's)
        mine, base_t, walls, glue, extra = defaultdict(list), defaultdict(list), [], [], defaultdict(list)
        for rnd in range(a.repeats):
            t0 = time.perf_counter()
            run_episode(sim)
            wall = time.perf_counter() - t0
            walls.append(wall / steps * 1e6)
            for name in names:  # what a second call costs inside the step, against the plain episode just run
                extra[name].append((run_doubled(ours, sim, name) - wall) / steps / EXTRA_CALLS * 1e6)
            glue.append((run_replayed(ours, sim, results) - replay_copies(results)) / steps * 1e6)
            for name in names:  # the baseline first in every other round
                order = [("ours", getattr(ours, name)), ("theirs", compared.get(name))]
                for who, f in order if rnd % 2 == 0 else order[::-1]:
                    if f is not None:
                        (mine if who == "ours" else base_t)[name].append(timed(f, calls[name]))
        print(f"scene {path.stem}: {steps} steps; medians over {a.repeats} rounds")
        head = f"{'kernel':<18} {'calls/step':>10} {'us/call':>9} {'us/step':>9} {'in step':>8}"
        if theirs:
            head += f"   vs {a.against}: {'us/call':>8} {'x faster (quartiles)':>24}  same results"
        print(head)
        total = 0.0
        for name in names:
            inputs = calls[name]
            per_call = statistics.median(mine[name]) / len(inputs) * 1e6
            per_step = per_call * len(inputs) / steps
            total += per_step
            line = (
                f"{name:<18} {len(inputs) / steps:>10.1f} {per_call:>9.2f} {per_step:>9.2f} "
                f"{statistics.median(extra[name]):>8.2f}"
            )
            if theirs and name not in compared:
                line += f"   {'':>4}{'(not there, or another signature)':>34}"
            elif theirs:
                ratios = [b / m for b, m in zip(base_t[name], mine[name])]
                q = statistics.quantiles(ratios, n=4)
                f, g = getattr(ours, name), compared[name]
                pos = {d.__name__: p for d, p in getattr(ours, "OUTPUTS", {}).items()}.get(name, ())

                def run(k, args, pos=pos):  # what the kernel hands back, and what it writes into its outputs
                    return k(*args), tuple(args[i].copy() for i in pos)

                equal = all(same(run(f, args), run(g, args)) for args in inputs)
                line += (
                    f"   {'':>4}{statistics.median(base_t[name]) / len(inputs) * 1e6:>8.2f} "
                    f"{statistics.median(ratios):>8.3f} ({q[0]:.3f}-{q[2]:.3f})  {'yes' if equal else 'NO'}"
                )
            print(line, flush=True)
        print(f"{'all kernels':<18} {'':>10} {'':>9} {total:>9.1f} {sum(map(statistics.median, extra.values())):>8.1f}")
        print(f"a whole step, for scale (the median of the rounds' episodes): {statistics.median(walls):.1f} us")
        print(
            f"the step with every kernel call answered from the recording (the Python between the calls alone): "
            f"{statistics.median(glue):.1f} us"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
