"""The GUI: run controls, scene/model pickers, parameter sliders, a folder per obstacle, the status line,
and the live PMF panels (uPlot) in a docked panel. Every callback calls one plain method of the app.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

import viser

from ..resources import bundled_scenes_dir, user_scenes_dir
from ..scene import MODEL_MODES, SceneError
from . import panels as P
from .state import SPEEDS, Snapshot

if TYPE_CHECKING:
    from .app import App

# name: (label, min, max, step)
SLIDERS = {
    "arm_angle_deg": ("arm angle [deg]", -30.0, 60.0, 1.0),
    "baggage_length": ("baggage length [m]", 0.2, 1.6, 0.05),
    "d_s": ("d_s [m]", 0.0, 0.6, 0.01),
    "d_r": ("d_r [m]", 0.0, 0.6, 0.01),
    "zeta_deg": ("zeta [deg]", 0.0, 45.0, 1.0),
    "eta": ("eta", 0.0, 0.95, 0.01),
    "epsilon": ("epsilon [m]", 0.05, 2.0, 0.05),
    "influence": ("influence d_inf [m]", 0.7, 4.0, 0.05),
    "v_max": ("v_max [m/s]", 0.05, 1.5, 0.05),
    "omega_max": ("omega_max [rad/s]", 0.1, 3.0, 0.05),
}
FOLDERS = {"Robot": ("arm_angle_deg", "baggage_length"),
           "Controller": ("d_s", "d_r", "zeta_deg", "eta", "epsilon", "influence"),
           "Limits": ("v_max", "omega_max")}


def speed_label(s: float) -> str:
    return f"x{s:g}"


def scene_files(extra: Path | None = None) -> dict[str, Path]:
    """The scene picker's options by file stem: the bundled scenes' top folder, then ``./scenes/*.yaml`` of the
    working folder (a saved copy of a bundled scene replaces it), plus the served file if it lives elsewhere."""
    out = {p.stem: p for p in sorted(bundled_scenes_dir().glob("*.yaml"))}
    out.update({p.stem: p for p in sorted(user_scenes_dir().glob("*.yaml"))})
    if extra is not None and Path(extra).resolve() not in {p.resolve() for p in out.values()}:
        out[Path(extra).stem] = Path(extra)
    return out


def _range(lo: float, hi: float, v: float | None) -> tuple[float, float]:
    if v is None:
        return lo, hi
    return min(lo, v), max(hi, v)


class Controls:
    #: the text readouts (parsed as markdown by every tab) follow at a lower rate than the plots
    TEXT_HZ = 5.0

    def __init__(self, server: viser.ViserServer, app: App):
        self.server = server
        self.app = app
        self._syncing = False
        gui = server.gui
        snap = app.snapshot()
        scene = snap.scene
        self.status = gui.add_markdown(P.status_markdown(snap.status, 0.0, snap.clearance_m, snap.min_clearance_m,
                                                         None, None, False, app.speed))
        self.run = gui.add_button_group("Run", ("Play", "Pause", "Step", "Reset"))
        self.run.on_click(self._on_run)
        self.speed = gui.add_dropdown("Speed", tuple(speed_label(s) for s in SPEEDS),
                                      initial_value=speed_label(app.speed))
        self.speed.on_update(lambda _: self._guard(lambda: app.set_speed(float(self.speed.value[1:]))))
        self.scene_rate = gui.add_dropdown("3-D updates", tuple(f"{h:g} Hz" for h in app.SCENE_HZ_CHOICES),
                                           initial_value=f"{app.scene_hz:g} Hz",
                                           hint="how often the 3-D view follows the robot; lower it when the "
                                                "browser renders in software and the panels lag")
        self.scene_rate.on_update(lambda _: self._guard(lambda: app.set_scene_hz(float(self.scene_rate.value[:-3]))))
        self.files = scene_files(app.scene_path)
        current = next((k for k, p in self.files.items()
                        if app.scene_path is not None and p.resolve() == Path(app.scene_path).resolve()),
                       next(iter(self.files)))
        self.scene = gui.add_dropdown("Scene", tuple(self.files), initial_value=current)
        self.scene.on_update(self._on_scene)
        self.model = gui.add_dropdown("Model", MODEL_MODES, initial_value=scene.controller.model,
                                      hint="circle: one enclosing circle; footprint: all circles at every height; "
                                           "by_height: each height's circles against its own scan")
        self.model.on_update(lambda _: self._set("model", self.model.value))
        self.show_circles = gui.add_checkbox("Show multi-circle model", True)
        self.show_circles.on_update(lambda _: app.scene3d.set_show_circles(self.show_circles.value))
        self.show_rays = gui.add_checkbox("Show LRF rays", True)
        self.show_rays.on_update(lambda _: app.scene3d.set_show_rays(self.show_rays.value))
        self.sliders: dict[str, viser.GuiSliderHandle] = {}
        for folder, names in FOLDERS.items():
            with gui.add_folder(folder, expand_by_default=folder != "Limits"):
                for name in names:
                    label, lo, hi, step = SLIDERS[name]
                    v = app.get_param(name)
                    lo, hi = _range(lo, hi, v)
                    h = gui.add_slider(label, min=lo, max=hi, step=step, initial_value=v if v is not None else lo,
                                       disabled=v is None)
                    h.on_update(lambda _, name=name, h=h: self._set(name, h.value))
                    self.sliders[name] = h
        with gui.add_folder("Legend", expand_by_default=False):
            self.legend = gui.add_markdown(self._legend_text(scene))
        self.obstacles_folder = gui.add_folder("Obstacles", expand_by_default=False)
        self.obstacle_handles: list = []
        self._build_obstacles(scene)
        # the live panels: a panel docked on the left
        self.panel = gui.add_panel()
        self.tab = self.panel.add_tab("PMF panels", viser.Icon.CHART_LINE)
        self.panel.dock_left()
        self.panel.set_width(440)
        self.plots: dict[str, viser.GuiUplotHandle] = {}
        self.readout = None
        self.plot_scene_version = -1
        self.updates = 0
        self._text_t = -1e9

    @staticmethod
    def _legend_text(scene) -> str:
        names = ", ".join(f"{P.sensor_colour_name(i)} = {s.name} {s.height_m:.2f} m"
                          for i, s in enumerate(scene.sensors))
        return ("LRFs (rays, hit points, sections, panel series): " + names + "  \n"
                "Obstacles: grey = reaches every LRF height; tinted = reaches only those LRFs; "
                "red = reaches none (invisible to the controller).  \n"
                "Red line: trail; red arrow: commanded velocity (2 s); purple arc: turn to ψ_ori; "
                "translucent discs: the model's circles at each LRF height.")

    # ------------------------------------------------------------------ callbacks
    def _guard(self, fn, client=None) -> None:
        if self._syncing:
            return
        try:
            fn()
        except (SceneError, ValueError) as e:
            for c in ([client] if client is not None else self.server.get_clients().values()):
                c.add_notification("Not applied", str(e), color="red", auto_close_seconds=6.0)

    def _set(self, name: str, value) -> None:
        self._guard(lambda: self.app.set_param(name, value))

    def _on_run(self, event) -> None:
        v = event.target.value
        {"Play": self.app.play, "Pause": self.app.pause, "Step": self.app.step_once, "Reset": self.app.reset}[v]()

    def _on_scene(self, event) -> None:
        if self._syncing:
            return
        path = self.files.get(self.scene.value)
        if path is None:
            return
        try:
            scene = self.app.load_scene(path)
        except SceneError as e:
            if event.client is not None:
                event.client.add_notification("Scene not loaded", str(e), color="red", auto_close_seconds=8.0)
            return
        self.sync(scene)

    # ------------------------------------------------------------------ syncing with a new scene
    def sync(self, scene) -> None:
        """Show a freshly loaded scene's values without applying them back."""
        self._syncing = True
        try:
            self.model.value = scene.controller.model
            for name, h in self.sliders.items():
                v = self.app.get_param(name)
                _, lo, hi, _ = SLIDERS[name]
                lo, hi = _range(lo, hi, v)
                h.min, h.max = lo, hi
                h.disabled = v is None
                if v is not None:
                    h.value = v
            self._build_obstacles(scene)
            self.legend.content = self._legend_text(scene)
        finally:
            self._syncing = False

    def _build_obstacles(self, scene) -> None:
        for h in self.obstacle_handles:
            h.remove()
        self.obstacle_handles = []
        gui = self.server.gui
        with self.obstacles_folder:
            for o in scene.obstacles:
                f = gui.add_folder(o.name, expand_by_default=False)
                self.obstacle_handles.append(f)
                with f:
                    if o.box is not None:
                        sx, sy, sz = o.box
                        for key, label, v, hi in (("height", "height [m]", sz, 2.0), ("size_x", "size x [m]", sx, 3.0),
                                                  ("size_y", "size y [m]", sy, 3.0)):
                            h = gui.add_slider(label, min=0.05, max=max(hi, math.ceil(v)), step=0.05,
                                               initial_value=v)
                            h.on_update(lambda _, n=o.name, k=key, h=h: self._guard(
                                lambda: self.app.set_obstacle(n, **{k: h.value})))
                    else:
                        h = gui.add_slider("scale", min=0.1, max=max(3.0, o.scale), step=0.05, initial_value=o.scale)
                        h.on_update(lambda _, n=o.name, h=h: self._guard(
                            lambda: self.app.set_obstacle(n, scale=h.value)))

    # ------------------------------------------------------------------ live panels
    def _build_plots(self, snap: Snapshot) -> None:
        for h in self.plots.values():
            h.remove()
        if self.readout is not None:
            self.readout.remove()
        gui = self.server.gui
        rec = snap.control
        labels = P.sensor_names(rec, [s.name for s in snap.scene.sensors])
        self.labels = labels
        zeta = snap.scene.controller.zeta_rad
        with self.tab:
            self.plots["translational"] = gui.add_uplot(
                P.translational_data(rec), P.translational_series(labels), title="Translational PMFs (φ_out marked)",
                scales=P.pmf_scales(), axes=P.pmf_axes("direction φ [deg], robot frame, CCW"),
                legend={"show": True, "live": False}, aspect=1.9, order=1.0)
            self.plots["rotational"] = gui.add_uplot(
                P.rotational_data(rec, zeta), P.rotational_series(labels), title="Rotational PMFs (ψ_ori marked)",
                scales=P.pmf_scales(), axes=P.pmf_axes("orientation ψ [deg], relative to the front"),
                legend={"show": True, "live": False}, aspect=1.9, order=2.0)
            self.readout = gui.add_markdown(P.readout_markdown(rec, [s.name for s in snap.scene.sensors]), order=3.0)
            self.plots["yaw"] = gui.add_uplot(
                P.yaw_data(list(snap.yaw_t), list(snap.yaw), list(snap.bearing)), P.yaw_series(),
                title="Yaw angle (cf. paper Fig. 7)", scales=P.yaw_scales(), axes=P.yaw_axes(),
                legend={"show": True, "live": False}, aspect=2.4, order=4.0,
                padding=(12, 16, 0, 0))
        self.plot_scene_version = snap.scene_version

    def update(self, snap: Snapshot) -> None:
        if snap.scene_version != self.plot_scene_version or not self.plots:
            self._build_plots(snap)
        rec = snap.control
        self.plots["translational"].data = P.translational_data(rec)
        self.plots["rotational"].data = P.rotational_data(rec, snap.scene.controller.zeta_rad)
        self.plots["yaw"].data = P.yaw_data(list(snap.yaw_t), list(snap.yaw), list(snap.bearing))
        now = time.perf_counter()
        text_due = now - self._text_t >= 1.0 / self.TEXT_HZ or not snap.playing
        text = P.readout_markdown(rec, [s.name for s in snap.scene.sensors])
        if text_due and text != self.readout.content:  # unchanged text: send nothing
            self.readout.content = text
        status = P.status_markdown(snap.status, snap.t_s, snap.clearance_m, snap.min_clearance_m,
                                                snap.nearest_part, snap.nearest_obstacle, snap.playing, snap.speed)
        if (text_due or snap.status != "running") and status != self.status.content:
            self.status.content = status
        if text_due:
            self._text_t = now
        if speed_label(snap.speed) != self.speed.value:
            self._syncing = True
            try:
                self.speed.value = speed_label(snap.speed)
            finally:
                self._syncing = False
        self.updates += 1
