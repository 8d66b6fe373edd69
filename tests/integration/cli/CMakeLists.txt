# The exit-code rule of every `dart` command (docs/architecture.md) and the checks of numeric
# flags: the real binary as a process, and the rule itself (apps/dart/cli_checks.cc) in-process.
dart_test(cli_test
  SOURCES cli_test.cc ${CMAKE_SOURCE_DIR}/apps/dart/cli_checks.cc
  DEPS dart::core CLI11::CLI11 fmt::fmt
  LABELS integration
  TIMEOUT 300)
target_include_directories(cli_test PRIVATE ${CMAKE_SOURCE_DIR}/apps/dart)
target_compile_definitions(cli_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(cli_test dart)
