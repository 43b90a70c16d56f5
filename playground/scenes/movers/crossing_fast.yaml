# a person crosses the way briskly (1.4 m/s) just in front of the robot.
# expect collided: the person crosses 3 m ahead at 1.4 m/s and back again; the robot swerves away from where it sees
# the person (phi_out -120 deg at the end) but a person coming back at almost three times its speed walks
# into its baggage (collided_by_mover: true) in every model mode. The reactive method only sees where people
# are, not where they go.
expect: collided
name: 'movers: a fast person crossing ahead'
description: a person crosses the corridor at 1.4 m/s, 3 m ahead, as the robot arrives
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
  - {name: person, path: [[3.0, 1.45], [3.0, -1.45]], speed: 1.4, mode: back_and_forth, start_delay: 2.0}
