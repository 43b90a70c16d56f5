"""``playground serve``: the viser web playground.

One :class:`App` per server: one Simulator, one lock, one thread that steps it at real time and pushes the
3-D scene and the panels at a bounded rate to every connected tab (all tabs share the server-wide scene
and GUI, so they see one consistent state; a closed tab owns nothing that could keep running).
"""

from __future__ import annotations

import socket
import threading
import time
from pathlib import Path

import viser

from ..editing import SceneDocument
from ..scene import Scene
from .controls import Controls
from .editor import Editor
from .scene3d import Scene3D
from .state import Playground, Snapshot

#: GUI parameters (state.PARAMS) as scene-file paths: a slider edits the document like any other edit, so
#: what is saved is what the page shows
PARAM_PATHS = {
    "model": "controller.model", "d_s": "controller.d_s", "d_r": "controller.d_r",
    "zeta_deg": "controller.zeta_deg", "eta": "controller.eta", "epsilon": "controller.epsilon",
    "influence": "controller.influence", "v_max": "robot.limits.v_max", "omega_max": "robot.limits.omega_max",
    "arm_angle_deg": "robot.arms.angle_deg", "baggage_length": "robot.baggage.length",
}


class App(Playground):
    """The playground behind a viser server. The GUI's callbacks call the plain methods inherited from
    :class:`Playground` (``play``, ``pause``, ``step_once``, ``reset``, ``set_speed``, ``set_param``,
    ``set_obstacle``, ``load_scene``)."""

    def __init__(self, scene_path: str | Path | None = None, scene: Scene | None = None, *,
                 host: str = "127.0.0.1", port: int = 8080, server: viser.ViserServer | None = None,
                 verbose: bool = False, start: bool = True):
        super().__init__(scene_path, scene)
        self.server = server or viser.ViserServer(host=host, port=port, label="FPM Playground", verbose=verbose)
        self.server.gui.configure_theme(control_width="large", dark_mode=False, show_logo=False)
        # the controls docked on the right (the PMF panels are docked on the left): a floating panel would lie
        # over the 3-D view, which would still be rendered under it, and with software WebGL every pixel of
        # the view costs (scene3d)
        self.server.gui.main_panel.dock_right()
        # no shadow maps and no environment map: each costs a full extra pass per frame in the browser, which
        # matters with software WebGL (headless Chromium); the default lights still shade the solids
        self.server.scene.configure_default_lights(enabled=True, cast_shadow=False)
        self.server.scene.configure_environment_map(hdri=None)
        self.server.scene.add_light_hemisphere("/lights/sky", sky_color=(255, 255, 255),
                                               ground_color=(150, 150, 140), intensity=1.6)
        self.scene3d = Scene3D(self.server)
        self.controls = Controls(self.server, self)
        # the scene editor (issue 4): one document, the single source of the scene; every committed edit
        # (drag, field, slider, undo, upload) comes back through apply_scene
        self.document = self._open_document(self.scene_path)
        self.editor = Editor(self.server, self.document, on_scene_changed=self.apply_scene, draw_obstacles=False)
        self.document.on_change.append(self._document_event)
        self._push_lock = threading.Lock()
        self.scene_pushes = 0  # batches sent, for the benchmark
        self.panel_pushes = 0
        self._scene_shown = self._panels_shown = -1
        self._scene_t = -1e9
        self.on_snapshot = self.push
        self.push(self.snapshot())
        if start:
            self.start()

    @property
    def url(self) -> str:
        host = self.server.get_host()
        if host in ("0.0.0.0", "::", ""):
            host = "127.0.0.1"
        return f"http://{host}:{self.server.get_port()}"

    #: Each new state goes to the panels (a GUI-only batch); the 3-D scene follows at most ``scene_hz`` times
    #: a second, in a batch of its own sent just after the panels' one. A browser applies a batch that
    #: touches the 3-D scene with its next rendered frame and holds what arrives after it until then, and a
    #: software renderer (headless Chromium) blocks the page's main thread for the whole of each frame, so
    #: panel updates reach the page at most once a frame: what sets the panels' rate there is the cost of a
    #: frame (see scene3d), and the panels go out evenly, one per simulation step at x1 (state._run).
    PUSH_HZ = 30.0
    SCENE_HZ_CHOICES = (15.0, 10.0, 5.0, 2.0)
    scene_hz = 10.0

    def push(self, snap: Snapshot) -> bool:
        """Send what changed to every tab; True when both the scene and the panels show ``snap``."""
        with self._push_lock:
            now = time.perf_counter()
            rebuild = (snap.geometry_version != self.scene3d.geometry_version
                       or snap.scene_version != self.scene3d.scene_version)
            idle = not snap.playing
            scene_due = now - self._scene_t >= 1.0 / self.scene_hz - 0.5 / self.PUSH_HZ
            if snap.version != self._panels_shown:
                with self.server.atomic():
                    self.controls.update(snap)
                self._panels_shown = snap.version
                self.panel_pushes += 1
            if snap.version != self._scene_shown and (rebuild or idle or scene_due):
                with self.server.atomic():
                    self.scene3d.update(snap)
                if rebuild and getattr(self, "editor", None) is not None:
                    self.editor.bind_obstacles(self.scene3d._static)  # click to select, drag to move
                self._scene_shown, self._scene_t = snap.version, now
                self.scene_pushes += 1
            return self._scene_shown == snap.version and self._panels_shown == snap.version

    def apply_scene(self, scene: Scene) -> None:
        """Apply an edited scene (see :meth:`Playground.apply_scene`) and show its values in the GUI; the
        obstacle folders are rebuilt when obstacles were added, removed or renamed."""
        old = [o.name for o in self.sim.scene.obstacles]
        super().apply_scene(scene)
        if [o.name for o in scene.obstacles] != old:
            self.controls.sync(scene)

    # ------------------------------------------------------------------ the document
    def _open_document(self, path: Path | None) -> SceneDocument:
        path = path or self.sim.scene.source
        if path is None or not Path(path).is_file():
            raise ValueError("the playground edits scene files: start it on a scene file")
        return SceneDocument.open(path)

    def _document_event(self, doc: SceneDocument, what: str) -> None:
        if what == "load":  # an uploaded scene: start its episode from its own start pose
            self.reset()

    def set_param(self, name: str, value) -> None:
        """A slider: the document takes the edit (validated, undoable, saved with the scene)."""
        if name not in PARAM_PATHS:
            return super().set_param(name, value)
        self.document.set_field(PARAM_PATHS[name], value)

    def set_obstacle(self, name: str, **changes) -> None:
        from .state import scene_with_obstacle

        o = scene_with_obstacle(self.sim.scene, name, **changes)  # validates the values, names the field
        spec = next(ob for ob in o.obstacles if ob.name == name)
        if spec.box is not None:
            self.document.set_obstacle(name, box=[round(v, 4) for v in spec.box])
        else:
            self.document.set_obstacle(name, scale=round(spec.scale, 4))

    def load_scene(self, path: str | Path) -> Scene:
        scene = super().load_scene(path)
        if getattr(self, "editor", None) is not None:
            self.document = SceneDocument.open(path)
            self.document.on_change.append(self._document_event)
            self.editor.set_document(self.document)
        return scene

    def set_scene_hz(self, hz: float) -> None:
        if not hz > 0:
            raise ValueError(f"the 3-D update rate must be positive, got {hz!r}")
        self.scene_hz = float(hz)

    def close(self) -> None:
        self.stop()
        self.server.stop()


def free_port(host: str = "127.0.0.1") -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def serve(scene_path: str | Path | None = None, scene: Scene | None = None, host: str = "127.0.0.1",
          port: int = 8080) -> None:
    """Start the playground on a scene and block until Ctrl-C."""
    app = App(scene_path, scene, host=host, port=port)
    print(f"FPM Playground: {app.sim.scene.name} — open {app.url}  (Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    finally:
        app.close()
