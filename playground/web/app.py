"""``playground serve``: the viser web playground (README.md, "The playground in the browser").

One :class:`App` per server: the :class:`~playground.web.session.Session` (one scene document, one Simulator,
one lock, one thread that steps it at real time) with the viser front on it: it pushes the 3-D scene and the
panels at a bounded rate to every connected tab (all tabs share the server-wide scene and GUI, so they see
one consistent state; a closed tab owns nothing that could keep running).
"""

from __future__ import annotations

import socket
import threading
import time
from pathlib import Path

import viser

from ..specs import Scene
from .controls import ControlActions, Controls
from .editor import Editor
from .scene3d import Scene3D
from .session import Session
from .snapshot import Snapshot


class App(Session):
    """The session behind a viser server. The controls get the session's plain actions (``play``,
    ``pause``, ``step_once``, ``reset``, ``set_speed``, ``set_param``, ``set_obstacle``, ``load_scene``) and the
    3-D view's switches as one :class:`~playground.web.controls.ControlActions`."""

    def __init__(
        self,
        scene_path: str | Path | None = None,
        scene: Scene | None = None,
        *,
        host: str = "127.0.0.1",
        port: int = 8080,
        server: viser.ViserServer | None = None,
        verbose: bool = False,
        start: bool = True,
    ):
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
        self.server.scene.add_light_hemisphere(
            "/lights/sky", sky_color=(255, 255, 255), ground_color=(150, 150, 140), intensity=1.6
        )
        self.scene3d = Scene3D(self.server)
        actions = ControlActions(
            play=self.play,
            pause=self.pause,
            step_once=self.step_once,
            reset=self.reset,
            set_speed=self.set_speed,
            set_scene_hz=self.set_scene_hz,
            set_param=self.set_param,
            set_obstacle=self.set_obstacle,
            load_scene=self.load_scene,
            show_circles=self.scene3d.set_show_circles,
            show_rays=self.scene3d.set_show_rays,
            seek=self.seek,
            step_back=self.step_back,
            step_forward=self.step_forward,
            run_from_here=self.run_from_here,
            set_compare=self.set_compare,
            show_pmf_rings=self.show_pmf_rings,
            export_replay=self.export_replay,
            download_csv=self.download_csv,
            download_figures=self.download_figures,
            follow_robot=self.follow_robot,
            view=self.scene3d.set_view,
        )
        self.controls = Controls(
            self.server, actions, self.snapshot(), scene_path=self.scene_path, scene_hz=self.scene_hz
        )
        # the scene editor (README.md, "Editing scenes in the page") edits the session's document, the one
        # source of the scene; the session applies every committed edit (drag, field, slider, undo, upload)
        self.editor = Editor(self.server, self.document, draw_obstacles=False)
        self._push_lock = threading.Lock()
        self.scene_pushes = 0  # batches sent, for the benchmark
        self.panel_pushes = 0
        self._scene_shown = self._panels_shown = -1
        self._movers_bound = -1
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
    #: frame (see scene3d), and the panels go out evenly, one per simulation step at x1 (Session._run).
    PUSH_HZ = 30.0
    scene_hz = 10.0

    def push(self, snap: Snapshot) -> bool:
        """Send what changed to every tab; True when both the scene and the panels show ``snap``."""
        with self._push_lock:
            now = time.perf_counter()
            rebuild = (
                snap.geometry_version != self.scene3d.geometry_version
                or snap.scene_version != self.scene3d.scene_version
            )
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
                if rebuild:
                    # click to select, drag to move (a merged node of prisms: the one under the pointer)
                    self.editor.bind_obstacles(self.scene3d._static, groups=self.scene3d.prism_groups)
                if self.scene3d.movers_version != self._movers_bound:
                    self.editor.bind_movers(self.scene3d.mover_bodies)  # a click on a person selects it
                    self._movers_bound = self.scene3d.movers_version
                self._scene_shown, self._scene_t = snap.version, now
                self.scene_pushes += 1
            return self._scene_shown == snap.version and self._panels_shown == snap.version

    def apply_scene(self, scene: Scene) -> None:
        """Apply an edited scene (see :meth:`Session.apply_scene`) and show its values in the GUI; the
        obstacle folders are rebuilt when obstacles were added, removed or renamed."""
        old = [o.name for o in self.sim.scene.obstacles]
        super().apply_scene(scene)
        if [o.name for o in scene.obstacles] != old:
            self.controls.sync(scene)

    def load_scene(self, path: str | Path) -> Scene:
        """Open another scene file (see :meth:`Session.load_scene`); the editor follows its document."""
        scene = super().load_scene(path)
        self.editor.set_document(self.document)
        return scene

    def show_pmf_rings(self, show: bool) -> None:
        """The PMFs drawn where they act (Scene3D.set_show_rings), shown at once even when paused."""
        self.scene3d.set_show_rings(show)
        with self.lock:
            self.version += 1

    def follow_robot(self, on: bool) -> None:
        self.scene3d.follow = bool(on)
        with self.lock:
            self.version += 1

    def export_replay(self, client=None) -> bytes:
        """The episode so far as one self-contained HTML file (playground.web.export), sent to ``client``."""
        from .export import replay_html

        with self.lock:
            html = replay_html(self).encode("utf-8")
        if client is not None:
            client.send_file_download(f"{self.scene_path.stem}_replay.html", html, save_immediately=True)
        return html

    def download_csv(self, client=None) -> bytes:
        """The trajectory so far as CSV (the columns of playground.sim.Episode.CSV_HEADER)."""
        from .export import trajectory_csv

        with self.lock:
            data = trajectory_csv(self.history, self.sim.scene.sim.dt).encode("utf-8")
        if client is not None:
            client.send_file_download(f"{self.scene_path.stem}_trajectory.csv", data, save_immediately=True)
        return data

    def download_figures(self, client=None) -> tuple[bytes, bytes]:
        """Fig. 6 (trajectories) and Fig. 7 (yaw over time) of the episode on show, every run in Compare, as PNGs."""
        from .figures import fig6_png, fig7_png

        with self.lock:
            snap = self.snapshot()
        figs = fig6_png(snap), fig7_png(snap)
        if client is not None:
            stem = self.scene_path.stem
            client.send_file_download(f"{stem}_fig6_trajectories.png", figs[0], save_immediately=True)
            client.send_file_download(f"{stem}_fig7_yaw.png", figs[1], save_immediately=True)
        return figs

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


def serve(
    scene_path: str | Path | None = None, scene: Scene | None = None, host: str = "127.0.0.1", port: int = 8080
) -> None:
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
