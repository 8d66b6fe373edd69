dart_test(robot_test
  SOURCES robot_model_test.cc scene_include_test.cc standing_test.cc urdf_compare_test.cc
  DEPS dart::robot nlohmann_json::nlohmann_json)
