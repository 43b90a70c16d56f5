# a person who stands still in the middle of the way is an obstacle like any other to the LRFs.
# expect not_reached: a person standing on the line to the goal is an obstacle like any other, but exactly on the
# line: the robot stops 1.4 m in front of it and dithers from side to side (a local minimum of the potential
# method, as suite/gap_144_wide_block) until max_time, without touching it (min clearance 0.71 m).
expect: not_reached
name: 'movers: a person standing in the way'
description: a person stands on the line to the goal in a 3.5 m corridor
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 8.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 50.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [12.0, 0.1, 1.5], x: 4.0, y: 1.8}
  - {name: wall_right, box: [12.0, 0.1, 1.5], x: 4.0, y: -1.8}
movers:
  - {name: person, path: [[4.0, 0.0]], speed: 1.0}
