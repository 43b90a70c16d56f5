"""Polygon files (``polygons: FILE``, GeoJSON beside the scene): they load as the same polygon obstacles as the
inline form, bad files are one-line errors naming the field and the file, the importer writes one for large
maps, the editor refuses to move their polygons, and large footprints are cut into exact pieces."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely
from test_mapscene import write_room

from playground import Simulator, load_scene
from playground.editing import SceneDocument
from playground.mapscene import import_map
from playground.polyfile import polygons_text, read_polygons
from playground.scene import SceneError
from playground.world import TILE_M, TILE_VERTICES, tiles

HEAD = """name: walls
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
sim: {max_time: 30}
obstacles:
"""
U_SHAPE = [(2.0, -1.5), (3.0, -1.5), (3.0, 1.5), (2.0, 1.5), (2.0, 1.0), (2.5, 1.0), (2.5, -1.0), (2.0, -1.0)]
SQUARE_WITH_HOLE = (
    [(4.0, 1.0), (5.0, 1.0), (5.0, 2.0), (4.0, 2.0)],
    [[(4.3, 1.3), (4.7, 1.3), (4.7, 1.7), (4.3, 1.7)]],
)


def _inline() -> str:
    outer, holes = SQUARE_WITH_HOLE
    return (
        HEAD
        + f"  - {{name: m_0, height: 1.0, polygon: {json.dumps(U_SHAPE)}}}\n"
        + f"  - {{name: m_1, height: 1.0, polygon: {json.dumps(outer)}, holes: {json.dumps(holes)}}}\n"
    )


def _with_file(tmp_path, text=None) -> object:
    (tmp_path / "walls.geojson").write_text(
        text if text is not None else polygons_text([(U_SHAPE, ()), SQUARE_WITH_HOLE])
    )
    p = tmp_path / "walls.yaml"
    p.write_text(HEAD + "  - {name: m, polygons: walls.geojson, height: 1.0}\n")
    return p


def test_a_polygon_file_loads_as_the_same_obstacles_and_runs_the_same(tmp_path):
    inline = tmp_path / "inline.yaml"
    inline.write_text(_inline())
    a, b = load_scene(inline), load_scene(_with_file(tmp_path))
    assert [o.name for o in b.obstacles] == ["m_0", "m_1"]
    for oa, ob in zip(a.obstacles, b.obstacles):
        assert (oa.polygon, oa.holes, oa.height_m, oa.kind) == (ob.polygon, ob.holes, ob.height_m, ob.kind)
        assert oa.source is None and "walls.geojson" in ob.source
    ta, tb = Simulator(a).run().trajectory, Simulator(b).run().trajectory
    np.testing.assert_array_equal(ta, tb)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (None, "obstacles[0].polygons: expected an existing GeoJSON file, 'walls.geojson' not found"),
        ("{not json", "obstacles[0].polygons: walls.geojson: not valid JSON"),
        ('{"type": "Feature"}', "expected a GeoJSON"),
        (
            '{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": '
            '{"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}]}',
            "features[0].geometry: expected a Polygon or MultiPolygon, got 'LineString'",
        ),
        (
            '{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": '
            '{"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [1, 0], [0, 1]]]}}]}',
            "walls.geojson, polygon 0: expected a simple polygon",
        ),
        (
            '{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": '
            '{"type": "Polygon", "coordinates": [[[0, 0], [1, 0]]]}}]}',
            "coordinates[0]: expected at least 3 distinct points",
        ),
    ],
)
def test_a_bad_polygon_file_is_a_one_line_error_naming_field_and_file(tmp_path, text, words):
    p = _with_file(tmp_path, text if text is not None else "")
    if text is None:
        (tmp_path / "walls.geojson").unlink()
    with pytest.raises(SceneError) as e:
        load_scene(p)
    msg = str(e.value)
    assert words in msg and "walls.yaml" in msg and "\n" not in msg, msg


def test_holes_and_a_missing_height_are_refused_with_a_polygon_file(tmp_path):
    p = _with_file(tmp_path)
    p.write_text(HEAD + "  - {name: m, polygons: walls.geojson, height: 1.0, holes: []}\n")
    with pytest.raises(SceneError, match=r"obstacles\[0\]\.holes: expected holes only with polygon"):
        load_scene(p)
    p.write_text(HEAD + "  - {name: m, polygons: walls.geojson}\n")
    with pytest.raises(SceneError, match=r"obstacles\[0\]\.height: required field is missing"):
        load_scene(p)
    p.write_text(
        HEAD + "  - {name: m, polygons: walls.geojson, height: 1}\n  - {name: m_1, box: [1, 1, 1], x: 9, y: 9}\n"
    )
    with pytest.raises(SceneError, match="m_1"):
        load_scene(p)


def test_the_importer_writes_a_polygon_file_when_asked_and_it_means_the_same(tmp_path):
    kw = dict(start=(1.0, 2.0, 0.0), goal=(7.0, 2.0), robot="body")
    inline = load_scene(import_map(write_room(tmp_path), tmp_path / "a" / "room.yaml", polygons="inline", **kw))
    out = import_map(write_room(tmp_path), tmp_path / "b" / "room.yaml", polygons="file", **kw)
    assert (tmp_path / "b" / "room.walls.geojson").is_file()
    assert "polygons: room.walls.geojson" in out.read_text() and "polygon:" not in out.read_text()
    filed = load_scene(out)
    assert [(o.name, o.polygon, o.holes, o.height_m) for o in inline.obstacles] == [
        (o.name, o.polygon, o.holes, o.height_m) for o in filed.obstacles
    ]
    assert len(read_polygons(tmp_path / "b" / "room.walls.geojson")) == 3
    # small maps stay inline by default
    auto = import_map(write_room(tmp_path), tmp_path / "c" / "room.yaml", **kw)
    assert "polygon:" in auto.read_text() and not (tmp_path / "c" / "room.walls.geojson").exists()


def test_the_editor_refuses_to_move_a_polygon_of_a_file_and_says_why(tmp_path):
    doc = SceneDocument.open(_with_file(tmp_path))
    before = (tmp_path / "walls.yaml").read_text()
    with pytest.raises(SceneError, match=r"m_1 is one of the polygons of obstacles\[0\] \(polygons: walls.geojson\)"):
        doc.move_obstacle("m_1", 1.0, 1.0)
    assert (tmp_path / "walls.yaml").read_text() == before


def test_large_footprints_are_cut_into_exact_pieces():
    rng = np.random.default_rng(3)
    # a ragged 60 x 40 m building outline with a courtyard: thousands of vertices
    t = np.linspace(0, 2 * math.pi, 3000, endpoint=False)
    outer = np.column_stack([30 * np.cos(t), 20 * np.sin(t)]) * (1 + 0.01 * rng.random((3000, 1)))
    hole = np.column_stack([10 * np.cos(t[::10]), 5 * np.sin(t[::10])])
    g = shapely.Polygon(outer, [hole])
    assert g.is_valid
    pieces = tiles(g)
    assert len(pieces) > 10
    for q in pieces:
        x0, y0, x1, y1 = q.bounds
        assert shapely.get_num_coordinates(q) <= TILE_VERTICES or max(x1 - x0, y1 - y0) <= TILE_M
    assert shapely.union_all(pieces).symmetric_difference(g).area < 1e-6
    assert sum(q.area for q in pieces) == pytest.approx(g.area, rel=1e-9)
    pts = shapely.points(rng.uniform(-35, 35, (300, 2)))
    whole = shapely.distance(pts, g)
    split = np.min([shapely.distance(pts, q) for q in pieces], axis=0)
    np.testing.assert_allclose(split, whole, atol=1e-9)


def test_the_page_editor_offers_no_polygon_of_a_file_and_says_why_on_a_click(tmp_path):
    from playground.web.app import App, free_port

    app = App(_with_file(tmp_path), port=free_port(), start=False)
    try:
        ed = app.editor
        assert set(ed.pick.options) == {ed.pick.options[0]}  # only "none": both obstacles come from the file
        ed.select("m_1")
        assert ed.selected is None and "m_1 is one of the polygons of obstacles[0]" in ed.last_message
        assert "walls.geojson" in ed.last_message
    finally:
        app.close()
