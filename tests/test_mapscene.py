"""``playground import-map``: a ROS map becomes a scene of polygon obstacles that loads, runs and is checked;
bad maps and bad starts are one-line errors that write nothing; route edges of the Nav2 depot run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely

from playground import Simulator, load_scene
from playground.mapscene import import_map, route_overrides

DEPOT = Path(__file__).resolve().parent / "data" / "nav2_depot"
FREE, UNKNOWN, OCC = 254, 205, 0


def write_room(folder: Path, res: float = 0.1) -> Path:
    """A 8 x 4 m room (80 x 40 cells at 0.1 m): walls of one cell round it, a 1 x 1 m pillar above the middle
    line of its left half, and a 1 x 1 m unknown patch in the right half. Origin (0, 0) at the lower-left
    corner."""
    img = np.full((40, 80), FREE, np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = OCC
    img[8:18, 25:35] = OCC  # rows 8-17 = y 2.2-3.2, cols 25-34 = x 2.5-3.5
    img[15:25, 55:65] = UNKNOWN  # x 5.5-6.5, y 1.5-2.5
    (folder / "room.pgm").write_bytes(b"P5\n80 40\n255\n" + img.tobytes())
    yaml = folder / "room.yaml"
    yaml.write_text(
        f"image: room.pgm\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return yaml


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "playground", *map(str, args)], capture_output=True, text=True, timeout=300, cwd=cwd
    )


def test_an_imported_room_has_its_cells_as_polygons_and_runs(tmp_path):
    out = import_map(
        write_room(tmp_path),
        tmp_path / "scenes" / "room.yaml",
        start=(1.0, 2.0, 0.0),
        goal=(7.0, 2.0),
        robot="body",
        height_m=1.2,
    )
    scene = load_scene(out)
    areas = {o.name: shapely.Polygon(o.polygon, o.holes).area for o in scene.obstacles}
    # the walls (one ring with the room as its hole), the pillar and the unknown patch
    assert len(scene.obstacles) == 3
    assert sorted(round(a, 6) for a in areas.values()) == [1.0, 1.0, round(8 * 4 - 7.8 * 3.8, 6)]
    assert all(o.height_m == 1.2 for o in scene.obstacles)
    walls = next(o for o in scene.obstacles if o.holes)
    assert shapely.Polygon(walls.holes[0]).area == pytest.approx(7.8 * 3.8)
    ep = Simulator(scene).run()
    m = ep.metrics()
    assert m["status"] == "reached" and m["min_clearance_m"] > 0.1
    # it kept its distance from the pillar's lower face (y = 2.2) while passing it
    beside = (ep.trajectory[:, 1] > 2.5) & (ep.trajectory[:, 1] < 3.5)
    assert ep.trajectory[beside, 2].max() < 2.2 - 0.3


def test_unknown_as_free_drops_the_unknown_patch(tmp_path):
    out = import_map(
        write_room(tmp_path),
        tmp_path / "free.yaml",
        start=(1.0, 2.0, 0.0),
        goal=(7.0, 2.0),
        unknown="free",
        robot="body",
    )
    assert len(load_scene(out).obstacles) == 2


def test_default_start_and_goal_are_free_and_far_apart(tmp_path):
    out = import_map(write_room(tmp_path), tmp_path / "d.yaml", robot="body")
    scene = load_scene(out)  # checked: the start is clear of every obstacle
    (sx, sy), (gx, gy) = (scene.robot.start.x_m, scene.robot.start.y_m), scene.robot.goal
    assert np.hypot(gx - sx, gy - sy) > 4.0


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--start", "3.0,2.0"], "--start: expected a start where the robot is clear of every obstacle"),
        (["--start", "1,2", "--goal", "3,2.7"], "--goal: expected a goal outside every obstacle"),
        (["--start", "1;2"], "--start: expected x,y or x,y,yaw_deg"),
        (["--height", "-1"], "--height: expected a positive height"),
    ],
)
def test_bad_options_are_one_line_errors_and_write_nothing(tmp_path, args, words):
    yaml = write_room(tmp_path)
    out = tmp_path / "out" / "x.yaml"
    p = cli("import-map", yaml, "--out", out, "--robot", "body", *args)
    assert p.returncode == 2 and words in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert not out.exists()


def test_a_bad_map_is_a_one_line_error_and_writes_nothing(tmp_path):
    yaml = write_room(tmp_path)
    yaml.write_text(yaml.read_text().replace("resolution: 0.1", "resolution: 0"))
    p = cli("import-map", yaml, "--out", tmp_path / "x.yaml")
    assert p.returncode == 2 and "resolution: expected a positive number" in p.stderr
    assert not (tmp_path / "x.yaml").exists()
    (tmp_path / "room.pgm").unlink()
    yaml.write_text(yaml.read_text().replace("resolution: 0", "resolution: 0.1"))
    p = cli("import-map", yaml, "--out", tmp_path / "x.yaml")
    assert p.returncode == 2 and "room.pgm" in p.stderr and not (tmp_path / "x.yaml").exists()


def test_the_depot_map_imports_and_opens(tmp_path):
    p = cli("import-map", DEPOT / "depot.yaml", "--out", tmp_path / "depot.yaml", "--robot", "body")
    assert p.returncode == 0, p.stderr
    scene = load_scene(tmp_path / "depot.yaml")
    assert len(scene.obstacles) > 100
    assert len(route_overrides(DEPOT / "depot_graph.geojson")) == 78
    q = cli("run", tmp_path / "depot.yaml", "--json", "--set", "sim.max_time=3")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["status"] == "timeout"


def test_a_sweep_over_route_edges_runs_one_episode_per_edge(tmp_path):
    scene = import_map(
        write_room(tmp_path), tmp_path / "room.yaml", start=(1.0, 2.0, 0.0), goal=(7.0, 2.0), robot="body"
    )
    graph = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [2.0, 1.2]}, "properties": {"id": 0}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [4.8, 1.2]}, "properties": {"id": 1}},
            {
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": [[2.0, 1.2], [4.8, 1.2]]},
                "properties": {"id": 2, "startid": 0, "endid": 1},
            },
            {
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": [[4.8, 1.2], [2.0, 1.2]]},
                "properties": {"id": 3, "startid": 1, "endid": 0},
            },
        ],
    }
    (tmp_path / "g.geojson").write_text(json.dumps(graph))
    p = cli(
        "sweep",
        scene,
        "--routes",
        tmp_path / "g.geojson",
        "--workers",
        "1",
        "--no-progress",
        "--out",
        tmp_path / "r.csv",
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    import csv

    rows = list(csv.DictReader((tmp_path / "r.csv").open()))
    assert len(rows) == 2 and all(r["status"] == "reached" for r in rows)
    assert "robot.goal.x=4.8" in rows[0]["overrides"] and "robot.goal.x=2;" in rows[1]["overrides"]
    bad = cli("sweep", scene, "--routes", tmp_path / "missing.geojson", "--out", tmp_path / "x.csv", cwd=tmp_path)
    assert bad.returncode == 2 and "missing.geojson" in bad.stderr
