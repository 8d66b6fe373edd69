# Seed demonstrations: errors, determinism and the kick (fast), and every default seed of every
# task through the checks (slow: ~80 s on 2 cores, one ctest entry per task).
dart_test(seeds_test
  SOURCES seeds_test.cc
  DEPS dart::seeds dart::tasks dart::motion dart::robot dart::core)
dart_test(default_seeds_test
  SOURCES default_seeds_test.cc
  DEPS dart::seeds dart::tasks dart::motion dart::robot dart::feasibility dart::core
  LABELS slow
  TIMEOUT 600)
# The default seeds tracked by the wbc tracker in MuJoCo (slow: ~1 min on 2 cores).
dart_test(seed_tracking_test
  SOURCES seed_tracking_test.cc
  DEPS dart::seeds dart::tracking dart::fitness dart::tasks dart::core
  LABELS slow
  TIMEOUT 900)
# The panel as a library: grids, one kick made, tracked and scored, its picture (~10 s).
dart_test(seed_panel_test
  SOURCES seed_panel_test.cc
  DEPS dart::seeds dart::render dart::tracking dart::fitness dart::tasks dart::robot dart::core)
# `dart seeds panel` as a process: a 4-goal kick grid made and tracked (~15 s), bad grids.
dart_test(seed_panel_cli_test
  SOURCES seed_panel_cli_test.cc
  DEPS dart::motion nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(seed_panel_cli_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(seed_panel_cli_test dart)
