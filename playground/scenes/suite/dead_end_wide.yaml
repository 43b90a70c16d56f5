# Family dead_end: 2.80 m corridor closed 2.0 m ahead, goal behind the wall: stops in front of the wall (a
# local method cannot plan around it).
# Robot: short baggage (0.8 m wide at 0.60 m), by_height model.
expect: not_reached
name: dead end 2 m ahead, short baggage
description: >-
  2.80 m corridor closed 2.0 m ahead, goal behind the wall: stops in front of the wall (a local method cannot
  plan around it)
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 0.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 0.75, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 25.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [3.5, 0.1, 1.5], x: 0.25, y: 1.45}
  - {name: wall_right, box: [3.5, 0.1, 1.5], x: 0.25, y: -1.45}
  - {name: end_wall, box: [0.15, 3.0, 1.5], x: 2.075, y: 0.0}
