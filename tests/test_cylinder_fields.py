"""BARN-style cylinder fields (playground/batch/cylinder_fields.py): the generator is deterministic, every world of
the bundled suite loads and has a passage for the robot, and the passage check fails where there is none."""

from __future__ import annotations

import numpy as np
import pytest

from playground.batch.cylinder_fields import (
    SUITE_DIR,
    cellular_automaton,
    check_passage,
    clearance_map,
    cylinder_field_mapping,
    needed_clearance,
    robot_model,
    suite_file_text,
)
from playground.robots import ROBOTS
from playground.scene import load_scene, scene_from_mapping

SUITE = sorted(SUITE_DIR.glob("field_*.yaml"))


def test_needed_clearance_is_half_the_narrowest_width_plus_d_s():
    # long baggage: 0.845 m deep turned sideways (0.30 m behind the centre, 0.545 m in front) -> 0.4225 + 0.2
    assert needed_clearance("long") == pytest.approx(0.6225, abs=1e-3)
    assert needed_clearance("body") == pytest.approx(0.5, abs=1e-6)
    assert needed_clearance("long", d_s=0.3) == pytest.approx(0.7225, abs=1e-3)
    # short baggage: narrower turned ~75 deg (0.787 m) than facing forward (0.80 m)
    assert 0.5 * 0.78 + 0.2 < needed_clearance("short") < 0.5 * 0.80 + 0.2 + 1e-9


def test_same_seed_same_mapping_and_the_files_are_what_the_generator_makes():
    small = {"fill": 0.35, "length_m": 8.0, "width_m": 4.2}
    a, b = cylinder_field_mapping(3, **small), cylinder_field_mapping(3, **small)
    assert a == b
    assert cylinder_field_mapping(4, **small)["obstacles"] != a["obstacles"]
    name, text = suite_file_text(57, 57)  # the written files come from the generator, byte for byte
    assert (SUITE_DIR / name).read_text(encoding="utf-8") == text


def test_cellular_automaton_extremes_and_rule():
    rng = np.random.default_rng(0)
    assert not cellular_automaton(rng, 6, 8, 0.0, 3).any()
    assert cellular_automaton(rng, 6, 8, 1.0, 3).all()
    # the smoothing only fills cells with >= 5 occupied neighbours and empties those with < 2
    g0 = cellular_automaton(np.random.default_rng(5), 10, 12, 0.4, 0)
    g1 = cellular_automaton(np.random.default_rng(5), 10, 12, 0.4, 1)
    assert g0.shape == g1.shape == (10, 12) and (g0 != g1).any()


def test_every_suite_world_loads_and_has_a_passage():
    assert len(SUITE) >= 100
    need = needed_clearance("long")
    for path in SUITE:
        scene = load_scene(path)  # validates, and checks in 3-D that the robot is clear at the start
        assert scene.expect == "reached"
        assert "cylinder" in {o.kind for o in scene.obstacles}
        # a 0.10 m grid is sound too (its threshold is r_needed + 0.05 m) and 4x cheaper than the default 0.05 m
        check = check_passage(scene, step_m=0.1)
        assert check.ok, f"{path.name}: {check.reason}"
        assert check.r_needed_m == pytest.approx(need)
        # start and goal are free, with room for the robot (load_scene checked the robot's parts at the start)
        assert check.start_clearance_m >= need and check.goal_clearance_m >= need
        assert 8.0 <= scene.robot.goal[0] - scene.robot.start.x_m <= 12.0
        assert scene.sim.max_time >= 40.0


def _row_field(pitch_m: float, radius_m: float = 0.1) -> dict:
    """A 4 m wide walled field, start at x = 0, goal at x = 8, and a row of cylinders across it at x = 4."""
    n = int(4.0 / pitch_m) + 1
    ys = [-2.0 + pitch_m * (k + 0.5) for k in range(n) if -2.0 + pitch_m * (k + 0.5) < 2.0]
    return {
        "name": "row of cylinders",
        "robot": {"start": {"x": 0.0, "y": 0.0}, "goal": {"x": 8.0, "y": 0.0}, **ROBOTS["long"]},
        "obstacles": [
            {"name": "wall_left", "box": [11.0, 0.1, 1.5], "x": 4.0, "y": 2.05},
            {"name": "wall_right", "box": [11.0, 0.1, 1.5], "x": 4.0, "y": -2.05},
            {"name": "wall_back", "box": [0.1, 4.0, 1.5], "x": -1.5, "y": 0.0},
            {"name": "wall_front", "box": [0.1, 4.0, 1.5], "x": 9.5, "y": 0.0},
        ]
        + [{"name": f"cyl_{k}", "cylinder": [radius_m, 1.0], "x": 4.0, "y": round(y, 3)} for k, y in enumerate(ys)],
    }


def test_check_fails_on_a_row_of_cylinders_closer_than_the_robot():
    # 0.9 m apart: 0.7 m gaps, narrower than the robot turned sideways (0.845 m), let alone with d_s
    closed = check_passage(_row_field(0.9))
    assert not closed.ok and "no path" in closed.reason
    # 1.2 m gaps (1.4 m pitch): the robot fits turned sideways, but not with d_s on both sides (1.245 m)
    assert not check_passage(scene_from_mapping(_row_field(1.4))).ok
    # 1.8 m gaps: passable
    assert check_passage(_row_field(2.0)).ok
    # the rule's radius is what decides: a smaller r_needed lets the 1.2 m gaps through
    assert check_passage(_row_field(1.4), r_needed=0.5).ok


def test_generator_refuses_when_no_passage_can_be_made():
    # every cell occupied and a 0.5 m carved passage: narrower than the robot needs, on every sub-seed
    with pytest.raises(ValueError, match="no world with a passage"):
        cylinder_field_mapping(1, fill=1.0, smooth_iters=0, passage_m=0.5, length_m=8.0, max_tries=2)


def test_fields_scale_with_the_robot():
    body = cylinder_field_mapping(2, robot="body", length_m=8.0)
    long = cylinder_field_mapping(2, robot="long", length_m=8.0)
    pitch = {
        name: sorted({o["x"] for o in m["obstacles"] if "cylinder" in o})
        for name, m in (("body", body), ("long", long))
    }
    assert pitch["body"][1] - pitch["body"][0] == pytest.approx(0.3, abs=1e-6)  # cells: half the robot's width
    assert pitch["long"][1] - pitch["long"][0] == pytest.approx(0.6, abs=1e-6)
    assert check_passage(body).ok and check_passage(long).ok
    assert robot_model("body").top_m == pytest.approx(1.2)


def test_the_two_ways_of_measuring_clearance_agree():
    scene = load_scene(SUITE[7])
    near = clearance_map(scene, step_m=0.1, cap_m=0.8, method="nearest")
    pairs = clearance_map(scene, step_m=0.1, cap_m=0.8, method="pairs")
    assert np.array_equal(near.xs, pairs.xs) and np.allclose(near.clearance, pairs.clearance, atol=1e-12, rtol=0)
    assert (near.clearance == 0).any() and (near.clearance == 0.8).any()  # inside cylinders; far from all
