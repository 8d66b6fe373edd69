# dart::seeds: kinematic authoring of the seed demonstrations of every task (push, kick, hand-off,
# pick-and-place): a keyframe script per task, a footstep gait with ZMP preview control, whole-body
# IK per frame, the dynamics filter, the checks of `dart seeds check` and the panel of `dart seeds
# panel` (seeds for a grid of goals, tracked and scored; docs/seeds.md).
dart_library(seeds
  SOURCES src/seed_options.cc src/seed_maker.cc src/seed_check.cc src/seed_set.cc
          src/seed_scripts.cc src/script.cc src/gait.cc src/scripts/push_script.cc
          src/scripts/kick_script.cc src/scripts/pick_place_script.cc
          src/scripts/handoff_script.cc src/seed_panel.cc
  DEPS dart::core dart::robot dart::motion dart::tasks dart::feasibility dart::kinematics
       dart::filter dart::tracking dart::fitness Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS dart::balance fmt::fmt mujoco::mujoco)
