"""Map import (playground.mapimport): ROS map_server maps to obstacle polygons, Nav2 route graphs.

Small maps are written by the tests themselves (PGM P5 and PNG) with known cells: an L-shaped wall, a ring
around a 3 x 3 hole and a block of unknown cells. The real Nav2 depot map is read from /work/shared when present.
The speed target (4000 x 4000 cells in <= 10 s) is measured by ``python benchmarks/bench_mapimport.py``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import Point

from playground.mapimport import (
    MapError,
    OccupancyMap,
    RouteGraph,
    occupied_polygons,
    polygons_from_mask,
    read_ros_map,
    read_route_graph,
)

DEPOT = Path(__file__).resolve().parent / "data" / "nav2_depot"  # a copy of the Nav2 depot map (SOURCE.md)

FREE, UNKNOWN, OCC = 254, 205, 0
RES = 0.1
ORIGIN = (-1.0, 2.0, 0.0)
H, W = 12, 16

# the test map (row 0 is the top of the map)
L_WALL = [(r, 1) for r in range(1, 7)] + [(6, c) for c in range(2, 6)]  # 10 cells
RING = [(r, c) for r in range(1, 6) for c in range(8, 13) if not (2 <= r <= 4 and 9 <= c <= 11)]  # 16 cells
UNKNOWN_BLOCK = [(r, c) for r in (9, 10) for c in (11, 12, 13)]  # 6 cells, apart
N_OCC, N_UNKNOWN = len(L_WALL) + len(RING), len(UNKNOWN_BLOCK)


def test_image() -> np.ndarray:
    img = np.full((H, W), FREE, np.uint8)
    for cells, value in ((L_WALL, OCC), (RING, OCC), (UNKNOWN_BLOCK, UNKNOWN)):
        rows, cols = zip(*cells)
        img[list(rows), list(cols)] = value
    return img


test_image.__test__ = False  # a helper, not a test


def write_pgm(path: Path, img: np.ndarray) -> None:
    h, w = img.shape
    path.write_bytes(b"P5\n# written by test_mapimport\n%d %d\n255\n" % (w, h) + img.tobytes())


def write_png(path: Path, img: np.ndarray) -> None:
    from PIL import Image

    Image.fromarray(img).save(path)


def map_yaml(image: str = "map.pgm", **fields) -> str:
    doc = {
        "image": image,
        "mode": "trinary",
        "resolution": RES,
        "origin": list(ORIGIN),
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    doc.update(fields)
    return "".join(f"{k}: {json.dumps(v)}\n" for k, v in doc.items() if v is not None)


def write_map(folder: Path, img: np.ndarray | None = None, name: str = "map", fmt: str = "pgm", **fields) -> Path:
    img = test_image() if img is None else img
    (write_pgm if fmt == "pgm" else write_png)(folder / f"{name}.{fmt}", img)
    yaml = folder / f"{name}.yaml"
    yaml.write_text(map_yaml(f"{name}.{fmt}", **fields))
    return yaml


@pytest.fixture
def test_map(tmp_path) -> OccupancyMap:
    return read_ros_map(write_map(tmp_path))


def cell_union(mask: np.ndarray) -> shapely.Geometry:
    """The reference: the union of one unit box per True cell, in cell units with y up."""
    h = mask.shape[0]
    r, c = np.nonzero(mask)
    return shapely.union_all(shapely.box(c, h - 1 - r, c + 1, h - r))


def same_region(a, b, tol: float = 1e-9) -> bool:
    return shapely.symmetric_difference(a, b).area <= tol


# ----------------------------------------------------------------------------------------------
# Reading


def test_cells_are_classified_as_map_server_does(test_map):
    m = test_map
    assert m.shape == (H, W) and m.resolution_m == RES and m.origin == ORIGIN and m.mode == "trinary"
    assert m.occupied.sum() == N_OCC and m.unknown.sum() == N_UNKNOWN and m.free.sum() == H * W - N_OCC - N_UNKNOWN
    assert not (m.occupied & m.free).any() and not (m.occupied & m.unknown).any()
    assert m.occupied[6, 3] and m.occupied[1, 8] and not m.occupied[3, 10]  # row 0 is the top
    assert set(np.unique(m.values)) == {-1, 0, 100}
    assert (m.values[m.occupied] == 100).all() and (m.values[m.unknown] == -1).all()


def test_thresholds_follow_ros_arithmetic(tmp_path):
    # occ = (255 - v) / 255; occupied if occ > 0.65, free if occ < 0.196, else unknown
    values = np.array([[0, 89, 90, 204, 205, 254, 255]], np.uint8)  # occ 1, .651, .647, .2, .196, .004, 0
    m = read_ros_map(write_map(tmp_path, values))
    assert m.occupied[0].tolist() == [True, True, False, False, False, False, False]
    assert m.free[0].tolist() == [False, False, False, False, False, True, True]
    # with Nav2's free_thresh 0.25 the saver's grey 205 reads as free
    m25 = read_ros_map(write_map(tmp_path, values, name="nav2", free_thresh=0.25))
    assert m25.free[0].tolist() == [False, False, False, True, True, True, True]


def test_png_gives_the_same_map(tmp_path, test_map):
    for fmt, img in (("png", test_image()), ("png", np.repeat(test_image()[..., None], 3, axis=2))):
        m = read_ros_map(write_map(tmp_path, img, name=f"map{img.ndim}", fmt=fmt))
        assert (m.occupied == test_map.occupied).all() and (m.unknown == test_map.unknown).all()


def test_negate_inverts_the_shades(tmp_path, test_map):
    m = read_ros_map(write_map(tmp_path, 255 - test_image(), name="negated", negate=1))
    assert (m.occupied == test_map.occupied).all() and (m.unknown == test_map.unknown).all()
    # the plain image read with negate: 1: black (0) is free, white (254) and grey (205, occ 0.80) occupied
    swapped = read_ros_map(write_map(tmp_path, name="swapped", negate=1))
    assert swapped.free.sum() == N_OCC and swapped.occupied.sum() == H * W - N_OCC


def test_scale_mode_transparency_and_raw_mode(tmp_path):
    from PIL import Image

    rgba = np.zeros((1, 4, 4), np.uint8)
    rgba[0, :, :3] = [[0, 0, 0], [128, 128, 128], [254, 254, 254], [0, 0, 0]]
    rgba[0, :, 3] = [255, 255, 255, 0]  # the last pixel is transparent
    Image.fromarray(rgba, "RGBA").save(tmp_path / "scale.png")
    (tmp_path / "scale.yaml").write_text(map_yaml("scale.png", mode="scale", free_thresh=0.25))
    m = read_ros_map(tmp_path / "scale.yaml")
    assert m.occupied[0].tolist() == [True, False, False, False]
    assert m.free[0].tolist() == [False, False, True, False]
    assert m.values[0].tolist() == [100, round((127 / 255 - 0.25) / 0.4 * 100), 0, -1]

    raw = np.array([[0, 50, 100, 255]], np.uint8)  # the values themselves, 255 = unknown
    m = read_ros_map(write_map(tmp_path, raw, name="raw", mode="raw"))
    assert m.values[0].tolist() == [0, 50, 100, -1]
    assert m.occupied[0].tolist() == [False, False, True, False] and m.unknown[0].tolist() == [False, True, False, True]


def test_image_path_relative_to_yaml_folder(tmp_path, monkeypatch):
    sub = tmp_path / "maps"
    sub.mkdir()
    yaml = write_map(sub)
    monkeypatch.chdir(tmp_path)
    assert read_ros_map(Path("maps") / yaml.name).occupied.sum() == N_OCC


# ----------------------------------------------------------------------------------------------
# Polygons


def test_polygon_area_is_the_occupied_cells(test_map):
    for simplify_m in (None, 0.0, 0.04):
        polys = occupied_polygons(test_map, unknown="free", simplify_m=simplify_m)
        assert all(p.is_valid and not p.is_empty for p in polys)
        # all outlines here are axis-aligned: simplifying within half a cell changes nothing
        assert shapely.union_all(polys).area == pytest.approx(N_OCC * RES**2, abs=1e-9)
        assert sum(p.area for p in polys) == pytest.approx(N_OCC * RES**2, abs=1e-9)
    assert len(occupied_polygons(test_map, unknown="free")) == 2


def test_ring_keeps_its_hole(test_map):
    polys = occupied_polygons(test_map, unknown="free")
    ring = max(polys, key=lambda p: len(p.interiors))
    assert len(ring.interiors) == 1 and len(ring.exterior.coords) == 5
    assert shapely.Polygon(ring.interiors[0]).area == pytest.approx(9 * RES**2)
    assert ring.area == pytest.approx(16 * RES**2)
    assert not ring.contains(Point(test_map.cell_center(3, 10)))  # the centre of the hole
    assert ring.contains(Point(test_map.cell_center(1, 8)))


def test_world_coordinates_row_zero_is_the_top(test_map):
    ox, oy, _ = ORIGIN
    ring = max(occupied_polygons(test_map, unknown="free"), key=lambda p: len(p.interiors))
    # rows 1..5, cols 8..12: x in [ox + 8 res, ox + 13 res], y in [oy + (H-6) res, oy + (H-1) res]
    assert ring.bounds == pytest.approx((ox + 8 * RES, oy + (H - 6) * RES, ox + 13 * RES, oy + (H - 1) * RES))
    assert test_map.cell_center(0, 0) == pytest.approx((ox + RES / 2, oy + (H - 0.5) * RES))
    assert test_map.grid_to_world(0, 0) == pytest.approx((ox, oy))  # lower-left corner of the map
    lwall = min(occupied_polygons(test_map, unknown="free"), key=lambda p: len(p.interiors))
    assert (ox + RES, oy + (H - 7) * RES) in [tuple(np.round(c, 9)) for c in lwall.exterior.coords]


def test_unknown_as_obstacle_adds_the_unknown_cells(test_map):
    free = shapely.union_all(occupied_polygons(test_map, unknown="free")).area
    obstacle = shapely.union_all(occupied_polygons(test_map, unknown="obstacle")).area
    assert obstacle - free == pytest.approx(N_UNKNOWN * RES**2)
    assert len(occupied_polygons(test_map)) == 3  # default: unknown = obstacle
    with pytest.raises(ValueError, match="unknown"):
        occupied_polygons(test_map, unknown="maybe")


def test_origin_yaw_rotates_about_the_origin(tmp_path, test_map):
    yaw = math.radians(30)
    rotated = read_ros_map(write_map(tmp_path, name="yawed", origin=[ORIGIN[0], ORIGIN[1], yaw]))
    got = shapely.union_all(occupied_polygons(rotated, simplify_m=0))
    want = affinity.rotate(
        shapely.union_all(occupied_polygons(test_map, simplify_m=0)), yaw, origin=ORIGIN[:2], use_radians=True
    )
    assert same_region(got, want)


def test_tracing_equals_the_union_of_cell_boxes():
    """Random masks, checkerboard corners included: the same region, polygons and holes as GEOS's union."""
    rng = np.random.default_rng(7)
    for _ in range(300):
        h, w = rng.integers(1, 25, 2)
        mask = rng.random((h, w)) < rng.uniform(0.2, 0.8)
        polys = polygons_from_mask(mask, simplify_m=0)
        ref = shapely.simplify(cell_union(mask), 0)  # drop the union's collinear vertices
        parts = shapely.get_parts(ref) if not ref.is_empty else []
        assert all(p.is_valid for p in polys)
        assert sum(p.area for p in polys) == mask.sum()
        assert same_region(shapely.union_all(polys) if polys else shapely.Polygon(), ref)
        assert sorted((len(p.interiors), shapely.get_num_coordinates(p)) for p in polys) == sorted(
            (len(p.interiors), shapely.get_num_coordinates(p)) for p in parts
        )


def test_mask_edge_cases():
    assert polygons_from_mask(np.zeros((5, 7), bool)) == []
    full = polygons_from_mask(np.ones((3, 4), bool), resolution_m=0.5, origin=(1.0, 1.0, 0.0))
    assert len(full) == 1 and full[0].bounds == (1.0, 1.0, 3.0, 2.5)
    diagonal = polygons_from_mask(np.eye(3, dtype=bool))  # corners touching: apart
    assert len(diagonal) == 3 and all(p.area == 1 for p in diagonal)
    ring = np.ones((3, 3), bool)
    ring[1, 1] = False
    (one,) = polygons_from_mask(ring)
    assert len(one.interiors) == 1 and one.area == 8


def test_outlines_are_simplified_within_half_a_cell():
    mask = np.array(
        [
            [0, 1, 1, 1, 1, 1, 1, 0],  # the right edge's 1-cell jog over 4 rows goes
            [1, 1, 0, 0, 0, 1, 1, 0],  # (x 8 -> 7 at y 4), so does the hole's (x 5 -> 4)
            [1, 1, 1, 0, 0, 1, 1, 1],
            [1, 0, 1, 0, 1, 1, 0, 1],
            [1, 0, 1, 0, 1, 1, 1, 0],
            [1, 0, 1, 1, 0, 0, 1, 0],
        ],
        bool,
    )
    (exact,) = polygons_from_mask(mask, simplify_m=0)
    (simple,) = polygons_from_mask(mask)
    assert shapely.get_num_coordinates(simple) == shapely.get_num_coordinates(exact) - 4  # 2 + 2 vertices
    assert len(simple.interiors) == len(exact.interiors) == 2 and simple.is_valid
    assert shapely.hausdorff_distance(simple, exact) <= 0.5
    assert polygons_from_mask(mask, simplify_m=0.4)[0].equals(exact)  # jogs 0.485 cells off the chord stay
    # in metres: the same with 5 cm cells and a 2.5 cm tolerance
    (metric,) = polygons_from_mask(mask, resolution_m=0.05, simplify_m=0.025)
    assert shapely.get_num_coordinates(metric) == shapely.get_num_coordinates(simple)


# ----------------------------------------------------------------------------------------------
# Errors: one line, naming the file and the field


def bad_yaml_cases():
    return {
        "resolution": ("resolution", map_yaml(resolution=-0.05), "expected a positive number, got -0.05"),
        "resolution_zero": ("resolution", map_yaml(resolution=0), "positive"),
        "resolution_text": ("resolution", map_yaml(resolution="fine"), "positive number"),
        "thresholds_order": ("free_thresh", map_yaml(free_thresh=0.7), "free_thresh < occupied_thresh"),
        "free_negative": ("free_thresh", map_yaml(free_thresh=-0.1), "[0, 1)"),
        "occupied_above_one": ("occupied_thresh", map_yaml(occupied_thresh=1.5), "(0, 1]"),
        "mode": ("mode", map_yaml(mode="ternary"), "expected one of trinary, scale, raw"),
        "origin_two": ("origin", map_yaml(origin=[0, 0]), "list of 3 numbers"),
        "origin_text": ("origin", map_yaml(origin="0 0 0"), "list of 3 numbers"),
        "origin_item": ("origin", map_yaml(origin=[0, "a", 0]), "list of 3 numbers"),
        "negate": ("negate", map_yaml(negate=2), "0 or 1"),
        "image_type": ("image", map_yaml(image=3), "image file name"),
        "not_a_mapping": ("(top level)", "- image: map.pgm\n", "mapping"),
        "not_yaml": ("(file)", "image: [unclosed\n", "valid YAML"),
        **{
            f"missing_{key}": (key, map_yaml(**{key: None}), "missing required field")
            for key in ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
        },
    }


@pytest.mark.parametrize("case", sorted(bad_yaml_cases()))
def test_bad_yaml_gives_map_error(tmp_path, case):
    field, text, expected = bad_yaml_cases()[case]
    write_pgm(tmp_path / "map.pgm", test_image())
    yaml = tmp_path / "depot.yaml"
    yaml.write_text(text)
    with pytest.raises(MapError) as err:
        read_ros_map(yaml)
    msg = str(err.value)
    assert isinstance(err.value, ValueError) and "\n" not in msg
    assert msg.startswith(f"{yaml}: {field}: ") and expected in msg and err.value.field == field


def test_resolution_message_reads_like_the_example(tmp_path):
    (tmp_path / "depot.yaml").write_text(map_yaml(resolution=-0.05))
    with pytest.raises(MapError) as err:
        read_ros_map(tmp_path / "depot.yaml")
    assert str(err.value).endswith("depot.yaml: resolution: expected a positive number, got -0.05")


def test_missing_files_and_unreadable_image(tmp_path):
    with pytest.raises(MapError, match=r"nowhere\.yaml: \(file\): expected a map YAML file, not found"):
        read_ros_map(tmp_path / "nowhere.yaml")
    (tmp_path / "m.yaml").write_text(map_yaml("missing.pgm"))
    with pytest.raises(MapError, match=r"m\.yaml: image: expected an image file, not found: .*missing\.pgm"):
        read_ros_map(tmp_path / "m.yaml")
    (tmp_path / "broken.pgm").write_bytes(b"this is not an image\n")
    (tmp_path / "b.yaml").write_text(map_yaml("broken.pgm"))
    with pytest.raises(MapError, match=r"b\.yaml: image: expected a readable PGM/PNG image") as err:
        read_ros_map(tmp_path / "b.yaml")
    assert "\n" not in str(err.value)
    (tmp_path / "cut.pgm").write_bytes(b"P5\n10 10\n255\n" + bytes(20))  # truncated pixel data
    (tmp_path / "c.yaml").write_text(map_yaml("cut.pgm"))
    with pytest.raises(MapError, match=r"c\.yaml: image: expected a readable"):
        read_ros_map(tmp_path / "c.yaml")


def test_map_error_pickles():
    import pickle

    e = pickle.loads(pickle.dumps(MapError("a.yaml", "mode", "expected one of trinary, scale, raw")))
    assert str(e) == "a.yaml: mode: expected one of trinary, scale, raw" and e.field == "mode"


# ----------------------------------------------------------------------------------------------
# The Nav2 depot map and its route graph


@pytest.fixture(scope="module")
def depot():
    if not DEPOT.is_dir():
        pytest.skip(f"{DEPOT} is absent")
    return read_ros_map(DEPOT / "depot.yaml"), read_route_graph(DEPOT / "depot_graph.geojson")


def test_depot_map_reads(depot):
    m, _ = depot
    assert m.shape == (307, 604) and m.resolution_m == 0.05 and m.origin == (0.0, 0.0, 0.0)
    assert m.occupied.sum() == 5947  # the black pixels
    polys = occupied_polygons(m)
    assert len(polys) > 10 and all(p.is_valid for p in polys)
    assert sum(len(p.interiors) for p in polys) > 0
    assert sum(p.area for p in polys) == pytest.approx(m.occupied.sum() * 0.05**2, rel=1e-3)
    exact = shapely.union_all(occupied_polygons(m, simplify_m=0))
    reference = affinity.scale(cell_union(m.occupied), 0.05, 0.05, origin=(0, 0))
    assert same_region(exact, reference) and len(polys) == len(shapely.get_parts(reference))
    x0, y0, x1, y1 = shapely.union_all(polys).bounds
    assert 0 <= x0 and x1 <= 604 * 0.05 + 1e-9 and 0 <= y0 and y1 <= 307 * 0.05 + 1e-9


def test_depot_route_graph(depot):
    m, graph = depot
    assert isinstance(graph, RouteGraph)
    nodes, edges = graph
    assert len(nodes) == 34 and len(edges) == 78
    assert nodes[0] == pytest.approx((0.624282608695647, 12.880652173913044))
    assert (1, 3) in edges and (3, 1) in edges
    assert all(a in nodes and b in nodes for a, b in edges)
    walls = shapely.union_all(occupied_polygons(m))
    assert not shapely.intersects(walls, shapely.points(list(nodes.values()))).any()  # nodes in free space


# ----------------------------------------------------------------------------------------------
# Route graph errors


def node(i, x=0.0, y=0.0):
    return {"type": "Feature", "properties": {"id": i}, "geometry": {"type": "Point", "coordinates": [x, y]}}


def edge(a, b, i=100):
    return {
        "type": "Feature",
        "properties": {"id": i, "startid": a, "endid": b},
        "geometry": {"type": "MultiLineString", "coordinates": [[[0, 0], [1, 1]]]},
    }


def graph_doc(*features):
    return {"type": "FeatureCollection", "features": list(features)}


@pytest.mark.parametrize(
    "doc, field, expected",
    [
        ([1, 2], "type", "FeatureCollection"),
        ({"type": "FeatureCollection"}, "features", "list of features"),
        (graph_doc(node(0), 5), "features[1]", "Feature object"),
        (graph_doc({"type": "Feature", "properties": {"id": 1}}), "features[0].geometry", "geometry object"),
        (graph_doc({**node(0), "properties": None}), "features[0].properties", "properties object"),
        (graph_doc(node("a")), "features[0].properties.id", "integer id"),
        (
            graph_doc({**node(0), "geometry": {"type": "Point", "coordinates": [1]}}),
            "features[0].geometry.coordinates",
            "[x, y] numbers",
        ),
        (graph_doc(node(0), node(0)), "features[1].properties.id", "unique node id"),
        (graph_doc(node(0), {**edge(0, 1), "properties": {"endid": 0}}), "features[1].properties.startid", "integer"),
        (graph_doc(node(0), edge(0, 7)), "features[1].properties.endid", "the id of a node, got 7"),
        (
            graph_doc({**node(0), "geometry": {"type": "Polygon", "coordinates": []}}),
            "features[0].geometry.type",
            "Point (node), LineString or MultiLineString (edge)",
        ),
    ],
)
def test_bad_route_graph_gives_map_error(tmp_path, doc, field, expected):
    path = tmp_path / "graph.geojson"
    path.write_text(json.dumps(doc))
    with pytest.raises(MapError) as err:
        read_route_graph(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}: {field}: ") and expected in msg and "\n" not in msg


def test_route_graph_file_errors(tmp_path):
    with pytest.raises(MapError, match=r"none\.geojson: \(file\): expected a route graph GeoJSON file, not found"):
        read_route_graph(tmp_path / "none.geojson")
    (tmp_path / "bad.geojson").write_text('{"type": "FeatureCollection", "features": [}')
    with pytest.raises(MapError, match=r"bad\.geojson: \(file\): expected valid JSON .* line 1"):
        read_route_graph(tmp_path / "bad.geojson")
    (tmp_path / "ok.geojson").write_text(json.dumps(graph_doc(node(1, 2.0, 3.0), node(2), edge(1, 2))))
    assert read_route_graph(tmp_path / "ok.geojson") == ({1: (2.0, 3.0), 2: (0.0, 0.0)}, [(1, 2)])
