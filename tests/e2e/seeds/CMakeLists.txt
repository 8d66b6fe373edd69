# `dart seeds evaluate` end to end: the real binary on configs/pipeline/seeds.yaml.
dart_test(seeds_evaluate_e2e_test SOURCES seeds_evaluate_e2e_test.cc
  DEPS dart::core nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 300)
target_compile_definitions(seeds_evaluate_e2e_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(seeds_evaluate_e2e_test dart)
