# A doorway 2.0 m wide in a wall across the way (x = 3.5); a person walks across the room beyond it, along
# the wall, and passes in front of the doorway just as the robot (0.5 m/s) arrives there.
# expect reached: the person crosses the doorway as the robot nears it; the robot keeps 0.26 m from it at the
# closest (0.38 m with the circle model) and goes through to the goal.
expect: reached
name: Movers - doorway, a person crossing
description: a person walks past a 2.0 m doorway, on its far side, as the robot arrives
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 7.0, y: 0.0}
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
  # the wall across the way, its doorway from y = -1.0 to y = 1.0
  - {name: wall_upper, box: [0.2, 3.0, 1.5], x: 3.5, y: 2.5}
  - {name: wall_lower, box: [0.2, 3.0, 1.5], x: 3.5, y: -2.5}
movers:
  # 0.7 m beyond the wall, from the upper side to the lower: at y = 0 after 4 + 3 = 7 s
  - {name: person, path: [[4.2, 3.0], [4.2, -4.0]], speed: 1.0, start_delay: 4.0}
