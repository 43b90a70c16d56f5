"""Share an episode: one self-contained HTML replay that plays offline (no server), and the trajectory as CSV.

The replay is viser's own offline player: a second, private viser server gets the 3-D scene of
:mod:`playground.web.scene3d` at the episode's start, its scene serializer (``get_scene_serializer()``) records
every later update with the simulated time between them (``insert_sleep``), and ``as_html()`` writes viser's
client with the recording inlined (viser >= 1.0). The steps come from the session's timeline: the core
Simulator run again from its checkpoints, step for step the episode that was shown.

``playground export SCENE --html replay.html [--csv trajectory.csv] [--model MODE] [--compare]`` runs the scene
to its end and writes the files (:func:`main`; the subcommand is registered in playground/cli.py by
:func:`add_parser`).
"""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

from ..fileio import atomic_write
from ..sim import Episode
from .snapshot import EpisodeHistory

#: frames per simulated second in the replay (the robot, its rays, trail and command arrows)
REPLAY_HZ = 10.0


def replay_html(session, hz: float = REPLAY_HZ, rings: bool = False) -> str:
    """The session's episode so far (every run of Compare models) as one HTML document that plays it.
    Call with the session's lock held, or on a session no thread steps."""
    import viser

    from .app import free_port
    from .scene3d import Scene3D

    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    saved_view = session.view_step
    try:
        server.scene.configure_default_lights(enabled=True, cast_shadow=False)
        server.scene.configure_environment_map(hdri=None)
        server.scene.add_light_hemisphere(
            "/lights/sky", sky_color=(255, 255, 255), ground_color=(150, 150, 140), intensity=1.6
        )
        scene3d = Scene3D(server)
        scene3d.show_rings = rings
        n = session.steps
        dt = session.sim.scene.sim.dt
        stride = max(1, round(1.0 / (hz * dt)))

        def frame(k: int):
            session.view_step = k
            snap = session.snapshot()
            scene3d.update(snap)

        frame(0)
        serializer = server.get_scene_serializer()
        ks = list(range(stride, n, stride)) + ([n] if n > 0 else [])
        last = 0
        for k in ks:
            serializer.insert_sleep((k - last) * dt)
            frame(k)
            last = k
        serializer.insert_sleep(1.0)  # hold the last frame a moment before the player loops
        return serializer.as_html()
    finally:
        session.view_step = saved_view
        server.stop()


def trajectory_csv(history: EpisodeHistory, dt: float) -> str:
    """The trajectory in the columns of :data:`playground.sim.Episode.CSV_HEADER`, the final pose last."""
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(Episode.CSV_HEADER)
    for row in history.csv_rows(dt):
        w.writerow([f"{v:.6g}" if isinstance(v, float) else v for v in row])
    return out.getvalue()


def run_session(scene_path: str | Path, model: str | None = None, compare: bool = False):
    """A session on the scene (no viser), run to the end of every run."""
    from ..resources import find_scene
    from .session import Session

    s = Session(find_scene(scene_path))
    if model is not None:
        s.set_param("model", model)
    if compare:
        s.set_compare(True)
    while not s.done:
        s.step_once()
    return s


def add_parser(sub) -> argparse.ArgumentParser:
    """The ``export`` subcommand on an argparse subparsers object."""
    p = sub.add_parser(
        "export",
        help="write an episode as an offline HTML replay and/or a trajectory CSV",
        description=__doc__.splitlines()[0],
    )
    p.add_argument("scene", help="scene file (.yaml) or a bundled scene's name")
    p.add_argument("--html", help="write the replay here (one self-contained HTML file)")
    p.add_argument("--csv", help="write the trajectory here")
    p.add_argument(
        "--model", choices=("circle", "footprint", "by_height"), help="the model mode (default: the scene's)"
    )
    p.add_argument("--compare", action="store_true", help="run every model mode side by side (Compare models)")
    p.add_argument("--hz", type=float, default=REPLAY_HZ, help="replay frames per simulated second")
    p.set_defaults(func=main)
    return p


def main(args) -> int:
    if not args.html and not args.csv:
        print("playground export: give --html and/or --csv")
        return 2
    s = run_session(args.scene, args.model, args.compare)
    if args.html:
        html = replay_html(s, hz=args.hz)
        atomic_write(Path(args.html), html)
        print(f"{args.html}: replay of {s.steps} steps ({s.sim.status}), {len(html) / 1e6:.1f} MB")
    if args.csv:
        atomic_write(Path(args.csv), trajectory_csv(s.history, s.sim.scene.sim.dt))
        print(f"{args.csv}: {s.history.steps + 1} rows")
    return 0


if __name__ == "__main__":  # python -m playground.web.export SCENE --html replay.html
    ap = argparse.ArgumentParser(prog="playground")
    add_parser(ap.add_subparsers(dest="command", required=True))
    raise SystemExit(main(ap.parse_args(["export", *__import__("sys").argv[1:]])))
