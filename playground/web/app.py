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

from ..scene import Scene
from .controls import Controls
from .scene3d import Scene3D
from .state import Playground, Snapshot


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
        self.scene3d = Scene3D(self.server)
        self.controls = Controls(self.server, self)
        self._push_lock = threading.Lock()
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

    def push(self, snap: Snapshot) -> None:
        """Send one snapshot to every tab, as one atomic batch."""
        with self._push_lock, self.server.atomic():
            self.scene3d.update(snap)
            self.controls.update(snap)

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
