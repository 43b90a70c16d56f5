"""Speed of map import: read a synthetic 4000 x 4000 map_server map and turn it into polygons.

    python benchmarks/bench_mapimport.py [--size 4000] [--repeats 5] [--seed 0]

The map is a SLAM-like floor plan: a building (outer walls) in a sea of unknown space, a grid of rooms with
interior walls and doorways, ragged wall edges, pillars and furniture blobs, unknown pockets behind them and
isolated scan speckles. It is written as a PGM plus YAML in a temporary folder. Each figure is the median over
``--repeats`` runs in this one process of ``read_ros_map`` and ``occupied_polygons`` (unknown = obstacle and
unknown = free), then of the whole ``import_map`` as ``playground import-map`` runs it (default start and goal,
validation, the scene and its GeoJSON polygon file written), and of loading the written scene and running one
step (``load_scene`` + ``Simulator`` + ``step``). Target (this 2-core machine): the whole import <= 10 s for
4000 x 4000 cells.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import shapely

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground import Simulator, load_scene  # noqa: E402
from playground.mapimport import occupied_polygons, read_ros_map  # noqa: E402
from playground.mapscene import import_map  # noqa: E402

FREE, UNKNOWN, OCCUPIED = 254, 205, 0  # the grey levels map savers write


def synthetic_map(size: int = 4000, seed: int = 0) -> np.ndarray:
    """A ``size`` x ``size`` uint8 map image (row 0 at the top) with realistic structure."""
    rng = np.random.default_rng(seed)
    img = np.full((size, size), UNKNOWN, np.uint8)
    m = size // 20  # building margin
    img[m:-m, m:-m] = FREE
    wall = np.zeros((size, size), bool)
    t = max(2, size // 1000)  # wall thickness ~ 4 cells at 4000
    wall[m : m + t, m:-m] = wall[-m - t : -m, m:-m] = True
    wall[m:-m, m : m + t] = wall[m:-m, -m - t : -m] = True
    # interior walls on an irregular grid, with doorways
    for axis in (0, 1):
        pos = m
        while True:
            pos += int(rng.integers(size // 16, size // 6))
            if pos >= size - m - size // 32:
                break
            line = np.zeros(size, bool)
            line[m : size - m] = True
            for _ in range(int(rng.integers(2, 6))):  # doorways, 20..60 cells wide
                d = int(rng.integers(m, size - m - 60))
                line[d : d + int(rng.integers(20, 60))] = False
            if axis == 0:
                wall[pos : pos + t, :] |= line[None, :]
            else:
                wall[:, pos : pos + t] |= line[:, None]
    # ragged wall edges: a third of the cells bordering a wall are occupied too
    border = np.zeros_like(wall)
    border[1:] |= wall[:-1]
    border[:-1] |= wall[1:]
    border[:, 1:] |= wall[:, :-1]
    border[:, :-1] |= wall[:, 1:]
    wall |= border & (rng.random((size, size)) < 0.33)
    # pillars and furniture: discs and boxes, some with an unknown shadow next to them
    yy, xx = np.ogrid[:size, :size]
    for _ in range(size // 2):
        cy, cx = (int(v) for v in rng.integers(m, size - m, 2))
        r = int(rng.integers(2, 30))
        y0, y1, x0, x1 = max(cy - r, 0), min(cy + r + 1, size), max(cx - r, 0), min(cx + r + 1, size)
        if rng.random() < 0.5:
            disc = (yy[y0:y1] - cy) ** 2 + (xx[:, x0:x1] - cx) ** 2 <= r * r
        else:
            disc = np.ones((y1 - y0, x1 - x0), bool)
        if rng.random() < 0.3:
            sy = slice(y0, min(y1 + r, size))
            img[sy, x0:x1][img[sy, x0:x1] == FREE] = UNKNOWN
        wall[y0:y1, x0:x1] |= disc
    # isolated scan speckles in free space
    n = size * size // 2000
    sy, sx = rng.integers(m, size - m, (2, n))
    wall[sy, sx] = True
    img[wall] = OCCUPIED
    return img


def write_map(folder: Path, img: np.ndarray) -> Path:
    """Write ``img`` as ``bench.pgm`` (P5) with its map YAML; return the YAML's path."""
    h, w = img.shape
    (folder / "bench.pgm").write_bytes(b"P5\n%d %d\n255\n" % (w, h) + img.tobytes())
    yaml = folder / "bench.yaml"
    yaml.write_text(
        "image: bench.pgm\nmode: trinary\nresolution: 0.05\norigin: [-100.0, -100.0, 0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return yaml


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    img = synthetic_map(args.size, args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        yaml = write_map(Path(tmp), img)
        times: dict[str, list[float]] = {"read": [], "obstacle": [], "free": [], "import": [], "load": []}
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            occ_map = read_ros_map(yaml)
            t1 = time.perf_counter()
            obstacle = occupied_polygons(occ_map, unknown="obstacle")
            t2 = time.perf_counter()
            free = occupied_polygons(occ_map, unknown="free")
            t3 = time.perf_counter()
            times["read"].append(t1 - t0)
            times["obstacle"].append(t2 - t1)
            times["free"].append(t3 - t2)
            out = Path(tmp) / "scenes" / "bench.yaml"
            t4 = time.perf_counter()
            import_map(yaml, out)
            t5 = time.perf_counter()
            sim = Simulator(load_scene(out))
            sim.step()
            t6 = time.perf_counter()
            times["import"].append(t5 - t4)
            times["load"].append(t6 - t5)
        sizes = {f.name: f.stat().st_size for f in out.parent.iterdir()}
    med = {k: statistics.median(v) for k, v in times.items()}
    print(
        f"map {args.size} x {args.size}: {occ_map.occupied.sum():,} occupied, {occ_map.unknown.sum():,} unknown "
        f"cells; median of {args.repeats}"
    )
    print(f"  read_ros_map                       {med['read']:6.2f} s")
    for key, polys in (("obstacle", obstacle), ("free", free)):
        n_vertices = int(shapely.get_num_coordinates(np.asarray(polys, dtype=object)).sum()) if polys else 0
        n_holes = sum(len(p.interiors) for p in polys)
        print(
            f"  occupied_polygons(unknown={key!r:10}) {med[key]:6.2f} s  ({len(polys):,} polygons, "
            f"{n_holes:,} holes, {n_vertices:,} coordinates)"
        )
        print(f"  read + polygons (unknown={key!r:10}) {med['read'] + med[key]:6.2f} s")
    files = ", ".join(f"{k} {v / 1e6:.2f} MB" for k, v in sorted(sizes.items()))
    print(f"  import_map (the whole import-map)  {med['import']:6.2f} s  (wrote {files})")
    print(f"  load_scene + Simulator + one step  {med['load']:6.2f} s")


if __name__ == "__main__":
    main()
