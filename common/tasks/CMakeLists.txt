# dart::tasks: push, kick, hand-off, pick-and-place and none: goal spaces and bins, expected
# contacts, achieved-goal metrics, read from configs/tasks/*.yaml.
dart_library(tasks
  SOURCES src/bin_grid.cc src/contact_pairs.cc src/task.cc src/task_spec.cc src/task_registry.cc
          src/push_task.cc src/kick_task.cc src/handoff_task.cc src/pick_place_task.cc
          src/none_task.cc
  DEPS dart::core dart::motion Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
