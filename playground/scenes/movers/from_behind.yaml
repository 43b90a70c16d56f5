# a person walks up behind the robot on its line at 1.2 m/s, in the LRFs' blind spot (they see 240
# degrees): nothing of the person is seen until it is at the robot.
# expect collided: the walker comes up on the robot's line at 1.2 m/s from behind, in the LRFs' blind spot (240 deg
# field of view): the robot never sees it and drives on at 0.5 m/s until the walker walks into its body
# (collided_by_mover: true).
expect: collided
name: 'movers: a person walking into the robot from behind'
description: a person at 1.2 m/s catches up with the robot from behind, on its line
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
  - {name: walker, path: [[-3.0, 0.0], [11.0, 0.0]], speed: 1.2}
