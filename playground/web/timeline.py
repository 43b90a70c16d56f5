"""The timeline of an episode: any step shown again exactly, by running the core Simulator again.

The core is deterministic, so the page keeps no step records: :class:`Timeline` keeps the simulator's whole
state every :attr:`Timeline.EVERY` steps (and at every edit of the scene), as a deep copy of the Simulator
that shares its scene-only caches (world, sections, sensors, robot: they never change during a run; an edit
that changes them builds new ones). Everything else is copied: pose, time, step count, status, goal index,
the RNG and the controller with its memory and turn state, whatever attributes those have. To show step k,
:meth:`Timeline.replay` copies the last checkpoint at or before it and runs ``Simulator.step`` from there.

The compact per-step arrays (trail, yaw, clearance, status, the metrics' inputs) live in
:class:`~playground.web.snapshot.EpisodeHistory`. Nothing here imports viser.
"""

from __future__ import annotations

import copy
import pickle

from ..sim import Simulator, StepRecord

#: the Simulator's attributes that depend only on its scene: shared by the checkpoints, never copied
SHARED = ("scene", "world", "robot", "lrfs", "sections", "lrf_array")


def freeze(sim: Simulator) -> Simulator:
    """A copy of the simulator's whole state that later steps of ``sim`` do not change (scene caches shared)."""
    memo = {id(v): v for v in (getattr(sim, a, None) for a in SHARED) if v is not None}
    return copy.deepcopy(sim, memo)


class Timeline:
    """Checkpoints of one episode, keyed by the number of steps taken when each was frozen."""

    EVERY = 20  # 20 steps re-run at most per jump (~1.5 ms a step on paper situation C)

    def __init__(self, sim: Simulator):
        self.restart(sim)

    def restart(self, sim: Simulator) -> None:
        self.checkpoints: dict[int, Simulator] = {sim.steps: freeze(sim)}
        self._cursor: tuple[int, Simulator, StepRecord | None] | None = None  # the last replay, reused forward

    def stepped(self, sim: Simulator) -> None:
        """After each step of the live episode."""
        if sim.steps % self.EVERY == 0:
            self.checkpoints[sim.steps] = freeze(sim)

    def edited(self, sim: Simulator) -> None:
        """After an edit applied to the live episode (its state from now on differs from what was frozen)."""
        self.checkpoints[sim.steps] = freeze(sim)
        self._cursor = None

    def truncate(self, k: int) -> None:
        """Forget everything after k steps (the episode goes on from there)."""
        self.checkpoints = {s: c for s, c in self.checkpoints.items() if s <= k}
        self._cursor = None

    def replay(self, k: int) -> tuple[Simulator, StepRecord | None]:
        """The simulator after k steps and the record of the step that led there (None at k = 0 or where a
        checkpoint stands and nothing was run: the caller previews), by re-running the core from the last
        checkpoint at or before k. The simulator returned is the timeline's: copy it before stepping it."""
        cur = self._cursor
        if cur is not None and cur[0] == k:
            return cur[1], cur[2]
        start = max(s for s in self.checkpoints if s <= k)
        if cur is not None and start <= cur[0] < k:  # going forward: go on from the last replay
            sim, rec, at = cur[1], cur[2], cur[0]
        else:
            sim, rec, at = freeze(self.checkpoints[start]), None, start
            if at == k and k > 0:
                # a checkpoint stands at k: run the step before it for its record (it is the same state)
                prev = max((s for s in self.checkpoints if s < k), default=None)
                if prev is not None:
                    sim, at = freeze(self.checkpoints[prev]), prev
        ran = at < k
        while at < k and not sim.done:
            rec = sim.step()
            at += 1
        if ran and k in self.checkpoints:
            # the state after k steps is the checkpoint's (after an edit at k it runs on the edited scene;
            # the step just run, on the scene before the edit, only gave the record that led there)
            sim = freeze(self.checkpoints[k])
        self._cursor = (k, sim, rec)
        return sim, rec

    def nbytes(self) -> int:
        """What the checkpoints hold beyond the shared caches (pickled size: an estimate of their memory)."""
        total = 0
        for c in self.checkpoints.values():
            state = {k: v for k, v in vars(c).items() if k not in SHARED}
            total += len(pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL))
        return total
