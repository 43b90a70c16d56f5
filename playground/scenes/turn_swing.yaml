# Turning must be safe too (docs/method.md §7.4): the goal is behind the robot on its left, so the goal PMF turns it
# counter-clockwise at once, and that turn would swing the left end of its long baggage into the box beside
# it (with controller.turn_horizon=0 it does, after 1.3 s). The turning limit scales the rotation down until
# the swept model keeps d_s from what the arms' LRF sees, and the robot gets round the box.
name: Turn swing
description: the turning limit keeps the baggage off a box beside it
expect: reached
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: -3.0, y: 3.0}
  arms: {angle_deg: 20.0}
  baggage: {length: 1.15}
controller: {model: by_height}
sim: {max_time: 60.0}
obstacles:
  - {name: box_left, box: [0.3, 0.2, 1.0], x: -0.1, y: 0.85}
