# Kick: the robot kicks the box along the floor with a foot.
# Goal: where the box comes to rest, in the world frame (paper, task table; same axes as push).
#
#   axis | meaning              | range (m)     | bin (m)
#   x    | final box x in world | [-0.5, 2.5]   | 0.02   (150 bins)
#   y    | final box y in world | [-1.8, 1.2]   | 0.02   (150 bins)
#
# docs/tasks.md describes every key.
task: kick
goal:
  resolution: 0.02
  out_of_range: reject
  x: {min: -0.5, max: 2.5}
  y: {min: -1.8, max: 1.2}
target:
  # The region a run is meant to cover (coverage counts its bins; the report draws it dashed;
  # docs/curriculum.md). Default: the whole goal space.
  x: {min: -0.5, max: 2.5}
  y: {min: -1.8, max: 1.2}
seed:
  # The seed demonstrations kick the box 1-2 m from where it starts (the scene's box start).
  goal_distance: {min: 1.0, max: 2.0}  # m, |goal - origin|
  origin: [0.5, 0.0]
box:
  size: [0.32, 0.30, 0.30]
  mass: 2.0
  friction: 0.8
contacts:
  distance: 0.05          # m: a foot probe this close to the box surface in the reference = contact
  pairs:
    - {robot: left_foot, object: box, phase: near}
    - {robot: right_foot, object: box, phase: near}
