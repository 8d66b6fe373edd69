# dart::fitness: the fitness product that scores a tracked rollout against its reference
# (docs/fitness.md): Gaussian tracking terms, the contact indicator and the zero gate.
dart_library(fitness
  SOURCES src/fitness_options.cc src/fitness_result.cc src/fitness_function.cc
  DEPS dart::core dart::motion dart::robot Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt mujoco::mujoco dart::tasks)
