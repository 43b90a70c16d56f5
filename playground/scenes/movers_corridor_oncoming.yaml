# Paper situation C's corridor (2.3 m between the walls, obstacle 1 and obstacle 2 as in the paper) with a
# person walking towards the robot along the corridor's left half, from beyond the goal, at 1.0 m/s.
# Sweep its speed: playground sweep playground/scenes/movers_corridor_oncoming.yaml --grid movers.0.speed=0.5,1.0,1.5
# expect collided: at 1.0 m/s the person, stepping back into the corridor's left half behind obstacle 2, walks into the
# robot while it turns at obstacle 1 (collided_by_mover: true); at 0.5 m/s footprint and by_height reach the
# goal (README.md, "People who walk").
expect: collided
name: Movers - corridor, oncoming person
description: paper situation C's corridor; a person walks towards the robot along its left half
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
sim: {dt: 0.05, max_time: 90.0, goal_tolerance: 0.1, seed: 0}
obstacles:
  # the passage: 2.3 m between the walls' inner faces (y = ±1.15)
  - {name: wall_left, box: [14.0, 0.1, 1.5], x: 5.0, y: 1.2}
  - {name: wall_right, box: [14.0, 0.1, 1.5], x: 5.0, y: -1.2}
  # 0.25 m off the right wall: the gap beside it is 1.45 m at both sensor heights
  - {name: obstacle_1, box: [0.5, 0.6, 0.8], x: 3.0, y: -0.6}
  # 0.25 m off the left wall, 0.4 m tall: below the arms' LRF
  - {name: obstacle_2, box: [0.5, 0.6, 0.4], x: 6.5, y: 0.6}
movers:
  # from beyond the goal down the left half of the corridor (stepping around obstacle 2) and out behind the start
  - {name: person, path: [[11.5, 0.75], [7.3, 0.75], [6.6, 0.05], [6.0, 0.05], [5.4, 0.75], [-1.5, 0.75]], speed: 1.0, start_delay: 1.0}
