# A corridor 3.6 m wide without obstacles; two people walk side by side (0.7 m between their centres)
# towards the robot at 0.8 m/s along the corridor's centre line. Beside them 1.15 m is left at each wall.
# expect collided: the two people fill the middle of the corridor; the robot stops in front of them (v = 0: the gaps
# of 1.15 m beside them are narrower than the robot and 2 d_s) and they walk into it (collided_by_mover: true).
expect: collided
name: Movers - two people side by side, oncoming
description: two people side by side walk towards the robot in a 3.6 m corridor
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
  - {name: wall_left, box: [16.0, 0.1, 1.5], x: 5.0, y: 1.85}
  - {name: wall_right, box: [16.0, 0.1, 1.5], x: 5.0, y: -1.85}
movers:
  - {name: left_person, path: [[12.0, 0.35], [-2.0, 0.35]], speed: 0.8}
  - {name: right_person, path: [[12.0, -0.35], [-2.0, -0.35]], speed: 0.8}
