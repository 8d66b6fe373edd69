# `dart launch` on this host (a hosts file with one host, no remote prefix): the processes come
# up and every one of them stops on SIGINT (Ctrl-C).
dart_test(launch_integration_test SOURCES launch_integration_test.cc
  DEPS dart::core dart::dds fmt::fmt LABELS integration TIMEOUT 180)
target_compile_definitions(launch_integration_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(launch_integration_test dart)
