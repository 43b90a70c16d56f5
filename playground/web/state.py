"""The playground's model, without viser: one Simulator, one lock, one stepping thread.

:class:`Playground` owns the simulation. Every GUI callback calls one of its plain methods (``play``,
``pause``, ``step_once``, ``reset``, ``set_speed``, ``set_param``, ``set_obstacle``, ``load_scene``), every
method takes the lock, and one background thread steps the simulator at real time (dt × speed). A
consumer (the viser UI) gets immutable :class:`Snapshot`s at a bounded rate through ``on_snapshot``.
Parameters are applied with ``Simulator.set_scene(dataclasses.replace(...))``, so the core decides what
is a geometry change (caches rebuilt) and what is a parameter change (applied at once).
"""

from __future__ import annotations

import copy
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..controller import ControlRecord
from ..resources import default_scene_path
from ..scene import MODEL_MODES, Scene, SceneError, load_scene
from ..sensors import Scan
from ..sim import Simulator, StepRecord

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)

#: GUI parameter name → (where, field, to internal units). ``where``: controller | limits | arms | baggage
PARAMS: dict[str, tuple[str, str, Callable[[float], float]]] = {
    "d_s": ("controller", "d_s", float),
    "d_r": ("controller", "d_r", float),
    "zeta_deg": ("controller", "zeta_rad", math.radians),
    "eta": ("controller", "eta", float),
    "epsilon": ("controller", "epsilon", float),
    "influence": ("controller", "influence", float),
    "v_max": ("limits", "v_max", float),
    "omega_max": ("limits", "omega_max", float),
    "arm_angle_deg": ("arms", "angle_rad", math.radians),
    "baggage_length": ("baggage", "length_m", float),
}


def get_param(scene: Scene, name: str) -> float | str | None:
    """A GUI parameter's value in GUI units (degrees for angles)."""
    if name == "model":
        return scene.controller.model
    where, fld, conv = PARAMS[name]
    obj = {"controller": scene.controller, "limits": scene.robot.limits, "arms": scene.robot.arms,
           "baggage": scene.robot.baggage}[where]
    if obj is None:
        return None
    v = getattr(obj, fld)
    if v is None and name == "baggage_length":  # the baggage follows the hands: show their distance
        from ..robot import hand_positions

        hands = hand_positions(scene.robot)
        return float(hands[0, 1] - hands[1, 1])
    if v is None:
        return None
    return math.degrees(v) if conv is math.radians else float(v)


def scene_with_param(scene: Scene, name: str, value) -> Scene:
    """A copy of the frozen scene with one GUI parameter replaced (SceneError if it does not apply)."""
    if name == "model":
        if value not in MODEL_MODES:
            raise SceneError(scene.source, "controller.model", f"expected one of {', '.join(MODEL_MODES)}, "
                             f"got {value!r}")
        return scene.with_params(controller={"model": value})
    if name not in PARAMS:
        raise SceneError(scene.source, name, f"unknown parameter (known: model, {', '.join(PARAMS)})")
    where, fld, conv = PARAMS[name]
    v = conv(float(value))
    if not math.isfinite(v):
        raise SceneError(scene.source, name, f"expected a finite number, got {value!r}")
    if where == "controller":
        c = replace(scene.controller, **{fld: v})
        if c.influence <= c.d_s:
            raise SceneError(scene.source, f"controller.{'influence' if name == 'influence' else 'd_s'}",
                             f"expected influence > d_s, got influence {c.influence:g} and d_s {c.d_s:g}")
        return replace(scene, controller=c)
    rb = scene.robot
    if where == "limits":
        return replace(scene, robot=replace(rb, limits=replace(rb.limits, **{fld: v})))
    if where == "arms":
        if rb.arms is None:
            raise SceneError(scene.source, "robot.arms", "this robot has no arms")
        return replace(scene, robot=replace(rb, arms=replace(rb.arms, **{fld: v})))
    if rb.baggage is None:
        raise SceneError(scene.source, "robot.baggage", "this robot carries no baggage")
    return replace(scene, robot=replace(rb, baggage=replace(rb.baggage, **{fld: v})))


def scene_with_obstacle(scene: Scene, name: str, *, height: float | None = None, size_x: float | None = None,
                        size_y: float | None = None, scale: float | None = None) -> Scene:
    """A copy of the scene with one obstacle's box height/size (or a mesh's scale) changed."""
    obs = list(scene.obstacles)
    idx = next((i for i, o in enumerate(obs) if o.name == name), None)
    if idx is None:
        raise SceneError(scene.source, f"obstacles.{name}", "no obstacle of that name")
    o = obs[idx]
    if o.box is not None:
        sx, sy, sz = o.box
        box = (size_x if size_x is not None else sx, size_y if size_y is not None else sy,
               height if height is not None else sz)
        if min(box) <= 0:
            raise SceneError(scene.source, f"obstacles.{name}.box", f"expected positive sizes, got {box}")
        o = replace(o, box=tuple(float(v) for v in box))
    elif scale is not None:
        if scale <= 0:
            raise SceneError(scene.source, f"obstacles.{name}.scale", f"expected a positive number, got {scale}")
        o = replace(o, scale=float(scale))
    obs[idx] = o
    return replace(scene, obstacles=tuple(obs))


def preview_control(sim: Simulator) -> tuple[tuple[Scan, ...], ControlRecord]:
    """What the controller would do at the present pose, without advancing the episode: the core's own
    ``Simulator.step`` run on a throw-away copy (its own controller memory and RNG), so nothing here
    re-implements a stage of the controller and the real episode is untouched."""
    pv = copy.copy(sim)
    pv.controller = copy.deepcopy(sim.controller)
    pv.rng = copy.deepcopy(sim.rng)
    pv.status = "running"
    rec = pv.step()
    return rec.scans, rec.control


@dataclass(frozen=True)
class Snapshot:
    """One consistent view of the playground, taken under the lock and handed to the UI."""

    version: int
    scene_version: int  # bumps when another scene is loaded
    geometry_version: int  # bumps when obstacles or the robot change (3-D scene rebuilt)
    scene: Scene
    sim: Simulator  # read only by the UI for static geometry (world, robot, circles) on a geometry change
    pose: tuple[float, float, float]  # the robot now
    sensed_pose: tuple[float, float, float]  # where the scans and the control record were taken
    scans: tuple[Scan, ...]
    control: ControlRecord
    record: StepRecord | None  # None: a preview (no step since reset or the last edit)
    t_s: float
    status: str
    clearance_m: float
    min_clearance_m: float
    nearest_part: str | None
    nearest_obstacle: str | None
    playing: bool
    speed: float
    trail: np.ndarray  # (N, 2)
    yaw_t: tuple[float, ...]
    yaw: tuple[float, ...]
    bearing: tuple[float, ...]


class Playground:
    """The simulation behind the web page; thread-safe; no viser in here."""

    PUSH_HZ = 15.0
    MAX_STEPS_PER_TICK = 200

    def __init__(self, scene_path: str | Path | None = None, scene: Scene | None = None):
        if scene is None:
            if scene_path is None:
                scene_path = default_scene_path()
            scene = load_scene(scene_path)
        self.scene_path = Path(scene_path) if scene_path is not None else scene.source
        self.lock = threading.RLock()
        self.sim = Simulator(scene)
        self.playing = False
        self.speed = 1.0
        self.version = 0
        self.scene_version = 0
        self.geometry_version = 0
        self.on_snapshot: Callable[[Snapshot], None] | None = None
        self.last_error: str | None = None
        # statistics for the benchmark
        self.steps_taken = 0
        self.play_sim_s = 0.0  # simulated time while playing
        self.pushes = 0
        self.push_times: deque[float] = deque(maxlen=2000)
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._debt = 0.0
        self._clear_history()
        self._refresh_preview()

    # ------------------------------------------------------------------ state helpers (lock held)
    def _clear_history(self) -> None:
        sim = self.sim
        self._record: StepRecord | None = None
        self._trail: list[tuple[float, float]] = [sim.pose[:2]]
        self._yaw_t: list[float] = []
        self._yaw: list[float] = []
        self._bearing: list[float] = []
        self._min_clearance = sim.clearance_m

    def _refresh_preview(self) -> None:
        self._scans, self._control = preview_control(self.sim)
        self._sensed_pose = self.sim.pose
        self._record = None
        self.version += 1

    def _take(self, rec: StepRecord) -> None:
        self._record = rec
        self._scans, self._control, self._sensed_pose = rec.scans, rec.control, rec.pose
        self._trail.append(rec.next_pose[:2])
        self._yaw_t.append(rec.t_s)
        self._yaw.append(rec.pose[2])
        self._bearing.append(math.atan2(math.sin(rec.goal_bearing_rad), math.cos(rec.goal_bearing_rad)))
        self._min_clearance = min(self._min_clearance, rec.clearance_m)
        self.steps_taken += 1
        self.version += 1

    def _apply(self, scene: Scene) -> None:
        old = self.sim.scene
        geometry = (scene.obstacles != old.obstacles or scene.robot.arms != old.robot.arms
                    or scene.robot.baggage != old.robot.baggage or scene.controller.model != old.controller.model)
        self.sim.set_scene(scene)
        if geometry:
            self.geometry_version += 1
        self._min_clearance = min(self._min_clearance, self.sim.clearance_m)
        if not self.playing:
            self._refresh_preview()
        self.version += 1

    # ------------------------------------------------------------------ the GUI's actions
    def play(self) -> None:
        with self.lock:
            if self.sim.done:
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
            if self.sim.done:
                self.version += 1
                return None
            rec = self.sim.step()
            self._take(rec)
            return rec

    def reset(self) -> None:
        """Restart the episode at the start pose (parameters as they are now)."""
        with self.lock:
            self.playing = False
            self.sim.reset()
            self._clear_history()
            self._refresh_preview()

    def set_speed(self, speed: float) -> None:
        if not (0 < float(speed) <= 64):
            raise ValueError(f"speed must be in (0, 64], got {speed!r}")
        with self.lock:
            self.speed = float(speed)
            self.version += 1

    def set_param(self, name: str, value) -> None:
        """Apply one parameter at once to the running simulation (see :data:`PARAMS` and ``model``)."""
        with self.lock:
            self._apply(scene_with_param(self.sim.scene, name, value))

    def get_param(self, name: str):
        with self.lock:
            return get_param(self.sim.scene, name)

    def set_obstacle(self, name: str, **changes) -> None:
        with self.lock:
            self._apply(scene_with_obstacle(self.sim.scene, name, **changes))

    def apply_scene(self, scene: Scene) -> None:
        """Apply an edited scene (e.g. from the scene editor) at once to the running episode; the robot
        keeps its pose (``Simulator.set_scene``); ``reset()`` restarts."""
        with self.lock:
            self._apply(scene)

    def load_scene(self, path: str | Path) -> Scene:
        """Load another scene file and start its episode (paused)."""
        scene = load_scene(path)
        with self.lock:
            self.playing = False
            self.scene_path = Path(path)
            self.sim = Simulator(scene)
            self.scene_version += 1
            self.geometry_version += 1
            self._clear_history()
            self._refresh_preview()
            return scene

    # ------------------------------------------------------------------ views
    def snapshot(self) -> Snapshot:
        with self.lock:
            sim = self.sim
            return Snapshot(
                version=self.version, scene_version=self.scene_version, geometry_version=self.geometry_version,
                scene=sim.scene, sim=sim, pose=sim.pose, sensed_pose=self._sensed_pose, scans=self._scans,
                control=self._control, record=self._record, t_s=sim.t_s, status=sim.status,
                clearance_m=sim.clearance_m, min_clearance_m=self._min_clearance,
                nearest_part=sim.nearest_part, nearest_obstacle=sim.nearest_obstacle, playing=self.playing,
                speed=self.speed, trail=np.array(self._trail, dtype=float).reshape(-1, 2),
                yaw_t=tuple(self._yaw_t), yaw=tuple(self._yaw), bearing=tuple(self._bearing))

    # ------------------------------------------------------------------ the stepping thread
    def tick(self, now: float | None = None) -> int:
        """Advance the simulation by the wall time since the last tick × speed; the number of steps."""
        now = time.perf_counter() if now is None else now
        n = 0
        with self.lock:
            last = getattr(self, "_last_tick", None)
            last = now if last is None else last
            self._last_tick = now
            if not self.playing:
                return 0
            dt = self.sim.scene.sim.dt
            self._debt += (now - last) * self.speed
            while self._debt >= dt - 1e-12 and not self.sim.done and n < self.MAX_STEPS_PER_TICK:
                self._take(self.sim.step())
                self._debt -= dt
                self.play_sim_s += dt
                n += 1
            if n == self.MAX_STEPS_PER_TICK:  # too slow for this speed: drop the backlog, do not spiral
                self._debt = min(self._debt, dt)
            if self.sim.done:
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
            if not self.playing or self.sim.done:
                return None
            interval = self.sim.scene.sim.dt / self.speed  # wall seconds between steps
            k = max(1, math.ceil(min_interval / interval - 1e-9))
            last = getattr(self, "_last_tick", None)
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
                    import traceback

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
