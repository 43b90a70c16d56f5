# field_001.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 1, seed 1, robot 'long': fill
# 0.25, 2 smoothing iterations, passage 1.40 x the robot's width, length_m 11.6), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 001
description: >-
  BARN-style cylinder field, seed 1: 10 x 16 cells of 0.60 m, fill 0.25, 2 smoothing iterations -> 25
  occupied, 17 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 1.68 m passage (1.40 x the robot's 1.20
  m); the widest route across the field is 3.38 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: -0.232, yaw_deg: 0.0}
  goal: {x: 12.0, y: 1.002}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 61.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [14.6, 0.1, 1.5], x: 6.0, y: 3.05}
  - {name: wall_right, box: [14.6, 0.1, 1.5], x: 6.0, y: -3.05}
  - {name: wall_back, box: [0.1, 6.0, 1.5], x: -1.25, y: 0.0}
  - {name: wall_front, box: [0.1, 6.0, 1.5], x: 13.25, y: 0.0}
  - {name: cyl_00_01, cylinder: [0.144, 1.0], x: 2.1, y: -2.7}
  - {name: cyl_00_02, cylinder: [0.07, 1.0], x: 2.7, y: -2.7}
  - {name: cyl_00_03, cylinder: [0.149, 1.0], x: 3.3, y: -2.7}
  - {name: cyl_00_09, cylinder: [0.1, 1.0], x: 6.9, y: -2.7}
  - {name: cyl_02_07, cylinder: [0.123, 1.0], x: 5.7, y: -1.5}
  - {name: cyl_03_06, cylinder: [0.066, 1.0], x: 5.1, y: -0.9}
  - {name: cyl_03_07, cylinder: [0.145, 1.0], x: 5.7, y: -0.9}
  - {name: cyl_08_13, cylinder: [0.096, 1.0], x: 9.3, y: 2.1}
  - {name: cyl_08_14, cylinder: [0.134, 1.0], x: 9.9, y: 2.1}
  - {name: cyl_08_15, cylinder: [0.056, 1.0], x: 10.5, y: 2.1}
  - {name: cyl_09_05, cylinder: [0.145, 1.0], x: 4.5, y: 2.7}
  - {name: cyl_09_10, cylinder: [0.071, 1.0], x: 7.5, y: 2.7}
  - {name: cyl_09_11, cylinder: [0.064, 1.0], x: 8.1, y: 2.7}
  - {name: cyl_09_12, cylinder: [0.148, 1.0], x: 8.7, y: 2.7}
  - {name: cyl_09_13, cylinder: [0.05, 1.0], x: 9.3, y: 2.7}
  - {name: cyl_09_14, cylinder: [0.087, 1.0], x: 9.9, y: 2.7}
  - {name: cyl_09_15, cylinder: [0.056, 1.0], x: 10.5, y: 2.7}
