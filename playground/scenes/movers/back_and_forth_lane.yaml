# a person paces back and forth along the corridor's left side, beside the robot's way.
# expect reached: the pacer keeps to its lane 1.2 m left of the line; the robot's 0.6 m half-width at the arms plus
# d_s leaves it room: it drives straight to the goal (min clearance 0.38 m in every model mode).
expect: reached
name: 'movers: a person pacing beside the way'
description: a person walks back and forth along the left of the corridor at 0.9 m/s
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
  - {name: pacer, path: [[1.0, 1.2], [7.0, 1.2]], speed: 0.9, mode: back_and_forth}
