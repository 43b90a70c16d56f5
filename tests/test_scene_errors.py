"""Bad input through the real CLI (docs/scene-format.md): exit status 2, one stderr line naming the file, the
field path and what was expected, never a traceback. Plus ``apply_overrides`` (``--set``) by index and by
obstacle name."""

from __future__ import annotations

import copy
import json
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from playground.resources import bundled_scenes_dir
from playground.scene import (
    SceneError,
    apply_overrides,
    load_scene,
    loads_scene,
    parse_yaml,
    scene_from_mapping,
)

# a valid scene: the robot at the origin, an obstacle off to the side, the goal 3 m ahead
GOOD = {
    "name": "good",
    "robot": {"start": {"x": 0.0, "y": 0.0}, "goal": {"x": 3.0, "y": 0.0}},
    "obstacles": [{"name": "crate", "box": [0.5, 0.5, 0.5], "x": 1.5, "y": 1.5}],
}


def variant(edit) -> str:
    """GOOD with one edit, as YAML text (JSON is YAML)."""
    d = copy.deepcopy(GOOD)
    edit(d)
    return json.dumps(d, indent=1)


def with_obstacle(**fields):
    return lambda d: d["obstacles"].append(fields)


def setter(path: str, value):
    def edit(d):
        *head, last = path.split(".")
        node = d
        for k in head:
            node = node.setdefault(k, {}) if isinstance(node, dict) else node[int(k)]
        node[last] = value

    return edit


def drop(key: str):
    return lambda d: d.pop(key)


# id: (file text, extra CLI args, field path named in the message, what the message must say was expected)
CASES: dict[str, tuple[str | None, list[str], str, str]] = {
    "malformed_yaml": ("name: [unclosed\nrobot: {start: {x: 0, y: 0}\n", [], "(top level)", "not valid YAML"),
    "tab_indented_yaml": ("name: t\nrobot:\n\tstart: 1\n", [], "(top level)", "not valid YAML"),
    "duplicate_key": ("name: a\nname: b\n", [], "(top level)", "duplicate key"),
    "empty_file": ("", [], "(top level)", "the file is empty: expected a mapping with name, robot and obstacles"),
    "list_at_top": ("- name: a\n- name: b\n", [], "(top level)", "expected a mapping with name, robot and obstacles"),
    "scalar_at_top": ("just text\n", [], "(top level)", "expected a mapping"),
    "missing_file": (None, [], "(top level)", "file not found"),
    "missing_name": (variant(drop("name")), [], "name", "required field is missing (expected a text)"),
    "missing_obstacles": (variant(drop("obstacles")), [], "obstacles", "expected a list, possibly empty"),
    "d_s_text": (variant(setter("controller.d_s", "abc")), [], "controller.d_s", "expected a number, got str 'abc'"),
    "seed_fraction": (variant(setter("sim.seed", 1.5)), [], "sim.seed", "expected a whole number"),
    "seed_negative": (variant(setter("sim.seed", -1)), [], "sim.seed", "expected a number >= 0"),
    "model_unknown": (
        variant(setter("controller.model", "circles")),
        [],
        "controller.model",
        "expected one of circle, footprint, by_height",
    ),
    "box_two_numbers": (
        variant(with_obstacle(name="c", box=[1, 2], x=0, y=3)),
        [],
        "obstacles[1].box",
        "expected a list of 3 numbers, got a list of 2",
    ),
    "box_text": (
        variant(with_obstacle(name="c", box="big", x=0, y=3)),
        [],
        "obstacles[1].box",
        "expected a list of 3 numbers",
    ),
    "box_and_mesh": (
        variant(with_obstacle(name="c", box=[1, 1, 1], mesh="table.glb", x=0, y=3)),
        [],
        "obstacles[1]",
        "expected exactly one of box",
    ),
    "scale_on_box": (
        variant(with_obstacle(name="c", box=[1, 1, 1], scale=2, x=0, y=3)),
        [],
        "obstacles[1].scale",
        "expected scale only with mesh",
    ),
    "unknown_top_field": (variant(setter("colour", "red")), [], "colour", "unknown field, expected one of: name"),
    "unknown_controller_field": (
        variant(setter("controller.ds", 0.3)),
        [],
        "controller.ds",
        "unknown field, expected one of: model, d_s",
    ),
    "unknown_robot_field": (
        variant(setter("robot.wheels", 3)),
        [],
        "robot.wheels",
        "unknown field, expected one of: start, goal",
    ),
    "unknown_obstacle_field": (
        variant(setter("obstacles.0.hight", 1)),
        [],
        "obstacles[0].hight",
        "unknown field, expected one of: name, box, cylinder, polygon",
    ),
    "negative_box_size": (
        variant(with_obstacle(name="c", box=[1, -2, 1], x=0, y=3)),
        [],
        "obstacles[1].box[1]",
        "expected a positive number, got -2",
    ),
    "negative_radius": (
        variant(setter("robot.body.radius", -0.3)),
        [],
        "robot.body.radius",
        "expected a positive number, got -0.3",
    ),
    "negative_d_s": (variant(setter("controller.d_s", -0.1)), [], "controller.d_s", "expected a number >= 0"),
    "robot_number": (variant(setter("robot", 5)), [], "robot", "expected a mapping with start and goal, got int 5"),
    "start_list": (variant(setter("robot.start", [0, 0])), [], "robot.start", "expected a mapping, got a list"),
    "sensors_number_item": (variant(setter("sensors", [5])), [], "sensors[0]", "expected a mapping, got int 5"),
    "sensors_empty": (variant(setter("sensors", [])), [], "sensors", "expected a non-empty list of sensors"),
    "sensor_above_robot": (
        variant(setter("sensors", [{"name": "top", "height": 1.5}])),
        [],
        "sensors[0].height",
        "expected a height on the robot (at most robot.body.height = 1.2 m), got 1.5",
    ),
    "sensor_names_equal": (
        variant(setter("sensors", [{"name": "a", "height": 0.2}, {"name": "a", "height": 0.6}])),
        [],
        "sensors",
        "expected a different name for every sensor",
    ),
    "obstacle_names_equal": (
        variant(with_obstacle(name="crate", box=[1, 1, 1], x=0, y=3)),
        [],
        "obstacles[1].name",
        "expected a name no other obstacle has",
    ),
    "mesh_missing": (
        variant(with_obstacle(name="m", mesh="no_such_table.glb", x=0, y=3)),
        [],
        "obstacles[1].mesh",
        "expected an existing mesh file, 'no_such_table.glb' not found",
    ),
    "mesh_number": (
        variant(with_obstacle(name="m", mesh=5, x=0, y=3)),
        [],
        "obstacles[1].mesh",
        "expected a non-empty text, got int 5",
    ),
    "mesh_not_a_mesh": (
        variant(with_obstacle(name="m", mesh="garbage.glb", x=0, y=3)),
        [],
        "obstacles[1].mesh",
        "expected a mesh file trimesh can read",
    ),
    "baggage_without_arms": (variant(setter("robot.baggage", {"depth": 0.2})), [], "robot.baggage", "needs robot.arms"),
    "arms_crossing": (
        variant(lambda d: d["robot"].update(arms={"angle_deg": -60}, baggage={})),
        [],
        "robot.arms.angle_deg",
        "expected angle_deg >= -38.9",
    ),
    "baggage_too_deep": (
        variant(lambda d: d["robot"].update(arms={}, baggage={"depth": 0.7, "length": 1.0})),
        [],
        "robot.baggage",
        "expected every part narrower than the body circle",
    ),
    "baggage_upside_down": (
        variant(lambda d: d["robot"].update(arms={}, baggage={"z_min": 0.7, "z_max": 0.6})),
        [],
        "robot.baggage.z_max",
        "expected z_max > z_min",
    ),
    "goal_inside_obstacle": (
        variant(with_obstacle(name="pillar", box=[1, 1, 1], x=3, y=0)),
        [],
        "robot.goal",
        "expected a goal outside every obstacle, but (3, 0) is inside obstacle 'pillar'",
    ),
    "start_overlapping": (
        variant(with_obstacle(name="pillar", box=[1, 1, 1], x=0.6, y=0)),
        [],
        "robot.start",
        "expected a start where the robot is clear of every obstacle, but at (0, 0) it overlaps obstacle 'pillar'",
    ),
    "set_no_such_obstacle": (
        variant(lambda d: None),
        ["--set", "obstacles.nosuch.x=1"],
        "obstacles.nosuch",
        "expected an index 0..0 or a name (crate), got 'nosuch'",
    ),
    "set_index_out_of_range": (
        variant(lambda d: None),
        ["--set", "obstacles.3.x=1"],
        "obstacles.3",
        "expected an index 0..0",
    ),
    "set_without_value": (
        variant(lambda d: None),
        ["--set", "controller.d_s"],
        "--set controller.d_s",
        "expected --set FIELD.PATH=VALUE",
    ),
    "set_empty_path": (variant(lambda d: None), ["--set", "=1"], "--set =1", "expected a field path"),
    "set_inside_a_number": (
        variant(lambda d: None),
        ["--set", "obstacles.crate.x.y=1"],
        "obstacles.crate.x.y",
        "expected obstacles.crate.x to be a mapping or a list",
    ),
    "set_bad_yaml_value": (
        variant(lambda d: None),
        ["--set", "controller.d_s=[1"],
        "controller.d_s",
        "expected a YAML value",
    ),
    "set_unknown_field": (variant(lambda d: None), ["--set", "controller.ds=0.3"], "controller.ds", "unknown field"),
    "set_wrong_type": (
        variant(lambda d: None),
        ["--set", "obstacles.crate.x=far"],
        "obstacles[0].x",
        "expected a number, got str 'far'",
    ),
}


# The brief's list of bad input goes through the real CLI (a subprocess each, run concurrently); the other
# cases call load_scene in-process, which raises the very SceneError the CLI prints as its one line.
CLI_CASES = [
    "malformed_yaml",
    "empty_file",
    "list_at_top",
    "d_s_text",
    "box_two_numbers",
    "unknown_top_field",
    "unknown_controller_field",
    "negative_box_size",
    "robot_number",
    "sensors_number_item",
    "mesh_missing",
    "mesh_number",
    "mesh_not_a_mesh",
    "sensor_above_robot",
    "goal_inside_obstacle",
    "start_overlapping",
    "set_no_such_obstacle",
]
LOCAL_CASES = [c for c in CASES if c not in CLI_CASES]


def write_case(folder: Path, case: str) -> Path:
    path = folder / f"{case}.yaml"
    text = CASES[case][0]
    if text is not None:
        path.write_text(text, encoding="utf-8")
    if not (folder / "garbage.glb").exists():
        (folder / "garbage.glb").write_bytes(b"this is not a glTF file")
    return path


def check_line(line: str, path: Path, case: str) -> None:
    _, _, field_path, expected = CASES[case]
    assert line.startswith(str(path)), line  # names the file
    assert f": {field_path}: " in line, line  # names the field path
    assert expected in line, line  # says what was expected


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory) -> dict[str, tuple[Path, subprocess.CompletedProcess]]:
    """Write the bad files into a temporary folder and run the CLI on all of them concurrently."""
    tmp = tmp_path_factory.mktemp("bad_scenes")
    jobs = {case: (write_case(tmp, case), CASES[case][1]) for case in CLI_CASES}

    def run(case):
        path, args = jobs[case]
        return subprocess.run(
            [sys.executable, "-m", "playground", "run", str(path), *args],
            capture_output=True,
            text=True,
            cwd=tmp,
            timeout=120,
        )

    with ThreadPoolExecutor(max_workers=4) as pool:
        done = dict(zip(CLI_CASES, pool.map(run, CLI_CASES)))
    return {case: (jobs[case][0], done[case]) for case in CLI_CASES}


@pytest.mark.parametrize("case", CLI_CASES)
def test_bad_scene_through_the_cli_exits_2_with_one_clear_line(case, cli_results):
    path, proc = cli_results[case]
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: ")
    check_line(lines[0][len("error: ") :], path, case)
    assert proc.stdout == ""


@pytest.mark.parametrize("case", LOCAL_CASES)
def test_bad_scene_raises_one_clear_scene_error(case, tmp_path):
    path = write_case(tmp_path, case)
    with pytest.raises(SceneError) as e:  # any other exception would be a traceback in the CLI
        load_scene(path, overrides=CASES[case][1][1::2])
    line = str(e.value)
    assert "\n" not in line
    check_line(line, path, case)


def test_good_variant_runs_through_the_same_cli(tmp_path):
    """The bad cases above are one edit away from a scene the CLI accepts."""
    path = tmp_path / "good.yaml"
    path.write_text(variant(lambda d: d["sim"].update(max_time=0.5) if "sim" in d else d.update(sim={"max_time": 0.5})))
    proc = subprocess.run(
        [sys.executable, "-m", "playground", "run", str(path), "--json", "--set", "obstacles.crate.y=-1.5"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["scene"] == "good"


def test_error_lines_point_at_the_line_in_the_file(tmp_path):
    path = tmp_path / "lines.yaml"
    path.write_text(
        "name: t\nrobot:\n  start: {x: 0, y: 0}\n  goal: {x: 3, y: 0}\ncontroller:\n  d_s: abc\nobstacles: []\n"
    )
    with pytest.raises(SceneError) as e:
        load_scene(path)
    assert (e.value.file, e.value.field_path, e.value.line) == (str(path), "controller.d_s", 6)
    assert str(e.value) == f"{path}:6: controller.d_s: expected a number, got str 'abc'"


# ---------------------------------------------------------------------------------------------- --set


def paper_c():
    return parse_yaml((bundled_scenes_dir() / "paper_situation_c.yaml").read_text(), "c.yaml")


def test_overrides_by_index_by_obstacle_name_and_into_new_sections():
    raw = paper_c()
    apply_overrides(
        raw,
        [
            "sensors.0.noise_std=0.01",
            "sensors.-1.range=3.5",
            "obstacles.obstacle_1.x=2.5",
            "obstacles.3.y=0.7",
            "controller.d_s=0.25",
            "controller.model=footprint",
            "robot.baggage.length=0.9",
            "sim.seed=7",
            "obstacles.obstacle_2.box=[0.5, 0.6, 0.3]",
        ],
    )
    assert raw["sensors"][0]["noise_std"] == 0.01
    assert raw["sensors"][1]["range"] == 3.5
    assert raw["obstacles"][2]["name"] == "obstacle_1" and raw["obstacles"][2]["x"] == 2.5
    assert raw["obstacles"][3]["y"] == 0.7
    scene = scene_from_mapping(raw, "c.yaml")
    assert scene.sensors[0].noise_std_m == 0.01 and scene.sensors[1].range_m == 3.5
    assert scene.obstacles[2].x_m == 2.5 and scene.obstacles[3].y_m == 0.7
    assert scene.obstacles[3].box == (0.5, 0.6, 0.3)
    assert scene.controller.d_s == 0.25 and scene.controller.model == "footprint"
    assert scene.robot.baggage.length_m == 0.9 and scene.sim.seed == 7


def test_override_creates_a_missing_section_and_keeps_the_rest():
    raw = parse_yaml("name: t\nrobot: {start: {x: 0, y: 0}, goal: {x: 3, y: 0}}\nobstacles: []\n")
    apply_overrides(raw, ["robot.arms.angle_deg=15", "controller.influence=1.5"])
    scene = scene_from_mapping(raw, "t.yaml")
    assert scene.robot.arms is not None and scene.robot.arms.angle_rad == pytest.approx(0.2618, abs=1e-4)
    assert scene.controller.influence == 1.5 and scene.controller.d_s == 0.2


def test_override_values_are_yaml_scalars():
    raw = paper_c()
    apply_overrides(raw, ["description=a quick test", "expect=not_reached", "sensors.base.fov_deg=360"])
    assert raw["description"] == "a quick test" and raw["expect"] == "not_reached"
    assert raw["sensors"][0]["fov_deg"] == 360  # a sensor by its name, like an obstacle


@pytest.mark.parametrize(
    "item, field_path, expected",
    [
        ("obstacles.nosuch.x=1", "obstacles.nosuch", "or a name (wall_left, wall_right, obstacle_1, obstacle_2)"),
        ("obstacles.4.x=1", "obstacles.4", "expected an index 0..3"),
        ("sensors.9.height=1", "sensors.9", "expected an index 0..1 or a name (base, arms)"),
        ("name.first=1", "name.first", "expected name to be a mapping or a list"),
        ("controller.d_s", "--set controller.d_s", "expected --set FIELD.PATH=VALUE"),
        ("controller..d_s=1", "--set controller..d_s=1", "expected a field path"),
        ("controller.d_s={", "controller.d_s", "expected a YAML value"),
    ],
)
def test_bad_override_paths_name_the_path(item, field_path, expected):
    with pytest.raises(SceneError) as e:
        apply_overrides(paper_c(), [item], "c.yaml")
    assert e.value.field_path == field_path and e.value.file == "c.yaml"
    assert expected in e.value.message


def test_load_scene_applies_overrides_before_validating(tmp_path):
    scene = load_scene(bundled_scenes_dir() / "paper_situation_c.yaml", overrides=["obstacles.obstacle_1.x=4"])
    assert scene.obstacles[2].x_m == 4.0
    with pytest.raises(SceneError) as e:
        load_scene(bundled_scenes_dir() / "paper_situation_c.yaml", overrides=["controller.d_s=-1"])
    assert e.value.field_path == "controller.d_s"


# ---------------------------------------------------------------------------------------------- docs/scene-format.md


def doc_tables() -> dict[str, dict[str, str]]:
    """Section heading (its first `code` span) -> {field: default cell} from docs/scene-format.md."""
    text = (Path(__file__).resolve().parent.parent / "docs" / "scene-format.md").read_text(encoding="utf-8")
    tables: dict[str, dict[str, str]] = {}
    section = None
    for line in text.splitlines():
        if line.startswith("#"):
            m = re.search(r"`([^`]+)`", line)
            section = m.group(1) if m else line.strip("# ").lower()
        elif line.startswith("| `") and section is not None:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            tables.setdefault(section, {})[cells[0].strip("`")] = cells[1]
    return tables


def _schema_sections():
    from playground.scene import schema as S
    from playground.scene.fields import Field

    return {
        "robot.start": S.POSE,
        "robot.goal": S.GOAL,
        "robot.waypoints[i]": S.GOAL,
        "robot.body": S.BODY,
        "robot.arms": S.ARMS,
        "robot.baggage": S.BAGGAGE,
        "robot.circles[i]": S.CIRCLE,
        "robot.limits": S.LIMITS,
        "sensors[i]": S.SENSOR,
        "controller": S.CONTROLLER,
        "sim": S.SIM,
        "obstacles[i]": {**S.OBSTACLE, **{k: Field("number", None) for k in S.OBSTACLE_SHAPES}},
    }


def test_docs_list_every_field_with_its_default():
    from playground.scene import schema as S

    specs = _schema_sections()
    tables = doc_tables()
    assert set(tables["top level"]) == set(S.TOP_KEYS)
    for section, spec in specs.items():
        doc = tables[section]
        assert set(doc) == set(spec), section
        for name, f in spec.items():
            cell = doc[name]
            if f.required:
                assert cell == "required", (section, name, cell)
            elif f.default is None:
                assert cell == "—", (section, name, cell)
            elif isinstance(f.default, str):
                assert cell == f"`{f.default}`", (section, name, cell)
            else:
                assert float(cell) == f.default, (section, name, cell)


#: each schema section's dataclass, and the file keys whose dataclass field has another name (a key ending in
#: _deg fills a field in radians)
_DATACLASS_FIELDS = {
    "robot.start": ("Pose2", {"x": "x_m", "y": "y_m", "yaw_deg": "yaw_rad"}),
    "robot.body": ("Body", {"radius": "radius_m", "height": "height_m"}),
    "robot.arms": (
        "Arms",
        {
            "angle_deg": "angle_rad",
            "length": "length_m",
            "shoulder_x": "shoulder_x_m",
            "shoulder_y": "shoulder_y_m",
            "height": "height_m",
            "thickness": "thickness_m",
        },
    ),
    "robot.baggage": ("Baggage", {"length": "length_m", "depth": "depth_m", "z_min": "z_min_m", "z_max": "z_max_m"}),
    "robot.limits": ("Limits", {}),
    "sensors[i]": (
        "SensorSpec",
        {
            "height": "height_m",
            "range": "range_m",
            "fov_deg": "fov_rad",
            "resolution_deg": "resolution_rad",
            "noise_std": "noise_std_m",
        },
    ),
    "controller": (
        "ControllerParams",
        {
            "zeta_deg": "zeta_rad",
            "grid_deg": "grid_rad",
            "turn_horizon": "turn_horizon_s",
            "turn_clearance": "turn_clearance_m",
            "memory": "memory_s",
        },
    ),
    "sim": ("SimParams", {}),
    "obstacles[i]": (
        "ObstacleSpec",
        {"x": "x_m", "y": "y_m", "yaw_deg": "yaw_rad", "z_min": "z_min_m", "height": "height_m"},
    ),
}


def test_schema_defaults_equal_the_dataclass_defaults():
    """The file's defaults (schema tables) and the specs' defaults (dataclasses, SI units) are one fact."""
    import dataclasses
    import math

    from playground import specs
    from playground.scene import schema as S

    sections = _schema_sections()
    checked = 0
    for section, (cls_name, renames) in _DATACLASS_FIELDS.items():
        fields = {f.name: f for f in dataclasses.fields(getattr(specs, cls_name))}
        for key, f in sections[section].items():
            name = renames.get(key, key)
            if section == "obstacles[i]" and key in S.OBSTACLE_SHAPES:
                continue  # lists checked by the obstacle parser, not defaults of the table
            if f.required or name not in fields or fields[name].default is dataclasses.MISSING:
                continue
            want = fields[name].default
            got = math.radians(f.default) if key.endswith("_deg") and f.default is not None else f.default
            assert got == want, (section, key, got, want)
            checked += 1
    assert checked >= 40


def test_docs_example_is_a_valid_scene_equal_to_paper_situation_c():
    text = (Path(__file__).resolve().parent.parent / "docs" / "scene-format.md").read_text(encoding="utf-8")
    example = text.split("## Example", 1)[1].split("```yaml\n", 1)[1].split("```", 1)[0]
    doc_scene = loads_scene(example, "docs example")
    file_scene = load_scene(bundled_scenes_dir() / "paper_situation_c.yaml")
    assert doc_scene == file_scene
