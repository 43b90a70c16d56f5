# Family gap: 2.75 m corridor, 0.80 m block on the left wall leaves 1.44 m; it must turn sideways to pass.
# Robot: long baggage (1.2 m wide at 0.60 m), by_height model.
# KNOWN LIMIT: the family rule predicts reached; the method gives not_reached: a block 1.31 m across reaches
# to 0.07 m from the line to the goal; the 1.44 m gap beside it fits the robot turned sideways (as
# gap_145_left does), but the robot turns and then dithers in front of the block's corner (a local minimum of
# the reactive method) until max_time
expect: not_reached
name: gap 1.44 m beside a wide block (known limit)
description: >-
  KNOWN LIMIT: a block 1.31 m across reaches to 0.07 m from the line to the goal; the 1.44 m gap beside it
  fits the robot turned sideways (as gap_145_left does), but the robot turns and then dithers in front of the
  block's corner (a local minimum of the reactive method) until max_time
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 40.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [9.0, 0.1, 1.5], x: 3.0, y: 1.425}
  - {name: wall_right, box: [9.0, 0.1, 1.5], x: 3.0, y: -1.425}
  - {name: block, box: [0.5, 1.31, 0.8], x: 2.5, y: 0.72}
