# dart::control: whole-body control of the G1 on MuJoCo's dynamics: the contact-force solver
# (friction pyramids at sole corners, so forces stay in their cones and the centre of pressure
# on the sole) and the whole-body controller that turns a reference state into joint torques
# plus PD (docs/control.md).
dart_library(control
  SOURCES src/contact_solver.cc src/whole_body_controller.cc
  DEPS dart::core dart::robot dart::sim dart::feasibility dart::balance Eigen3::Eigen mujoco::mujoco
  PRIVATE_DEPS fmt::fmt)
