# Family narrow: 2.60 m corridor narrowing to 1.40 m over 2.0 m; the short baggage fits.
# Robot: short baggage (0.8 m wide at 0.60 m), by_height model.
expect: reached
name: narrow 1.40 m, short baggage
description: 2.60 m corridor narrowing to 1.40 m over 2.0 m; the short baggage fits
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
  body: {radius: 0.3, height: 1.2}
  arms: {angle_deg: 0.0, length: 0.35, shoulder_y: 0.22, height: 0.6, thickness: 0.06}
  baggage: {length: 0.75, depth: 0.2, z_min: 0.5, z_max: 0.75}
  limits: {v_max: 0.5, v_min: 0.0, omega_max: 1.0, omega_min: 0.0}
sensors:
  - {name: base, height: 0.23, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
  - {name: arms, height: 0.6, range: 4.0, fov_deg: 240, resolution_deg: 0.5, noise_std: 0.0}
controller: {model: by_height, d_s: 0.2, d_r: 0.2}
sim: {dt: 0.05, max_time: 40.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  - {name: wall_left, box: [9.0, 0.1, 1.5], x: 3.0, y: 1.35}
  - {name: wall_right, box: [9.0, 0.1, 1.5], x: 3.0, y: -1.35}
  - {name: narrow_left, box: [2.0, 0.6, 1.5], x: 3.0, y: 1.0}
  - {name: narrow_right, box: [2.0, 0.6, 1.5], x: 3.0, y: -1.0}
