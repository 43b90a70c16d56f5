# a person walks towards the robot 1.1 m to the side of its line, in the open.
# expect reached: the person passes 1.1 m left of the line, 0.28 m clear of the robot at the closest; the robot
# drives on to the goal in every model mode.
expect: reached
name: 'movers: an oncoming person to the side'
description: a person walks towards the robot at 1.0 m/s, 1.1 m left of its line, no walls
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
obstacles: []
movers:
  - {name: person, path: [[10.0, 1.1], [-3.0, 1.1]], speed: 1.0}
