# A real limit of the method (docs/method.md §2.4, §7.7): an obstacle between the sensor heights is invisible to the controller.
# The table top (0.70–0.75 m) is above both LRFs (0.23 and 0.60 m): they see only the four thin legs.
# Turned 90°, the table's long side faces the robot: 1.30 m between the legs (y = ±0.65), room for the
# 0.6 m body with d_s = 0.2 m on each side and 0.15 m to spare, so the controller drives straight on —
# and the 1.2 m tall body hits the top. The simulator's 3-D ground truth must report the collision.
expect: collided
name: Table top above the sensors
description: the LRFs see only the legs; the body collides with the table top
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 4.5, y: 0.0}
  body: {radius: 0.3, height: 1.2}
sensors:
  - {name: base, height: 0.23}
  - {name: arms, height: 0.60}
controller: {model: by_height, d_s: 0.2}
sim: {dt: 0.05, max_time: 20.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  # assets/table.glb: 1.6 x 1.0 m, top 0.70–0.75 m; turned 90°: x from 1.5 to 2.5, y from -0.8 to 0.8
  - {name: table, mesh: assets/table.glb, x: 2.0, y: 0.0, yaw_deg: 90.0}
