# field_036.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 36, seed 36, robot 'long':
# fill 0.15, 1 smoothing iterations, passage 2.00 x the robot's width, length_m 11.1), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 036
description: >-
  BARN-style cylinder field, seed 36: 10 x 15 cells of 0.60 m, fill 0.15, 1 smoothing iterations -> 12
  occupied, 9 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 2.40 m passage (2.00 x the robot's 1.20
  m); the widest route across the field is 3.99 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: -0.394, yaw_deg: 0.0}
  goal: {x: 11.4, y: -0.354}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 58.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [14.0, 0.1, 1.5], x: 5.7, y: 3.05}
  - {name: wall_right, box: [14.0, 0.1, 1.5], x: 5.7, y: -3.05}
  - {name: wall_back, box: [0.1, 6.0, 1.5], x: -1.25, y: 0.0}
  - {name: wall_front, box: [0.1, 6.0, 1.5], x: 12.65, y: 0.0}
  - {name: cyl_00_08, cylinder: [0.059, 1.0], x: 6.3, y: -2.7}
  - {name: cyl_00_09, cylinder: [0.122, 1.0], x: 6.9, y: -2.7}
  - {name: cyl_07_02, cylinder: [0.145, 1.0], x: 2.7, y: 1.5}
  - {name: cyl_07_03, cylinder: [0.058, 1.0], x: 3.3, y: 1.5}
  - {name: cyl_08_01, cylinder: [0.148, 1.0], x: 2.1, y: 2.1}
  - {name: cyl_09_01, cylinder: [0.136, 1.0], x: 2.1, y: 2.7}
  - {name: cyl_09_02, cylinder: [0.134, 1.0], x: 2.7, y: 2.7}
  - {name: cyl_09_07, cylinder: [0.142, 1.0], x: 5.7, y: 2.7}
  - {name: cyl_09_13, cylinder: [0.099, 1.0], x: 9.3, y: 2.7}
