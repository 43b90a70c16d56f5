"""Every bundled scene (suite included) with the compiled kernels and with the numpy reference: the same end,
and each pose of each trajectory within a tolerance.

    python benchmarks/compare_kernels.py [--tol 1e-9] [SCENE ...]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground import kernels  # noqa: E402
from playground.angles import wrap  # noqa: E402
from playground.scene import load_scene  # noqa: E402
from playground.sim import Simulator  # noqa: E402


def run(path: Path, mode: str):
    with kernels.using(mode):
        sim = Simulator(load_scene(path))
        t0 = time.perf_counter()
        ep = sim.run()
        return ep, time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*", type=Path)
    ap.add_argument("--tol", type=float, default=1e-9)
    a = ap.parse_args()
    paths = a.scenes or sorted((ROOT / "playground" / "scenes").rglob("*.yaml"))
    kernels.get()
    bad = 0
    worst = 0.0
    total = {"numpy": 0.0, "compiled": 0.0}
    for p in paths:
        ref, t_ref = run(p, "numpy")
        new, t_new = run(p, "compiled")
        total["numpy"] += t_ref
        total["compiled"] += t_new
        tr, tn = ref.trajectory, new.trajectory
        same_end = (ref.status, ref.collided_with, ref.collided_part) == (
            new.status,
            new.collided_with,
            new.collided_part,
        )
        if tr.shape != tn.shape:
            print(f"{p.name}: {len(tr)} vs {len(tn)} poses, {ref.status} vs {new.status}")
            bad += 1
            continue
        dxy = np.abs(tr[:, 1:3] - tn[:, 1:3]).max(axis=1)
        dyaw = np.abs(wrap(tr[:, 3] - tn[:, 3]))
        err = np.maximum(dxy, dyaw)
        worst = max(worst, float(err.max()))
        off = np.flatnonzero(err > a.tol)
        mc = abs(ref.metrics()["min_clearance_m"] - new.metrics()["min_clearance_m"])
        flag = "" if (same_end and not len(off)) else "   <-- DIFFERS"
        bad += bool(flag)
        print(
            f"{p.relative_to(ROOT / 'playground' / 'scenes')!s:<36} {ref.status:<9} {len(tr) - 1:>5} steps  "
            f"max |Δpose| {err.max():.1e}  |Δ min clearance| {mc:.1e}  numpy {t_ref:6.2f} s  compiled {t_new:6.2f} s"
            + (f"  steps over tol: {off[:10].tolist()}" if len(off) else "")
            + flag
        )
    print(
        f"{len(paths)} scenes, {bad} differ; worst |Δpose| {worst:.1e}; "
        f"wall: numpy {total['numpy']:.1f} s, compiled {total['compiled']:.1f} s"
    )
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
