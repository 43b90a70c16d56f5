# Family table (overhang): a 1.2 x 2.0 m table with its top at 0.82 m across the path; the robot fits under
# the top; it drives between the legs (1.90 m apart).
# Robot: a 0.7 m tall body with long baggage, by_height model.
expect: reached
name: 'table: low robot drives under'
description: >-
  a 1.2 x 2.0 m table with its top at 0.82 m across the path; the robot fits under the top; it drives between
  the legs (1.90 m apart)
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 0.7}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 40.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [9.0, 0.1, 1.5], x: 3.0, y: 1.35}
  - {name: wall_right, box: [9.0, 0.1, 1.5], x: 3.0, y: -1.35}
  - {name: leg_1, box: [0.05, 0.05, 0.82], x: 3.575, y: 0.975}
  - {name: leg_2, box: [0.05, 0.05, 0.82], x: 3.575, y: -0.975}
  - {name: leg_3, box: [0.05, 0.05, 0.82], x: 2.425, y: 0.975}
  - {name: leg_4, box: [0.05, 0.05, 0.82], x: 2.425, y: -0.975}
  - {name: table_top, box: [1.2, 2.0, 0.04], x: 3.0, y: 0.0, z_min: 0.82}
