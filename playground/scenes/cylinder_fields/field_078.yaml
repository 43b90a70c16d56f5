# field_078.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 78, seed 78, robot 'long':
# fill 0.35, 1 smoothing iterations, passage 2.00 x the robot's width, length_m 8.3), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 078
description: >-
  BARN-style cylinder field, seed 78: 10 x 10 cells of 0.60 m, fill 0.35, 1 smoothing iterations -> 30
  occupied, 21 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 2.40 m passage (2.00 x the robot's 1.20
  m); the widest route across the field is 2.75 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: -0.466, yaw_deg: 0.0}
  goal: {x: 8.4, y: -0.008}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 43.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [11.0, 0.1, 1.5], x: 4.2, y: 3.05}
  - {name: wall_right, box: [11.0, 0.1, 1.5], x: 4.2, y: -3.05}
  - {name: wall_back, box: [0.1, 6.0, 1.5], x: -1.25, y: 0.0}
  - {name: wall_front, box: [0.1, 6.0, 1.5], x: 9.65, y: 0.0}
  - {name: cyl_00_06, cylinder: [0.124, 1.0], x: 5.1, y: -2.7}
  - {name: cyl_00_07, cylinder: [0.115, 1.0], x: 5.7, y: -2.7}
  - {name: cyl_00_08, cylinder: [0.064, 1.0], x: 6.3, y: -2.7}
  - {name: cyl_01_07, cylinder: [0.074, 1.0], x: 5.7, y: -2.1}
  - {name: cyl_02_08, cylinder: [0.103, 1.0], x: 6.3, y: -1.5}
  - {name: cyl_07_04, cylinder: [0.109, 1.0], x: 3.9, y: 1.5}
  - {name: cyl_07_05, cylinder: [0.114, 1.0], x: 4.5, y: 1.5}
  - {name: cyl_07_07, cylinder: [0.146, 1.0], x: 5.7, y: 1.5}
  - {name: cyl_07_08, cylinder: [0.071, 1.0], x: 6.3, y: 1.5}
  - {name: cyl_07_09, cylinder: [0.109, 1.0], x: 6.9, y: 1.5}
  - {name: cyl_08_03, cylinder: [0.146, 1.0], x: 3.3, y: 2.1}
  - {name: cyl_08_04, cylinder: [0.147, 1.0], x: 3.9, y: 2.1}
  - {name: cyl_08_06, cylinder: [0.137, 1.0], x: 5.1, y: 2.1}
  - {name: cyl_08_08, cylinder: [0.102, 1.0], x: 6.3, y: 2.1}
  - {name: cyl_09_01, cylinder: [0.09, 1.0], x: 2.1, y: 2.7}
  - {name: cyl_09_02, cylinder: [0.11, 1.0], x: 2.7, y: 2.7}
  - {name: cyl_09_03, cylinder: [0.06, 1.0], x: 3.3, y: 2.7}
  - {name: cyl_09_04, cylinder: [0.084, 1.0], x: 3.9, y: 2.7}
  - {name: cyl_09_05, cylinder: [0.064, 1.0], x: 4.5, y: 2.7}
  - {name: cyl_09_07, cylinder: [0.117, 1.0], x: 5.7, y: 2.7}
  - {name: cyl_09_08, cylinder: [0.108, 1.0], x: 6.3, y: 2.7}
