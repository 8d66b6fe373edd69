# dart::robot: the G1 description (MJCF in configs/robots/), its joint table, and the check of the
# model against Unitree's URDF.
dart_library(robot
  SOURCES src/mjcf_custom.cc src/joint_table.cc src/joint_table_report.cc src/robot_model.cc
          src/urdf_compare.cc
  DEPS dart::core mujoco::mujoco Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${urdfdom_LIBRARIES})
target_include_directories(dart_robot PRIVATE ${urdfdom_INCLUDE_DIRS})
