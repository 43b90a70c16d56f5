# field_029.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 29, seed 29, robot 'long':
# fill 0.25, 3 smoothing iterations, passage 1.70 x the robot's width, length_m 9.4), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 029
description: >-
  BARN-style cylinder field, seed 29: 10 x 12 cells of 0.60 m, fill 0.25, 3 smoothing iterations -> 42
  occupied, 21 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 2.04 m passage (1.70 x the robot's 1.20
  m); the widest route across the field is 3.38 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: -0.075, yaw_deg: 0.0}
  goal: {x: 9.6, y: 0.445}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 49.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [12.2, 0.1, 1.5], x: 4.8, y: 3.05}
  - {name: wall_right, box: [12.2, 0.1, 1.5], x: 4.8, y: -3.05}
  - {name: wall_back, box: [0.1, 6.0, 1.5], x: -1.25, y: 0.0}
  - {name: wall_front, box: [0.1, 6.0, 1.5], x: 10.85, y: 0.0}
  - {name: cyl_00_00, cylinder: [0.122, 1.0], x: 1.5, y: -2.7}
  - {name: cyl_00_01, cylinder: [0.107, 1.0], x: 2.1, y: -2.7}
  - {name: cyl_00_02, cylinder: [0.053, 1.0], x: 2.7, y: -2.7}
  - {name: cyl_00_03, cylinder: [0.099, 1.0], x: 3.3, y: -2.7}
  - {name: cyl_06_01, cylinder: [0.107, 1.0], x: 2.1, y: 0.9}
  - {name: cyl_07_01, cylinder: [0.069, 1.0], x: 2.1, y: 1.5}
  - {name: cyl_08_01, cylinder: [0.142, 1.0], x: 2.1, y: 2.1}
  - {name: cyl_08_02, cylinder: [0.064, 1.0], x: 2.7, y: 2.1}
  - {name: cyl_08_06, cylinder: [0.107, 1.0], x: 5.1, y: 2.1}
  - {name: cyl_08_07, cylinder: [0.089, 1.0], x: 5.7, y: 2.1}
  - {name: cyl_09_01, cylinder: [0.083, 1.0], x: 2.1, y: 2.7}
  - {name: cyl_09_02, cylinder: [0.076, 1.0], x: 2.7, y: 2.7}
  - {name: cyl_09_03, cylinder: [0.1, 1.0], x: 3.3, y: 2.7}
  - {name: cyl_09_04, cylinder: [0.063, 1.0], x: 3.9, y: 2.7}
  - {name: cyl_09_05, cylinder: [0.057, 1.0], x: 4.5, y: 2.7}
  - {name: cyl_09_06, cylinder: [0.119, 1.0], x: 5.1, y: 2.7}
  - {name: cyl_09_07, cylinder: [0.113, 1.0], x: 5.7, y: 2.7}
  - {name: cyl_09_08, cylinder: [0.086, 1.0], x: 6.3, y: 2.7}
  - {name: cyl_09_09, cylinder: [0.103, 1.0], x: 6.9, y: 2.7}
  - {name: cyl_09_10, cylinder: [0.085, 1.0], x: 7.5, y: 2.7}
  - {name: cyl_09_11, cylinder: [0.119, 1.0], x: 8.1, y: 2.7}
