# Pick-and-place: the robot grasps the box, carries it and sets it down.
# Goal: the box's displacement (final - start position) in the heading frame of the first root
# pose (x forward, y left; paper: "goal displacement (x, y) relative to the robot's starting root
# pose"). The paper's (commented) table gives x [-3.0, 5.0] and y "[4.4, 1.6]", read here as
# [-4.4, 1.6] (a minus sign lost: min must be < max). Configurable.
#
#   axis | meaning                           | range (m)     | bin (m)
#   x    | box displacement, start heading x | [-3.0, 5.0]   | 0.02   (400 bins)
#   y    | box displacement, start heading y | [-4.4, 1.6]   | 0.02   (300 bins)
#
# docs/tasks.md describes every key.
task: pick_place
goal:
  resolution: 0.02
  out_of_range: reject
  x: {min: -3.0, max: 5.0}
  y: {min: -4.4, max: 1.6}
target:
  # The region a run is meant to cover (coverage counts its bins; the report draws it dashed;
  # docs/curriculum.md). Default: the whole goal space.
  x: {min: -3.0, max: 5.0}
  y: {min: -4.4, max: 1.6}
seed:
  # The seed demonstrations place the box 1-2 m away (the shared demo: 1.44 m).
  goal_distance: {min: 1.0, max: 2.0}  # m, |goal - origin|
  origin: [0.0, 0.0]
box:
  size: [0.32, 0.30, 0.30]
  mass: 2.0
  friction: 0.8
contacts:
  distance: 0.05
  airborne_margin: 0.03
  pairs:
    - {robot: left_hand, object: box, phase: airborne}
    - {robot: right_hand, object: box, phase: airborne}
