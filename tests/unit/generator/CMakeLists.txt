dart_test(generator_test
  SOURCES tokens_test.cc generator_test.cc ablation_test.cc schedule_test.cc threads_test.cc
  DEPS dart::generator dart::tasks dart::motion dart::robot dart::core)

# The `dart` binary end to end (train -> generate -> attention) with a tiny network.
dart_test(generator_cli_test SOURCES generator_cli_test.cc DEPS dart::motion dart::core)
target_compile_definitions(generator_cli_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(generator_cli_test dart)
