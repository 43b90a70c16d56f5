"""The GUI: run controls, scene/model pickers, parameter sliders, a folder per obstacle, the status line,
and the live PMF panels (uPlot) in a docked panel.

The controls know nothing of the app: they get a :class:`ControlActions` (every button, picker and slider
calls one of its functions) and show each :class:`~playground.web.snapshot.Snapshot` they are given. The model
picker and the sliders come from the one table of GUI parameters, :mod:`playground.web.params`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import viser

from ..resources import bundled_scenes_dir, user_scenes_dir
from ..specs import Scene, SceneError
from . import panels
from .params import MODEL, SLIDERS, folders
from .snapshot import Snapshot

#: the Speed dropdown's choices
SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
#: the "3-D updates" dropdown's choices [Hz]
SCENE_HZ_CHOICES = (15.0, 10.0, 5.0, 2.0)
MAX_OBSTACLE_FOLDERS = 40  # more obstacles (an imported map) get no folder each: the editor edits them


@dataclass(frozen=True)
class ControlActions:
    """What the controls can do. A SceneError or ValueError raised by a setter is shown in the page as
    "Not applied" and changes nothing."""

    play: Callable[[], object]
    pause: Callable[[], object]
    step_once: Callable[[], object]
    reset: Callable[[], object]
    set_speed: Callable[[float], None]
    set_scene_hz: Callable[[float], None]  # how often the 3-D view follows the robot
    set_param: Callable[[str, object], None]  # a name of playground.web.params.PARAMS, in the file's units
    set_obstacle: Callable[..., None]  # (name, height= | size_x= | size_y= | radius= | scale=)
    load_scene: Callable[[Path], Scene]  # another scene file; the scene it loaded
    show_circles: Callable[[bool], None]  # the 3-D view's multi-circle model
    show_rays: Callable[[bool], None]  # the 3-D view's LRF rays
    # the timeline (README.md): show the episode after k steps, one step back / on, restart from the step on show
    seek: Callable[[int], None] | None = None
    step_back: Callable[[], object] | None = None
    step_forward: Callable[[], object] | None = None
    run_from_here: Callable[[], object] | None = None
    set_compare: Callable[[bool], None] | None = None  # Compare models on / off
    show_pmf_rings: Callable[[bool], None] | None = None  # the PMFs drawn around the robot at their heights
    export_replay: Callable[[object], None] | None = None  # (the client asking) -> sends the replay HTML
    download_csv: Callable[[object], None] | None = None  # (the client asking) -> sends the trajectory CSV
    download_figures: Callable[[object], None] | None = None  # (the client asking) -> sends Fig. 6 and 7 PNGs
    follow_robot: Callable[[bool], None] | None = None  # the camera follows the robot
    view: Callable[[str, object], None] | None = None  # ("start" | "top", the client asking) camera presets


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


class Controls:
    #: the text readouts (parsed as markdown by every tab) follow at a lower rate than the plots
    TEXT_HZ = 5.0

    def __init__(
        self,
        server: viser.ViserServer,
        actions: ControlActions,
        snap: Snapshot,
        *,
        scene_path: Path | None,
        scene_hz: float,
    ):
        """``snap``: the session as the page first shows it; ``scene_path``: the file it runs (the scene
        picker's choice); ``scene_hz``: the 3-D update rate at the start."""
        self.server = server
        self.actions = actions
        self._syncing = False
        gui = server.gui
        scene = snap.scene
        self.status = gui.add_markdown(
            panels.status_markdown(
                snap.status, 0.0, snap.clearance_m, snap.min_clearance_m, None, None, False, snap.speed
            )
        )
        self.run = gui.add_button_group("Run", ("Play", "Pause", "Step", "Reset"))
        self.run.on_click(self._on_run)
        # the timeline: every step of the episode so far; Play goes on from the live end
        with gui.add_folder("Timeline"):
            self.timeline = gui.add_slider(
                "Step",
                min=0,
                max=1,
                step=1,
                initial_value=0,
                hint="the episode after this many steps: the robot, the rays, the "
                "trail, every panel as they were then (the live end: now)",
            )
            self.timeline.on_update(
                lambda _: self._guard(lambda: actions.seek(int(self.timeline.value))) if actions.seek else None
            )
            self.timeline_buttons = gui.add_button_group("Go", ("◀ Back", "Forward ▶", "Live end"))
            self.timeline_buttons.on_click(self._on_timeline)
            self.run_here = gui.add_button(
                "Run from here", hint="restart the episode from the step on show (the steps after it are dropped)"
            )
            self.run_here.on_click(lambda _: self._guard(actions.run_from_here) if actions.run_from_here else None)
            self.timeline_text = gui.add_markdown("_live_")
        self.compare = gui.add_checkbox(
            "Compare models",
            False,
            hint="run circle, footprint and by_height from the same start, side by "
            "side: a translucent robot and a trail per run, the yaw of each",
        )
        self.compare.on_update(
            lambda _: self._guard(lambda: actions.set_compare(self.compare.value)) if actions.set_compare else None
        )
        with gui.add_folder("View & share", expand_by_default=False):
            self.follow = gui.add_checkbox("Follow robot", False)
            self.follow.on_update(lambda _: actions.follow_robot(self.follow.value) if actions.follow_robot else None)
            self.views = gui.add_button_group("Camera", ("Frame scene", "Top-down"))
            self.views.on_click(
                lambda e: (
                    actions.view("start" if e.target.value == "Frame scene" else "top", e.client)
                    if actions.view
                    else None
                )
            )
            self.show_rings = gui.add_checkbox(
                "PMFs around the robot",
                False,
                hint="each height's tμo as a ring at its LRF's height (grade as "
                "radius), tμmix with φout, rμmix with ψori",
            )
            self.show_rings.on_update(
                lambda _: actions.show_pmf_rings(self.show_rings.value) if actions.show_pmf_rings else None
            )
            self.export = gui.add_button("Export replay", hint="one HTML file of the episode that plays offline")
            self.export.on_click(
                lambda e: (
                    self._guard(lambda: actions.export_replay(e.client), e.client) if actions.export_replay else None
                )
            )
            self.csv = gui.add_button("Download CSV", hint="the trajectory: t, x, y, yaw, v, φout, ω, clearance")
            self.csv.on_click(
                lambda e: (
                    self._guard(lambda: actions.download_csv(e.client), e.client) if actions.download_csv else None
                )
            )
            self.figures = gui.add_button("Download figures", hint="Fig. 6 (trajectories) and Fig. 7 (yaw) as PNGs")
            self.figures.on_click(
                lambda e: (
                    self._guard(lambda: actions.download_figures(e.client), e.client)
                    if actions.download_figures
                    else None
                )
            )
        self.speed = gui.add_dropdown(
            "Speed", tuple(speed_label(s) for s in SPEEDS), initial_value=speed_label(snap.speed)
        )
        self.speed.on_update(lambda _: self._guard(lambda: actions.set_speed(float(self.speed.value[1:]))))
        self.scene_rate = gui.add_dropdown(
            "3-D updates",
            tuple(f"{h:g} Hz" for h in SCENE_HZ_CHOICES),
            initial_value=f"{scene_hz:g} Hz",
            hint="how often the 3-D view follows the robot; lower it when the "
            "browser renders in software and the panels lag",
        )
        self.scene_rate.on_update(
            lambda _: self._guard(lambda: actions.set_scene_hz(float(self.scene_rate.value[:-3])))
        )
        self.files = scene_files(scene_path)
        current = next(
            (k for k, p in self.files.items() if scene_path is not None and p.resolve() == Path(scene_path).resolve()),
            next(iter(self.files)),
        )
        self.scene = gui.add_dropdown("Scene", tuple(self.files), initial_value=current)
        self.scene.on_update(self._on_scene)
        self.model = gui.add_dropdown(MODEL.label, MODEL.options, initial_value=MODEL.read(scene), hint=MODEL.hint)
        self.model.on_update(lambda _: self._set(MODEL.name, self.model.value))
        self.show_circles = gui.add_checkbox("Show multi-circle model", True)
        self.show_circles.on_update(lambda _: actions.show_circles(self.show_circles.value))
        self.show_rays = gui.add_checkbox("Show LRF rays", True)
        self.show_rays.on_update(lambda _: actions.show_rays(self.show_rays.value))
        self.sliders: dict[str, viser.GuiSliderHandle] = {}
        for folder, sliders in folders().items():
            with gui.add_folder(folder, expand_by_default=folder != "Limits"):
                for slider in sliders:
                    v = slider.read(scene)
                    lo, hi = slider.range_for(v)
                    h = gui.add_slider(
                        slider.label,
                        min=lo,
                        max=hi,
                        step=slider.step,
                        initial_value=v if v is not None else lo,
                        disabled=v is None,
                    )
                    h.on_update(lambda _, name=slider.name, h=h: self._set(name, h.value))
                    self.sliders[slider.name] = h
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
        self.compare_table = None
        self.top_view = None
        self.plot_runs: tuple[str, ...] = ()
        self._steps = 0
        self.plot_scene_version = -1
        self.updates = 0
        self._text_t = -1e9

    @staticmethod
    def _legend_text(scene: Scene) -> str:
        names = ", ".join(
            f"{panels.sensor_colour_name(i)} = {s.name} {s.height_m:.2f} m" for i, s in enumerate(scene.sensors)
        )
        return (
            "LRFs (rays, hit points, sections, panel series): " + names + "  \n"
            "Obstacles: grey = reaches every LRF height; tinted = reaches only those LRFs; "
            "red = reaches none (invisible to the controller).  \n"
            "Grey points: remembered by the short-term memory (out of view now); magenta hits: judged moving "
            "(used now, never remembered).  \n"
            "Red line: trail; red arrow: commanded velocity (2 s); purple arc: turn to ψ_ori; "
            "translucent discs: the model's circles at each LRF height."
        )

    # ------------------------------------------------------------------ callbacks
    def _guard(self, fn, client=None) -> None:
        if self._syncing:
            return
        try:
            fn()
        except (SceneError, ValueError) as e:
            for c in [client] if client is not None else self.server.get_clients().values():
                c.add_notification("Not applied", str(e), color="red", auto_close_seconds=6.0)

    def _set(self, name: str, value) -> None:
        self._guard(lambda: self.actions.set_param(name, value))

    def _on_timeline(self, event) -> None:
        a = self.actions
        fn = {
            "◀ Back": a.step_back,
            "Forward ▶": a.step_forward,
            "Live end": (lambda: a.seek(self._steps)) if a.seek else None,
        }[event.target.value]
        if fn is not None:
            self._guard(fn)

    def _on_run(self, event) -> None:
        a = self.actions
        {"Play": a.play, "Pause": a.pause, "Step": a.step_once, "Reset": a.reset}[event.target.value]()

    def _on_scene(self, event) -> None:
        if self._syncing:
            return
        path = self.files.get(self.scene.value)
        if path is None:
            return
        try:
            scene = self.actions.load_scene(path)
        except SceneError as e:
            if event.client is not None:
                event.client.add_notification("Scene not loaded", str(e), color="red", auto_close_seconds=8.0)
            return
        self.sync(scene)

    # ------------------------------------------------------------------ syncing with a new scene
    def sync(self, scene: Scene) -> None:
        """Show a freshly loaded scene's values without applying them back."""
        self._syncing = True
        try:
            self.model.value = MODEL.read(scene)
            for slider in SLIDERS:
                h = self.sliders[slider.name]
                v = slider.read(scene)
                lo, hi = slider.range_for(v)
                h.min, h.max = lo, hi
                h.disabled = v is None
                if v is not None:
                    h.value = v
            self._build_obstacles(scene)
            self.legend.content = self._legend_text(scene)
        finally:
            self._syncing = False

    def _build_obstacles(self, scene: Scene) -> None:
        for h in self.obstacle_handles:
            h.remove()
        self.obstacle_handles = []
        gui = self.server.gui
        with self.obstacles_folder:
            if len(scene.obstacles) > MAX_OBSTACLE_FOLDERS:  # an imported map: hundreds of walls
                self.obstacle_handles.append(
                    gui.add_markdown(
                        f"{len(scene.obstacles)} obstacles: pick one under **Edit ▸ Obstacle** (or click it in the "
                        "view) to change it."
                    )
                )
                return
            for o in scene.obstacles:
                f = gui.add_folder(o.name, expand_by_default=False)
                self.obstacle_handles.append(f)
                with f:
                    sliders = ()
                    if o.box is not None:
                        sx, sy, sz = o.box
                        sliders = (
                            ("height", "height [m]", sz, 2.0),
                            ("size_x", "size x [m]", sx, 3.0),
                            ("size_y", "size y [m]", sy, 3.0),
                        )
                    elif o.cylinder is not None:
                        r, h = o.cylinder
                        sliders = (("height", "height [m]", h, 2.0), ("radius", "radius [m]", r, 1.5))
                    elif o.polygon is not None:
                        sliders = (("height", "height [m]", o.height_m, 2.0),)
                    for key, label, v, hi in sliders:
                        h = gui.add_slider(
                            label, min=min(0.05, v), max=max(hi, math.ceil(v)), step=0.05, initial_value=v
                        )
                        h.on_update(
                            lambda _, n=o.name, k=key, h=h: self._guard(
                                lambda: self.actions.set_obstacle(n, **{k: h.value})
                            )
                        )
                    if o.mesh is not None:
                        h = gui.add_slider("scale", min=0.1, max=max(3.0, o.scale), step=0.05, initial_value=o.scale)
                        h.on_update(
                            lambda _, n=o.name, h=h: self._guard(lambda: self.actions.set_obstacle(n, scale=h.value))
                        )

    # ------------------------------------------------------------------ live panels
    def _build_plots(self, snap: Snapshot) -> None:
        for h in self.plots.values():
            h.remove()
        self.plots = {}
        for h in (self.readout, self.compare_table, self.top_view):
            if h is not None:
                h.remove()
        self.compare_table = self.top_view = None
        gui = self.server.gui
        rec = snap.control
        labels = panels.sensor_names(rec, [s.name for s in snap.scene.sensors])
        self.labels = labels
        zeta = snap.scene.controller.zeta_rad
        with self.tab:
            self.plots["translational"] = gui.add_uplot(
                panels.translational_data(rec),
                panels.translational_series(labels),
                title="Translational PMFs (φ_out marked)",
                scales=panels.pmf_scales(),
                axes=panels.pmf_axes("direction φ [deg], robot frame, CCW"),
                legend={"show": True, "live": False},
                aspect=1.9,
                order=1.0,
            )
            self.plots["rotational"] = gui.add_uplot(
                panels.rotational_data(rec, zeta),
                panels.rotational_series(labels),
                title="Rotational PMFs (ψ_ori marked)",
                scales=panels.pmf_scales(),
                axes=panels.pmf_axes("orientation ψ [deg], relative to the front"),
                legend={"show": True, "live": False},
                aspect=1.9,
                order=2.0,
            )
            self.readout = gui.add_markdown(
                panels.readout_markdown(rec, [s.name for s in snap.scene.sensors]), order=3.0
            )
            runs = [r.model for r in snap.runs]
            if runs:
                self.compare_table = gui.add_markdown(panels.compare_markdown(snap.runs), order=0.5)
            self.plots["yaw"] = gui.add_uplot(
                self._yaw_data(snap),
                panels.yaw_series(runs or None),
                title="Yaw angle per run (cf. paper Fig. 7)" if runs else "Yaw angle (cf. paper Fig. 7)",
                scales=panels.yaw_scales(),
                axes=panels.yaw_axes(),
                legend={"show": True, "live": False},
                aspect=2.4,
                order=4.0,
                padding=(12, 16, 0, 0),
            )
            if runs:
                from .topview import top_view

                self.top_view = gui.add_image(
                    top_view(snap), label="Top view: every trail (cf. paper Fig. 6)", format="png", order=5.0
                )
        self.plot_scene_version = snap.scene_version
        self.plot_runs = tuple(runs)

    @staticmethod
    def _yaw_data(snap: Snapshot) -> tuple:
        k = max(0, snap.step - 1)  # the record of the step that led to the step on show
        if snap.runs:
            return panels.compare_yaw_data(snap.runs, snap.scene.sim.dt, k)
        return panels.yaw_data(list(snap.yaw_t), list(snap.yaw), list(snap.bearing), k)

    def _show_timeline(self, snap: Snapshot) -> None:
        self._syncing = True
        try:
            hi = max(1, snap.steps)
            if self.timeline.max != hi:
                self.timeline.max = hi
            if self.timeline.value != snap.step:
                self.timeline.value = snap.step
            if bool(snap.runs) != self.compare.value:
                self.compare.value = bool(snap.runs)
        finally:
            self._syncing = False
        where = "live end" if snap.live else "replayed by the core from its checkpoint"
        text = f"step **{snap.step}** / {snap.steps} · t = {snap.step * snap.scene.sim.dt:.2f} s · {where}"
        if text != self.timeline_text.content:
            self.timeline_text.content = text

    def update(self, snap: Snapshot) -> None:
        if (
            snap.scene_version != self.plot_scene_version
            or not self.plots
            or tuple(r.model for r in snap.runs) != self.plot_runs
        ):
            self._build_plots(snap)
        rec = snap.control
        self.plots["translational"].data = panels.translational_data(rec)
        self.plots["rotational"].data = panels.rotational_data(rec, snap.scene.controller.zeta_rad)
        self.plots["yaw"].data = self._yaw_data(snap)
        now = time.perf_counter()
        text_due = now - self._text_t >= 1.0 / self.TEXT_HZ or not snap.playing
        self._steps = snap.steps
        if text_due:
            self._show_timeline(snap)
            if self.compare_table is not None:
                table = panels.compare_markdown(snap.runs)
                if table != self.compare_table.content:
                    self.compare_table.content = table
            if self.top_view is not None:
                from .topview import top_view

                self.top_view.image = top_view(snap)
        text = panels.readout_markdown(rec, [s.name for s in snap.scene.sensors])
        if text_due and text != self.readout.content:  # unchanged text: send nothing
            self.readout.content = text
        status = panels.status_markdown(
            snap.status,
            snap.t_s,
            snap.clearance_m,
            snap.min_clearance_m,
            snap.nearest_part,
            snap.nearest_obstacle,
            snap.playing,
            snap.speed,
        )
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
