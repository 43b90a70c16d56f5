"""Peer benchmark: simulated steps per second of this simulator and of IR-SIM 2.12 on the same corridor.

    pip install 'fpm-playground[irsim]'      # ir-sim==2.12.*
    python benchmarks/bench_irsim.py [--repeats 5] [--steps 600]

The scene is the paper's passage (docs/method.md §11: 2.3 m between the walls, obstacle 1 at x = 3.0, obstacle 2 at
x = 6.5, goal at x = 10) with ONE range sensor in both simulators: 481 beams over 240 deg, 4 m range, dt 0.05 s,
an omnidirectional robot. Both run headless (no plotting), in this one process, for the same number of steps.

- FPM Playground: ``Simulator.step()`` = scan + the full FPM controller (translation and rotation PMFs) +
  SE(2) move + 3-D ground-truth clearance of every robot part. The LRF is at 0.60 m (the arms), by_height
  model, long baggage (paper situation C with its lower LRF removed).
- The same trajectory replayed with scan + ground truth only (no controller), which is closer to what IR-SIM
  does per step.
- IR-SIM: ``env.step()`` with the robot's built-in ``dash`` behaviour (straight to the goal), a ``lidar2d``
  sensor and IR-SIM's own collision check; the robot is a 0.25 m circle (IR-SIM has no multi-part robot;
  driving straight along y = 0 it passes both obstacles without touching them).

Each figure is the median over ``--repeats`` interleaved runs (ours, then IR-SIM, in turn); the ratio is
ours / IR-SIM, also per pair of runs. Other processes on the
machine change the absolute numbers; the ratio is measured in one run, so both see the same load.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playground.scene import loads_scene  # noqa: E402
from playground.sim import Simulator  # noqa: E402

BEAMS, FOV_DEG, RANGE_M, DT = 481, 240.0, 4.0, 0.05

OURS = f"""
name: bench corridor (one LRF)
robot:
  start: {{x: 0.0, y: 0.0, yaw_deg: 0.0}}
  goal: {{x: 10.0, y: 0.0}}
  body: {{radius: 0.3, height: 1.2}}
  arms: {{angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}}
  baggage: {{length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}}
sensors:
  - {{name: arms, height: 0.60, range: {RANGE_M}, fov_deg: {FOV_DEG}, resolution_deg: {FOV_DEG / (BEAMS - 1)}}}
controller: {{model: by_height}}
sim: {{dt: {DT}, max_time: 200.0}}
obstacles:
  - {{name: wall_left, box: [14.0, 0.1, 1.5], x: 5.0, y: 1.2}}
  - {{name: wall_right, box: [14.0, 0.1, 1.5], x: 5.0, y: -1.2}}
  - {{name: obstacle_1, box: [0.5, 0.6, 0.8], x: 3.0, y: -0.6}}
  - {{name: obstacle_2, box: [0.5, 0.6, 0.4], x: 6.5, y: 0.6}}
"""

IRSIM = f"""
world:
  height: 4
  width: 16
  offset: [-3, -2]
  step_time: {DT}
  sample_time: {DT}
  collision_mode: 'stop'
  control_mode: 'auto'

robot:
  - kinematics: {{name: 'omni'}}
    shape: {{name: 'circle', radius: 0.25}}
    state: [0, 0, 0]
    goal: [10, 0, 0]
    vel_max: [0.5, 0.5]
    behavior: {{name: 'dash'}}
    sensors:
      - name: 'lidar2d'
        range_min: 0
        range_max: {RANGE_M}
        angle_range: {FOV_DEG * 3.141592653589793 / 180.0}
        number: {BEAMS}
        noise: False

obstacle:
  - shape: {{name: 'rectangle', length: 14.0, width: 0.1}}
    state: [5.0, 1.2, 0]
  - shape: {{name: 'rectangle', length: 14.0, width: 0.1}}
    state: [5.0, -1.2, 0]
  - shape: {{name: 'rectangle', length: 0.5, width: 0.6}}
    state: [3.0, -0.6, 0]
  - shape: {{name: 'rectangle', length: 0.5, width: 0.6}}
    state: [6.5, 0.6, 0]
"""


class Ours:
    def __init__(self) -> None:
        scene = loads_scene(OURS, "bench_corridor.yaml")
        self.sim = Simulator(scene)
        assert len(scene.sensors) == 1 and len(self.sim.sense()[0].ranges_m) == BEAMS

    def run(self, steps: int) -> tuple[float, float]:
        """(full steps/s, scan + truth only steps/s) over ``steps`` steps."""
        sim = self.sim
        sim.reset()
        poses = []
        t0 = time.perf_counter()
        for _ in range(steps):
            if sim.done:
                sim.reset()
            poses.append(sim.pose)
            sim.step()
        full = steps / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        for pose in poses:  # the same poses, sensing and ground truth only
            sim.pose = pose
            sim.sense()
            sim.world.clearance(sim.robot, pose)
        return full, steps / (time.perf_counter() - t0)


class Peer:
    def __init__(self, folder: str) -> None:
        import irsim

        world = Path(folder) / "bench_corridor.yaml"
        world.write_text(IRSIM)
        self.version = irsim.__version__
        self.env = irsim.make(str(world), display=False, headless=True, log_level="ERROR")
        assert len(self.env.get_lidar_scan()["ranges"]) == BEAMS

    def run(self, steps: int) -> float:
        env = self.env
        env.reset()
        t0 = time.perf_counter()
        for _ in range(steps):
            if env.done():
                env.reset()
            env.step()
        return steps / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=600, help="steps per run (an episode restarts when it ends)")
    a = ap.parse_args()
    from playground.malloc_tuning import keep_freed_memory

    keep_freed_memory()  # as the command line does; one process, so both simulators run with it
    print(
        f"corridor, one LRF: {BEAMS} beams, {FOV_DEG:g} deg, {RANGE_M:g} m; dt {DT} s; {a.steps} steps x "
        f"{a.repeats} runs; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs"
    )
    ours = Ours()
    try:
        folder = tempfile.TemporaryDirectory()
        peer = Peer(folder.name)
    except ImportError:
        peer = None
    full, replay, other = [], [], []
    for _ in range(a.repeats):  # interleaved, so both simulators see the same load
        f, r = ours.run(a.steps)
        full.append(f)
        replay.append(r)
        if peer is not None:
            other.append(peer.run(a.steps))
    med = statistics.median
    print(f"{'simulator':<60} {'steps/s (median)':>17}")
    print(f"{'FPM Playground: scan + FPM controller + move + 3-D truth':<60} {med(full):>17.0f}")
    print(f"{'FPM Playground: scan + 3-D truth only (same poses)':<60} {med(replay):>17.0f}")
    if peer is None:
        print("IR-SIM: not installed (pip install 'fpm-playground[irsim]'); no ratio")
        return 1
    print(f"{'IR-SIM ' + peer.version + ': env.step() (dash + lidar2d + collision)':<60} {med(other):>17.0f}")
    pair = sorted(f / o for f, o in zip(full, other))
    print(
        f"ratio FPM Playground / IR-SIM: {med(full) / med(other):.2f} (full step), "
        f"{med(replay) / med(other):.2f} (scan + truth only); per interleaved run, full step: "
        f"median {med(pair):.2f}, range {pair[0]:.2f}-{pair[-1]:.2f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
