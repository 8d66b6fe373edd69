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
  size: [0.32, 0.30, 0.30]  # m, the same box as the other tasks
  mass: 1.0                 # kg, an empty carton: lighter than the carried box
  friction: 0.3             # on the floor: 1-2 m need a launch of 2.4-3.4 m/s (docs/tasks.md)
contacts:
  distance: 0.10          # m: a foot probe (the sole box centre, 9 cm behind the toe that strikes) this close to the box surface in the reference = contact
  pairs:
    - {robot: left_foot, object: box, phase: near}
    - {robot: right_foot, object: box, phase: near}
