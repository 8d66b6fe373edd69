# Hand-off: the robot lifts the box and presents it at a target height and distance.
# Goal at the hand-off moment (paper, task table):
#
#   axis     | meaning                                       | range (m)     | bin (m)
#   height   | box centre height above the floor             | [0.70, 1.30]  | 0.02  (30 bins)
#   distance | horizontal distance root (pelvis) -> box      | [0.25, 0.55]  | 0.02  (15 bins)
#
# docs/tasks.md describes every key.
task: handoff
goal:
  resolution: 0.02
  out_of_range: reject
  height: {min: 0.7, max: 1.3}
  distance: {min: 0.25, max: 0.55}
target:
  # The region a run is meant to cover (coverage counts its bins; the report draws it dashed;
  # docs/curriculum.md). Default: the whole goal space.
  height: {min: 0.7, max: 1.3}
  distance: {min: 0.25, max: 0.55}
seed:
  # The paper seeds hand-off with 2 demonstrations; their goals lie in the middle of the space.
  height: {min: 0.9, max: 1.1}
  distance: {min: 0.3, max: 0.45}
handoff:
  moment: end             # end: the last frame | release: the last frame a hand touches the box
box:
  size: [0.32, 0.30, 0.30]
  mass: 2.0
  friction: 0.8
contacts:
  distance: 0.05
  airborne_margin: 0.03   # m above the box's start height: the box counts as lifted
  pairs:
    - {robot: left_hand, object: box, phase: airborne}
    - {robot: right_hand, object: box, phase: airborne}
