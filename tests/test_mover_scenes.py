"""The mover scenes (playground/scenes/movers/ and the bundled movers_*.yaml): each ends as its ``expect:``
says with the current controller, and what the reactive method cannot avoid is shown as the mover's doing: a
person three times faster than the robot walking straight into it in a corridor too narrow to step aside."""

from __future__ import annotations

import pytest

from playground import Simulator, load_scene
from playground.resources import bundled_scenes_dir

SUITE = sorted((bundled_scenes_dir() / "movers").glob("*.yaml"))
TOP = sorted(bundled_scenes_dir().glob("movers_*.yaml"))


def outcome(m: dict) -> str:
    return "reached" if m["reached"] else "collided" if m["collided"] else "not_reached"


def test_the_suite_has_six_scenes_or_more_with_every_outcome():
    scenes = [load_scene(p) for p in SUITE]
    assert len(scenes) >= 6 and all(s.movers for s in scenes)
    assert {s.expect for s in scenes} == {"reached", "not_reached", "collided"}
    assert [p.stem for p in TOP] == [
        "movers_corridor_oncoming",
        "movers_doorway_crossing",
        "movers_overtaking",
        "movers_side_by_side",
    ]


@pytest.mark.parametrize("path", SUITE + TOP, ids=lambda p: p.relative_to(bundled_scenes_dir()).as_posix())
def test_a_mover_scene_ends_as_it_expects(path):
    scene = load_scene(path)
    m = Simulator(scene).run().metrics()
    assert outcome(m) == scene.expect, f"{path.name}: {m['status']} with {m['collided_with']}"
    if m["collided"]:
        # every collision in these scenes is a person walking into the robot, named as such
        assert m["collided_with"] in {mv.name for mv in scene.movers} and m["collided_by_mover"] is True
    else:
        assert m["min_mover_clearance_m"] > 0


def test_a_person_faster_than_the_robot_walks_into_it_in_every_model_mode():
    path = bundled_scenes_dir() / "movers" / "head_on_fast.yaml"
    for model in ("circle", "footprint", "by_height"):
        scene = load_scene(path, overrides=[f"controller.model={model}"])
        assert scene.movers[0].speed_mps >= 3 * scene.robot.limits.v_max
        m = Simulator(scene).run().metrics()
        assert m["status"] == "collided" and m["collided_with"] == "runner", model
        assert m["collided_by_mover"] is True, model


def test_a_sweep_over_walking_speed_by_name_and_its_report(tmp_path):
    """``--grid movers.person.speed=…`` (a mover by name; ``movers.0.speed`` by number) and ``playground report
    --sweep X.csv --x FIELD --by controller.model``: the figure and the table of success and collisions."""
    import subprocess
    import sys

    from playground.batch.jobs import make_jobs, parse_grid
    from playground.batch.sweep import sweep

    scene = bundled_scenes_dir() / "movers" / "head_on_fast.yaml"
    out = tmp_path / "speed.csv"
    res = sweep(
        make_jobs([scene], parse_grid(["movers.runner.speed=0.5,1.5", "controller.model=circle,by_height"])),
        out,
        workers=2,
        progress=False,
    )
    assert res.ran == 4
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "playground",
            "report",
            "--no-paper",
            "--sweep",
            str(out),
            "--x",
            "movers.runner.speed",
            "--by",
            "controller.model",
            "--out",
            str(tmp_path / "fig"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    png = tmp_path / "fig" / "rates_speed_by_model.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f"wrote {png}" in r.stdout
    table = [line for line in r.stdout.splitlines() if line.startswith("| 1.5 ")]
    assert table == ["| 1.5 | 0/1 / 1 (1) | 0/1 / 1 (1) |"]  # at 1.5 m/s the runner walks into it in both modes
    assert "| movers.runner.speed | circle: success" in r.stdout  # the modes in the paper's order
