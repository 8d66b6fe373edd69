# The main job end to end: the real `dart run` binary on the default pipeline config.
dart_test(run_e2e_test SOURCES run_e2e_test.cc DEPS dart::core nlohmann_json::nlohmann_json
  LABELS e2e TIMEOUT 300)
target_compile_definitions(run_e2e_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(run_e2e_test dart)
