"""A robot of your own, described in YAML with explicit circles, compared in the three model modes.

    python examples/03_custom_robot_with_circles.py

The robot carries a wide tray at 0.5–0.7 m: its model is the body circle plus two circles for the tray's ends.
A 1.2 m door is too narrow for the tray facing forward (1.2 m plus d_s on each side): with its multi-circle
model (modes ``footprint`` and ``by_height``) it turns sideways to pass; with one circle around the whole model
(mode ``circle``) it cannot pass at all (docs/method.md §3.5).
"""

from playground import Simulator, loads_scene

SCENE = """
name: tray robot at a 1.2 m door
robot:
  start: {x: 0.0, y: 0.0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  circles:
    - {x: 0.0, y: 0.0, r: 0.3, z_min: 0.0, z_max: 1.2}
    - {x: 0.0, y: 0.45, r: 0.15, z_min: 0.5, z_max: 0.7}
    - {x: 0.0, y: -0.45, r: 0.15, z_min: 0.5, z_max: 0.7}
sensors:
  - {name: base, height: 0.23}
  - {name: tray, height: 0.6}
sim: {max_time: 40}
obstacles:
  - {name: wall_left, box: [12, 0.1, 1.5], x: 3.0, y: 1.5}
  - {name: wall_right, box: [12, 0.1, 1.5], x: 3.0, y: -1.5}
  - {name: door_left, box: [0.2, 0.9, 1.5], x: 3.0, y: 1.05}
  - {name: door_right, box: [0.2, 0.9, 1.5], x: 3.0, y: -1.05}
"""

base = loads_scene(SCENE, "tray robot")
for mode in ("circle", "footprint", "by_height"):
    scene = base.with_params(controller={"model": mode})
    m = Simulator(scene).run().metrics()
    print(
        f"{mode:10s} {m['status']:8s} time {m['time_s']:5.1f} s  max |yaw| {m['max_abs_yaw_deg']:5.1f} deg  "
        f"min clearance {m['min_clearance_m']:.3f} m"
    )
