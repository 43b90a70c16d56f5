# Family clutter: 4.2 m room with 3 boxes (1 low, under the arms); tall ones keep out of a 2.0 m lane to the
# goal.
# Robot: long baggage (1.2 m wide at 0.60 m), by_height model.
expect: reached
name: clutter B
description: 4.2 m room with 3 boxes (1 low, under the arms); tall ones keep out of a 2.0 m lane to the goal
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
  - {name: wall_left, box: [10.0, 0.1, 1.5], x: 3.5, y: 2.15}
  - {name: wall_right, box: [10.0, 0.1, 1.5], x: 3.5, y: -2.15}
  - {name: tall_1, box: [0.46, 0.36, 0.9], x: 5.48, y: 1.57}
  - {name: tall_2, box: [0.47, 0.46, 1.0], x: 1.7, y: -1.59}
  - {name: low_3, box: [0.36, 0.69, 0.25], x: 4.07, y: -1.07}
