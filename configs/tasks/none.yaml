# None: plain motion tracking without an object (walks, dances). No box, no expected contacts.
# Goal: the root's final displacement in the heading frame of the first root pose, so that
# curriculum and relabelling also work for locomotion clips.
#
#   axis | meaning                            | range (m)    | bin (m)
#   x    | root displacement, start heading x | [-5.0, 5.0]  | 0.02   (500 bins)
#   y    | root displacement, start heading y | [-5.0, 5.0]  | 0.02   (500 bins)
#
# docs/tasks.md describes every key.
task: none
goal:
  resolution: 0.02
  out_of_range: clamp     # a long walk may end anywhere: bin it at the edge
  x: {min: -5.0, max: 5.0}
  y: {min: -5.0, max: 5.0}
# Options of the trackers for this task's references, over each tracker's defaults (a
# --tracker-config or a pipeline's eval.tracker_options overrides these in turn). Free motions
# (the LAFAN1 walk's windows) are tracked with ten times less weight on the joint accelerations
# (the QP may leave the reference's joint accelerations further to keep its balance; with a box
# the hands' and arms' motion carries the task) and twice the base's angular acceleration: 24 of
# the walk's 27 windows without flight frames tracked to the end against 19 with the defaults
# (docs/control.md, "Every 10 s window").
tracker_options:
  wbc: {weight_joint: 0.001, max_angular_acc: 100}
target:
  # The region a run is meant to cover (coverage counts its bins; the report draws it dashed;
  # docs/curriculum.md). Default: the whole goal space.
  x: {min: -5.0, max: 5.0}
  y: {min: -5.0, max: 5.0}
