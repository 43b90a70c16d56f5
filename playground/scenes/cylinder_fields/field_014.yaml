# field_014.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 14, seed 14, robot 'long':
# fill 0.35, 3 smoothing iterations, passage 1.85 x the robot's width, length_m 10.7), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 014
description: >-
  BARN-style cylinder field, seed 14: 10 x 14 cells of 0.60 m, fill 0.35, 3 smoothing iterations -> 69
  occupied, 45 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 2.22 m passage (1.85 x the robot's 1.20
  m); the widest route across the field is 2.43 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: 0.233, yaw_deg: 0.0}
  goal: {x: 10.8, y: -0.869}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 55.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [13.4, 0.1, 1.5], x: 5.4, y: 3.05}
  - {name: wall_right, box: [13.4, 0.1, 1.5], x: 5.4, y: -3.05}
  - {name: wall_back, box: [0.1, 6.0, 1.5], x: -1.25, y: 0.0}
  - {name: wall_front, box: [0.1, 6.0, 1.5], x: 12.05, y: 0.0}
  - {name: cyl_02_00, cylinder: [0.149, 1.0], x: 1.5, y: -1.5}
  - {name: cyl_04_10, cylinder: [0.117, 1.0], x: 7.5, y: -0.3}
  - {name: cyl_04_11, cylinder: [0.131, 1.0], x: 8.1, y: -0.3}
  - {name: cyl_04_12, cylinder: [0.05, 1.0], x: 8.7, y: -0.3}
  - {name: cyl_05_09, cylinder: [0.103, 1.0], x: 6.9, y: 0.3}
  - {name: cyl_05_10, cylinder: [0.117, 1.0], x: 7.5, y: 0.3}
  - {name: cyl_05_11, cylinder: [0.097, 1.0], x: 8.1, y: 0.3}
  - {name: cyl_05_12, cylinder: [0.111, 1.0], x: 8.7, y: 0.3}
  - {name: cyl_06_02, cylinder: [0.055, 1.0], x: 2.7, y: 0.9}
  - {name: cyl_06_03, cylinder: [0.075, 1.0], x: 3.3, y: 0.9}
  - {name: cyl_06_04, cylinder: [0.135, 1.0], x: 3.9, y: 0.9}
  - {name: cyl_06_09, cylinder: [0.132, 1.0], x: 6.9, y: 0.9}
  - {name: cyl_06_10, cylinder: [0.061, 1.0], x: 7.5, y: 0.9}
  - {name: cyl_06_11, cylinder: [0.057, 1.0], x: 8.1, y: 0.9}
  - {name: cyl_07_00, cylinder: [0.125, 1.0], x: 1.5, y: 1.5}
  - {name: cyl_07_01, cylinder: [0.069, 1.0], x: 2.1, y: 1.5}
  - {name: cyl_07_02, cylinder: [0.14, 1.0], x: 2.7, y: 1.5}
  - {name: cyl_07_03, cylinder: [0.095, 1.0], x: 3.3, y: 1.5}
  - {name: cyl_07_04, cylinder: [0.127, 1.0], x: 3.9, y: 1.5}
  - {name: cyl_07_05, cylinder: [0.072, 1.0], x: 4.5, y: 1.5}
  - {name: cyl_07_10, cylinder: [0.106, 1.0], x: 7.5, y: 1.5}
  - {name: cyl_07_11, cylinder: [0.13, 1.0], x: 8.1, y: 1.5}
  - {name: cyl_08_00, cylinder: [0.099, 1.0], x: 1.5, y: 2.1}
  - {name: cyl_08_01, cylinder: [0.053, 1.0], x: 2.1, y: 2.1}
  - {name: cyl_08_02, cylinder: [0.102, 1.0], x: 2.7, y: 2.1}
  - {name: cyl_08_03, cylinder: [0.062, 1.0], x: 3.3, y: 2.1}
  - {name: cyl_08_04, cylinder: [0.052, 1.0], x: 3.9, y: 2.1}
  - {name: cyl_08_05, cylinder: [0.135, 1.0], x: 4.5, y: 2.1}
  - {name: cyl_08_06, cylinder: [0.106, 1.0], x: 5.1, y: 2.1}
  - {name: cyl_08_10, cylinder: [0.075, 1.0], x: 7.5, y: 2.1}
  - {name: cyl_08_11, cylinder: [0.096, 1.0], x: 8.1, y: 2.1}
  - {name: cyl_08_12, cylinder: [0.101, 1.0], x: 8.7, y: 2.1}
  - {name: cyl_09_00, cylinder: [0.092, 1.0], x: 1.5, y: 2.7}
  - {name: cyl_09_01, cylinder: [0.076, 1.0], x: 2.1, y: 2.7}
  - {name: cyl_09_02, cylinder: [0.114, 1.0], x: 2.7, y: 2.7}
  - {name: cyl_09_03, cylinder: [0.12, 1.0], x: 3.3, y: 2.7}
  - {name: cyl_09_04, cylinder: [0.068, 1.0], x: 3.9, y: 2.7}
  - {name: cyl_09_05, cylinder: [0.141, 1.0], x: 4.5, y: 2.7}
  - {name: cyl_09_06, cylinder: [0.129, 1.0], x: 5.1, y: 2.7}
  - {name: cyl_09_07, cylinder: [0.079, 1.0], x: 5.7, y: 2.7}
  - {name: cyl_09_08, cylinder: [0.136, 1.0], x: 6.3, y: 2.7}
  - {name: cyl_09_09, cylinder: [0.121, 1.0], x: 6.9, y: 2.7}
  - {name: cyl_09_10, cylinder: [0.074, 1.0], x: 7.5, y: 2.7}
  - {name: cyl_09_11, cylinder: [0.071, 1.0], x: 8.1, y: 2.7}
  - {name: cyl_09_12, cylinder: [0.148, 1.0], x: 8.7, y: 2.7}
