"""The simulation session behind the page, without viser: one scene document, one Simulator, one lock, one
stepping thread.

:class:`Session` runs the episode of one scene file. The file is open as a
:class:`~playground.editing.SceneDocument`, the one source of the scene: a slider (:meth:`Session.set_param`,
by the table in :mod:`playground.web.params`), an obstacle folder (:meth:`Session.set_obstacle`) and the
scene editor all edit the document, which validates each edit, and every committed edit comes back as one
``Simulator.set_scene`` (the core decides what is a geometry change, with its caches rebuilt, and what is a
parameter change, applied at once). Every action takes the lock; one background thread steps the simulator
at real time (dt × speed), and a consumer (the viser app) gets an immutable :class:`Snapshot` at a bounded
rate through ``on_snapshot``.

The timeline (README.md, "The playground in the browser"): :meth:`Session.seek` shows any earlier step of the
episode, as the core Simulator gives it when run again from the history's checkpoint before it
(:mod:`playground.web.timeline`); Play goes on from the live end, :meth:`Session.run_from_here` restarts the
episode from the step on show. Compare models (:meth:`Session.set_compare`) runs the scene once per model
mode, side by side in time; the timeline scrubs them together.
"""

from __future__ import annotations

import math
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable
from pathlib import Path

from ..editing import SceneDocument
from ..resources import default_scene_path
from ..scene import load_scene
from ..sim import Simulator, StepRecord
from ..specs import MODEL_MODES, Scene, SceneError
from .params import PARAMS
from .snapshot import EpisodeHistory, Snapshot
from .timeline import freeze


class Run:
    """One more run of Compare models: the scene with another model mode, its simulator and history."""

    def __init__(self, model: str, scene: Scene):
        self.model = model
        self.sim = Simulator(model_scene(scene, model), explain=True)
        self.history = EpisodeHistory(self.sim)


def model_scene(scene: Scene, model: str) -> Scene:
    return scene if scene.controller.model == model else scene.with_params(controller={"model": model})


def open_document(path: str | Path | None) -> SceneDocument:
    """The scene file the session runs, open for editing (the playground edits files: no file, no session)."""
    if path is None or not Path(path).is_file():
        raise ValueError("the playground edits scene files: start it on a scene file")
    return SceneDocument.open(path)


class Session:
    """The simulation behind the web page; thread-safe; no viser in here."""

    PUSH_HZ = 15.0
    MAX_STEPS_PER_TICK = 200

    def __init__(self, scene_path: str | Path | None = None, scene: Scene | None = None):
        if scene is None and scene_path is None:
            scene_path = default_scene_path()
        self.scene_path = Path(scene_path) if scene_path is not None else scene.source
        self.lock = threading.RLock()
        self.document = self._open(self.scene_path)
        if scene is None:  # the document's scene: the file read, checked and its world built once, not twice
            scene = self.document.scene
        self.sim = Simulator(scene, explain=True)
        self.playing = False
        self.speed = 1.0
        self.version = 0
        self.scene_version = 0
        self.geometry_version = 0
        self.on_snapshot: Callable[[Snapshot], bool | None] | None = None
        self.last_error: str | None = None
        # statistics for the benchmark
        self.steps_taken = 0
        self.play_sim_s = 0.0  # simulated time while playing
        self.pushes = 0
        self.push_times: deque[float] = deque(maxlen=2000)
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._debt = 0.0
        self._last_tick: float | None = None
        self.history = EpisodeHistory(self.sim)
        self.view_step: int | None = None  # the timeline's step on show; None: the live end
        self.compare = False
        self.others: list[Run] = []  # Compare models: the runs of the other model modes
        self._refresh_preview()

    # ------------------------------------------------------------------ the document
    def _open(self, path: str | Path | None) -> SceneDocument:
        document = open_document(path)
        document.on_change.append(self._document_changed)
        return document

    def _document_changed(self, document: SceneDocument, what: str) -> None:
        """Every committed edit of the document reaches the running episode; an uploaded scene (``load``)
        also restarts it from its own start pose."""
        if what == "save":
            return
        self.apply_scene(document.scene)
        if what == "load":
            self.reset()

    # ------------------------------------------------------------------ state helpers (lock held)
    def _refresh_preview(self) -> None:
        self.history.preview(self.sim)
        self.version += 1

    def _take(self, rec: StepRecord) -> None:
        self.history.take(rec, self.sim)
        self.steps_taken += 1
        self.version += 1

    @property
    def done(self) -> bool:
        """Every run has ended."""
        return self.sim.done and all(r.sim.done for r in self.others)

    def _step_all(self) -> StepRecord | None:
        rec = None
        if not self.sim.done:
            rec = self.sim.step()
            self._take(rec)
        for r in self.others:
            if not r.sim.done:
                r.history.take(r.sim.step(), r.sim)
                self.version += 1
        return rec

    @property
    def steps(self) -> int:
        """The timeline's length: the steps taken (Compare models: by the longest run)."""
        return max([self.history.steps] + [r.history.steps for r in self.others])

    def _apply(self, scene: Scene) -> None:
        old = self.sim.scene
        geometry = (
            scene.obstacles != old.obstacles
            or scene.robot.arms != old.robot.arms
            or scene.robot.baggage != old.robot.baggage
            or scene.controller.model != old.controller.model
        )
        self.sim.set_scene(scene)
        if geometry:
            self.geometry_version += 1
        self.history.edited(self.sim)
        if self.compare:
            if scene.controller.model != old.controller.model:
                self._start_compare()  # other models to compare with: start them all again
            else:
                for r in self.others:
                    r.sim.set_scene(model_scene(scene, r.model))
                    r.history.edited(r.sim)
        if not self.playing:
            self._refresh_preview()
        self.version += 1

    # ------------------------------------------------------------------ the GUI's actions
    def play(self) -> None:
        """Play on from the live end (the timeline follows it again)."""
        with self.lock:
            self.view_step = None
            if self.done:
                self.version += 1
                return
            self.playing = True
            self._debt = 0.0
            self._last_tick = None  # the next tick starts the clock
            self.version += 1

    def pause(self) -> None:
        with self.lock:
            self.playing = False
            self.version += 1

    def toggle(self) -> None:
        with self.lock:
            self.pause() if self.playing else self.play()

    def step_once(self) -> StepRecord | None:
        """One simulation step (pauses first); None when the episode has ended."""
        with self.lock:
            self.playing = False
            self.view_step = None
            if self.done:
                self.version += 1
                return None
            return self._step_all()

    # ------------------------------------------------------------------ the timeline
    def seek(self, k: int) -> None:
        """Show the episode after k steps (0 … :attr:`steps`; the end: live again); pauses."""
        with self.lock:
            self.playing = False
            k = int(k)
            n = self.steps
            if not 0 <= k <= n:
                raise ValueError(f"no step {k}: the episode has {n} steps so far")
            self.view_step = None if k == n else k
            self.version += 1

    @property
    def shown_step(self) -> int:
        return self.steps if self.view_step is None else self.view_step

    def step_back(self) -> None:
        with self.lock:
            self.seek(max(0, self.shown_step - 1))

    def step_forward(self) -> None:
        """One step on along the timeline; at its live end, one new simulation step."""
        with self.lock:
            if self.view_step is None:
                self.step_once()
            else:
                self.seek(self.view_step + 1)

    def run_from_here(self) -> None:
        """Restart the episode from the step on show: its state (run again by the core), the steps after
        it forgotten, the parameters as they are now."""
        with self.lock:
            if self.view_step is None:
                return
            k = self.view_step
            self.playing = False
            for owner in [self] + self.others:
                kk = min(k, owner.history.steps)
                cp = owner.history.timeline.checkpoints.get(kk)
                sim = freeze(cp) if cp is not None else freeze(owner.history.state_at(kk)[0])
                scene = self.sim.scene if owner is self else model_scene(self.sim.scene, owner.model)
                if sim.scene is not scene:
                    sim.set_scene(scene)
                owner.history.truncate(kk)
                owner.sim = sim
                owner.history.edited(sim)
            self.view_step = None
            self.geometry_version += 1  # the world may be another object now
            self._refresh_preview()

    # ------------------------------------------------------------------ compare models
    def set_compare(self, on: bool) -> None:
        """Compare models on: every model mode runs the scene from its start, side by side; off: this run
        alone (restarted)."""
        with self.lock:
            self.compare = bool(on)
            self._start_compare()

    def _start_compare(self) -> None:
        self.playing = False
        self.view_step = None
        scene = self.sim.scene
        self.others = [Run(m, scene) for m in MODEL_MODES if m != scene.controller.model] if self.compare else []
        self.sim.reset()
        self.history.restart(self.sim)
        self.geometry_version += 1
        self._refresh_preview()

    @property
    def runs(self) -> list:
        """(model, simulator, history) of every run, this one first."""
        return [(self.sim.scene.controller.model, self.sim, self.history)] + [
            (r.model, r.sim, r.history) for r in self.others
        ]

    def reset(self) -> None:
        """Restart the episode at the start pose (parameters as they are now)."""
        with self.lock:
            self.playing = False
            self.view_step = None
            self.sim.reset()
            self.history.restart(self.sim)
            for r in self.others:
                r.sim.reset()
                r.history.restart(r.sim)
            self._refresh_preview()

    def set_speed(self, speed: float) -> None:
        if not (0 < float(speed) <= 64):
            raise ValueError(f"speed must be in (0, 64], got {speed!r}")
        with self.lock:
            self.speed = float(speed)
            self.version += 1

    def set_param(self, name: str, value) -> None:
        """One GUI parameter (:data:`playground.web.params.PARAMS`), in the file's units: an edit of the
        document (validated, undoable, saved with the scene) that applies at once to the running episode."""
        param = PARAMS.get(name)
        if param is None:
            raise SceneError(self.sim.scene.source, name, f"unknown parameter (known: {', '.join(PARAMS)})")
        self.document.set_field(param.path, value)

    def set_obstacle(
        self,
        name: str,
        *,
        height: float | None = None,
        size_x: float | None = None,
        size_y: float | None = None,
        radius: float | None = None,
        scale: float | None = None,
    ) -> None:
        """One obstacle's height (a box's, a cylinder's, a polygon's), a box's size, a cylinder's radius or a
        mesh's scale, the rest of it kept: an edit of the document like :meth:`set_param`."""
        o = next((o for o in self.sim.scene.obstacles if o.name == name), None)
        if o is None:
            raise SceneError(self.sim.scene.source, f"obstacles.{name}", "no obstacle of that name")

        def pick(new, old) -> float:
            return round(float(new if new is not None else old), 4)

        if o.box is not None:
            sx, sy, sz = o.box
            self.document.set_obstacle(name, box=[pick(size_x, sx), pick(size_y, sy), pick(height, sz)])
        elif o.cylinder is not None:
            r, h = o.cylinder
            self.document.set_obstacle(name, cylinder=[pick(radius, r), pick(height, h)])
        elif o.polygon is not None:
            self.document.set_obstacle(name, height=pick(height, o.height_m))
        else:
            self.document.set_obstacle(name, scale=pick(scale, o.scale))

    def apply_scene(self, scene: Scene) -> None:
        """Apply an edited scene at once to the running episode; the robot keeps its pose
        (``Simulator.set_scene``); ``reset()`` restarts."""
        with self.lock:
            self._apply(scene)

    def load_scene(self, path: str | Path) -> Scene:
        """Open another scene file and start its episode (paused)."""
        scene = load_scene(path)
        with self.lock:
            self.playing = False
            document = self._open(path)
            self.document.on_change.remove(self._document_changed)  # the old file's edits no longer apply
            self.document = document
            self.scene_path = Path(path)
            self.sim = Simulator(scene, explain=True)
            self.scene_version += 1
            self.geometry_version += 1
            self.history.restart(self.sim)
            self.view_step = None
            if self.compare:
                self._start_compare()
            self._refresh_preview()
            return scene

    # ------------------------------------------------------------------ views
    def snapshot(self) -> Snapshot:
        with self.lock:
            n, k = self.steps, self.shown_step
            runs = ()
            if self.compare:
                runs = tuple(h.run_view(m, sim.scene, k) for m, sim, h in self.runs)
            return self.history.snapshot(
                self.sim,
                version=self.version,
                scene_version=self.scene_version,
                geometry_version=self.geometry_version,
                playing=self.playing,
                speed=self.speed,
                at=self.view_step,
                steps=n,
                runs=runs,
            )

    # ------------------------------------------------------------------ the stepping thread
    def tick(self, now: float | None = None) -> int:
        """Advance the simulation by the wall time since the last tick × speed; the number of steps."""
        now = time.perf_counter() if now is None else now
        n = 0
        with self.lock:
            last = now if self._last_tick is None else self._last_tick
            self._last_tick = now
            if not self.playing:
                return 0
            dt = self.sim.scene.sim.dt
            self._debt += (now - last) * self.speed
            while self._debt >= dt - 1e-12 and not self.done and n < self.MAX_STEPS_PER_TICK:
                self._step_all()
                self._debt -= dt
                self.play_sim_s += dt
                n += 1
            if n == self.MAX_STEPS_PER_TICK:  # too slow for this speed: drop the backlog, do not spiral
                self._debt = min(self._debt, dt)
            if self.done:
                self.playing = False
                self.version += 1
        return n

    def start(self) -> None:
        if self._thread is not None and self._thread.is_alive():
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="playground-stepper", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        self._thread = None

    def until_next_step(self, min_interval: float = 0.0) -> float | None:
        """Wall seconds until the step that ends the next ``min_interval`` of wall time is due: the next step,
        or, when steps come faster than that, the k-th next one (None when not playing)."""
        with self.lock:
            if not self.playing or self.done:
                return None
            interval = self.sim.scene.sim.dt / self.speed  # wall seconds between steps
            k = max(1, math.ceil(min_interval / interval - 1e-9))
            last = self._last_tick
            since = 0.0 if last is None else time.perf_counter() - last
            return max(0.0, (k * self.sim.scene.sim.dt - self._debt) / self.speed - since)

    def _run(self) -> None:
        # A tick at least every 1/PUSH_HZ s (GUI edits while paused), and one just when each simulation step
        # is due: at x1 the page then gets one update per step, evenly spaced (ticks at a fixed rate that
        # step at another would send them unevenly, two in quick succession and then a gap).
        period = 1.0 / self.PUSH_HZ
        pushed = -1
        next_t = time.perf_counter()
        while not self._stop.is_set():
            self.tick()
            snap = None
            with self.lock:
                if self.version != pushed:
                    snap = self.snapshot()
            if snap is not None and self.on_snapshot is not None:
                try:
                    done = self.on_snapshot(snap)  # False: the consumer wants this version again next tick
                    self.pushes += 1
                    self.push_times.append(time.perf_counter())
                except Exception as e:  # noqa: BLE001 - the UI must never kill the simulation
                    self.last_error = f"{type(e).__name__}: {e}"
                    traceback.print_exc()
                    done = True
                if done is not False:
                    pushed = snap.version
            next_t += period
            now = time.perf_counter()
            delay = next_t - now
            if delay < 0:
                next_t = now
                delay = 0.0
            step_in = self.until_next_step(period)
            if step_in is not None and step_in + 5e-4 < delay:
                delay = step_in + 5e-4
                next_t = now + delay
            self._stop.wait(delay)
