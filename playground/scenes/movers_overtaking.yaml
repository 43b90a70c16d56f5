# A corridor 3.2 m wide without obstacles; a person comes from behind at 1.2 m/s (the robot drives at most
# 0.5 m/s) and overtakes it on its left, 1.0 m from the corridor's centre line. The LRFs see 240 degrees: the
# person is unseen until it is beside the robot.
# expect reached: the person passes 1.0 m from the line, so 0.18 m clear of the baggage: the robot drives on.
expect: reached
name: Movers - overtaking from behind
description: a person faster than the robot overtakes it on its left, from its blind spot
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 10.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 20.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 1.15, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.60, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2, eta: 0.3, epsilon: 0.5, zeta_deg: 10, influence: 2.0,
             lookahead: 2.0, grid_deg: 1.0}
sim: {dt: 0.05, max_time: 60.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [16.0, 0.1, 1.5], x: 5.0, y: 1.65}
  - {name: wall_right, box: [16.0, 0.1, 1.5], x: 5.0, y: -1.65}
movers:
  - {name: person, path: [[-2.5, 1.0], [12.5, 1.0]], speed: 1.2, start_delay: 0.0}
