"""Run one of the bundled scenes to its end and print its metrics.

    python examples/01_run_a_scene.py [SCENE]

SCENE is a scene file or a bundled scene's name (``playground scenes`` lists them); default: paper situation C,
where the robot carrying long baggage turns sideways at the first obstacle only (docs/method.md §11).
"""

import sys

from playground import Simulator, load_scene

scene = load_scene(sys.argv[1] if len(sys.argv) > 1 else "paper_situation_c")
episode = Simulator(scene).run()
m = episode.metrics()
print(f"{m['scene']}: {m['status']} after {m['time_s']:.2f} s")
print(
    f"  path {m['path_length_m']:.2f} m, min 3-D clearance {m['min_clearance_m']:.3f} m, "
    f"turned {m['total_abs_dyaw_deg']:.0f} deg in all"
)
x, y = episode.trajectory[-1, 1:3]
print(f"  final position ({x:.2f}, {y:.2f}) m, goal {scene.robot.goal}")
