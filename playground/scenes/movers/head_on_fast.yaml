# a person walks straight at the robot along its line at 1.5 m/s in a corridor 1.8 m wide: the robot
# drives at most 0.5 m/s, so it can neither step aside (the corridor is too narrow for the person and the
# robot abreast) nor back away fast enough.
# expect collided: WHAT THE REACTIVE METHOD CANNOT AVOID. The runner comes at 1.5 m/s, three times the robot's
# top speed; the 1.8 m corridor leaves no room to step aside and the robot cannot back away faster than the
# runner comes: it stops (v = 0) and the runner walks into its baggage. The collision is the runner's
# (collided_by_mover: true), in every model mode; tests/test_mover_scenes.py checks that.
expect: collided
name: 'movers: a fast person head-on in a narrow corridor'
description: a person walks into the robot at 1.5 m/s (three times its top speed) in a 1.8 m corridor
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
  - {name: wall_left, box: [12.0, 0.1, 1.5], x: 4.0, y: 0.95}
  - {name: wall_right, box: [12.0, 0.1, 1.5], x: 4.0, y: -0.95}
movers:
  - {name: runner, path: [[9.0, 0.0], [-3.0, 0.0]], speed: 1.5}
