# Family clutter: 4.0 m room with 3 boxes (2 low, under the arms); tall ones keep out of a 1.9 m lane to the
# goal.
# Robot: long baggage (1.2 m wide at 0.60 m), by_height model.
expect: reached
name: clutter A
description: 4.0 m room with 3 boxes (2 low, under the arms); tall ones keep out of a 1.9 m lane to the goal
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 7.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 45.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [10.0, 0.1, 1.5], x: 3.5, y: 2.05}
  - {name: wall_right, box: [10.0, 0.1, 1.5], x: 3.5, y: -2.05}
  - {name: low_1, box: [0.35, 0.5, 0.4], x: 3.66, y: -1.12}
  - {name: tall_2, box: [0.52, 0.42, 1.0], x: 1.88, y: 1.59}
  - {name: low_3, box: [0.48, 0.34, 0.4], x: 5.48, y: 0.9}
