dart_library(motion
  SOURCES src/npz.cc src/clip.cc src/clip_io.cc src/finite_difference.cc src/resample.cc
          src/forward_kinematics.cc src/clip_stats.cc src/features.cc src/object_metadata.cc src/mirror.cc src/smooth.cc
          src/ground.cc
  DEPS dart::core dart::robot Eigen3::Eigen mujoco::mujoco
  PRIVATE_DEPS PkgConfig::LIBZIP nlohmann_json::nlohmann_json fmt::fmt)
