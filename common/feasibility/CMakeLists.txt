# dart::feasibility: a cheap, deterministic (no simulation) physical-feasibility score of a
# kinematic reference clip (docs/feasibility.md).
dart_library(feasibility
  SOURCES src/nnls.cc src/contact_wrench.cc src/clip_feasibility.cc src/feasibility_report.cc
  DEPS dart::core dart::robot dart::motion dart::tasks Eigen3::Eigen mujoco::mujoco
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
