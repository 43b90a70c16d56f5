# a person crosses the way slowly (0.5 m/s) well ahead of the robot.
# expect collided: even at 0.5 m/s, a person pacing back and forth across the way walks into the robot: the robot
# waits and edges aside in front of the crossing line, the person turns back at the wall and comes into its
# baggage from the side (collided_by_mover: true, all three model modes). A reactive method has no idea of a
# crossing's period.
expect: collided
name: 'movers: a slow person crossing ahead'
description: a person crosses the corridor at 0.5 m/s, 4 m ahead, as the robot comes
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
  - {name: person, path: [[4.0, 1.45], [4.0, -1.45]], speed: 0.5, mode: back_and_forth}
