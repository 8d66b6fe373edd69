# dart::tracking: the Tracker interface, its explicit registry, the trackers, and the rollout
# engine that runs a tracker on a reference in the scene. The `policy` tracker runs dart::policy.
dart_library(tracking
  SOURCES src/tracker.cc src/playback_tracker.cc src/rollout.cc src/evaluation.cc
          src/wbc_tracker.cc src/policy_tracker.cc
  DEPS dart::core dart::robot dart::motion dart::sim dart::tasks dart::fitness dart::control
       dart::feasibility dart::kinematics dart::filter dart::policy
       nlohmann_json::nlohmann_json)
