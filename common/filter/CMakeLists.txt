# dart::filter: the dynamics filter (reference correction). Cleans a kinematic reference's foot
# contacts, moves its ZMP into the support polygon by iterated ZMP preview control on the CoM and
# whole-body IK, and puts the holding hands on the box faces (docs/filter.md).
dart_library(filter
  SOURCES src/filter_options.cc src/contact_schedule.cc src/dynamics_filter.cc
  DEPS dart::core dart::robot dart::motion dart::tasks dart::feasibility dart::balance
       dart::kinematics Eigen3::Eigen mujoco::mujoco nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
