# a person wanders at random (seeded) in a box across the way.
# expect collided: the seeded random walk (seed 3) turns into the robot's baggage at 9.1 s while the robot is edging
# past it: a random walker changes its heading every 2 s, faster than the robot can get out of its way
# (collided_by_mover: true).
expect: collided
name: 'movers: a wanderer in the way'
description: a seeded random walk at 0.6 m/s in a 2 m x 3 m box across the corridor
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
  - {name: wanderer, region: [3.0, -1.5, 5.0, 1.5], speed: 0.6, seed: 3}
