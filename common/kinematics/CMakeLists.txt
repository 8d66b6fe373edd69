# dart::kinematics: whole-body inverse kinematics on the G1 (MuJoCo Jacobians, damped least
# squares) and its clip-level use (re-solving a reference frame by frame).
dart_library(kinematics
  SOURCES src/ik_target.cc src/whole_body_ik.cc src/clip_ik.cc
  DEPS dart::core dart::robot dart::motion Eigen3::Eigen mujoco::mujoco
  PRIVATE_DEPS fmt::fmt)
