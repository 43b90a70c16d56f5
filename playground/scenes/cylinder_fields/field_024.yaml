# field_024.yaml: made by playground.batch.cylinder_fields.cylinder_suite (world 24, seed 24, robot 'long':
# fill 0.15, 1 smoothing iterations, passage 1.55 x the robot's width, length_m 9.3), a BARN-style cellular-
# automaton field with a carved passage, checked by the clearance map.
# Do not edit: regenerate with  python -m playground.batch.cylinder_fields
expect: reached
name: cylinder field 024
description: >-
  BARN-style cylinder field, seed 24: 10 x 12 cells of 0.60 m, fill 0.15, 1 smoothing iterations -> 10
  occupied, 5 cylinders (r 0.05-0.15 m, 1.00 m tall) after carving a 1.86 m passage (1.55 x the robot's 1.20
  m); the widest route across the field is 3.78 m wide at its narrowest, the robot needs 1.25 m (r_needed
  0.623 m = half its narrowest width 0.845 m + d_s 0.20 m); robot: long baggage (1.2 m wide at 0.60 m)
robot:
  start: {x: 0.0, y: -0.242, yaw_deg: 0.0}
  goal: {x: 9.6, y: -0.19}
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
  - {name: cyl_06_02, cylinder: [0.107, 1.0], x: 2.7, y: 0.9}
  - {name: cyl_07_01, cylinder: [0.088, 1.0], x: 2.1, y: 1.5}
  - {name: cyl_07_02, cylinder: [0.119, 1.0], x: 2.7, y: 1.5}
  - {name: cyl_09_05, cylinder: [0.062, 1.0], x: 4.5, y: 2.7}
  - {name: cyl_09_06, cylinder: [0.136, 1.0], x: 5.1, y: 2.7}
