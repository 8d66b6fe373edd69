# The main job end to end: `dart run` on configs/pipeline/ci.yaml (the loop, embedded), checked
# against its archive; and the one-shot baseline (configs/pipeline/baseline_ci.yaml).
dart_test(run_e2e_test SOURCES run_e2e_test.cc
  DEPS dart::archive dart::report dart::tasks dart::curriculum dart::core
       nlohmann_json::nlohmann_json
  LABELS e2e TIMEOUT 900)
target_compile_definitions(run_e2e_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(run_e2e_test dart)
