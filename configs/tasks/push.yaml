# Push: the robot pushes the box across the floor with its hands, without a grasp.
# Goal: where the box comes to rest, in the world frame (paper, task table).
#
#   axis | meaning              | range (m)     | bin (m)
#   x    | final box x in world | [-0.5, 2.5]   | 0.02   (150 bins)
#   y    | final box y in world | [-1.8, 1.2]   | 0.02   (150 bins)
#
# docs/tasks.md describes every key.
task: push
goal:
  resolution: 0.02        # m, default of every axis (paper: 0.02 m)
  out_of_range: reject    # reject | clamp: what binning does with a goal outside the ranges
  x: {min: -0.5, max: 2.5}
  y: {min: -1.8, max: 1.2}
target:
  # The region a run is meant to cover (coverage counts its bins; the report draws it dashed;
  # docs/curriculum.md). Default: the whole goal space.
  x: {min: -0.5, max: 2.5}
  y: {min: -1.8, max: 1.2}
seed:
  # The seed demonstrations push the box 1-2 m from where it starts (the scene's box start).
  goal_distance: {min: 1.0, max: 2.0}  # m, |goal - origin|
  origin: [0.5, 0.0]
box:
  size: [0.32, 0.30, 0.30]  # m, full extent; fits between the G1's hands
  mass: 2.0                 # kg
  friction: 0.8
# Options of the trackers for this task's references, over each tracker's defaults (a
# --tracker-config or a pipeline's eval.tracker_options overrides these in turn): the pushes are
# tracked with the measured hand-box contact forces as the hands' loads (the model of a gripped
# box knows no push force) and the palms pressed towards where the reference has the box
# (`hand_anchor: path`: a box that lags its path is pushed on; docs/control.md, docs/seeds.md).
tracker_options:
  wbc: {hand_forces: measured, hand_anchor: path}
contacts:
  distance: 0.05          # m: a hand probe this close to the box surface in the reference = contact
  pairs:
    - {robot: left_hand, object: box, phase: near}
    - {robot: right_hand, object: box, phase: near}
