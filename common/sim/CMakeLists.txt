# dart::sim: the MuJoCo scene (G1 + optional box), state from a clip frame, PD actuation at the
# physics rate, contact queries and fall detection relative to a reference.
dart_library(sim
  SOURCES src/sim_error.cc src/scene.cc src/pd_control.cc src/contacts.cc src/fall_detector.cc
  DEPS dart::core dart::robot dart::motion mujoco::mujoco Eigen3::Eigen)
