# `dart launch` on this host (a hosts file with one host, no remote prefix): the processes come
# up and every one of them stops on SIGINT (Ctrl-C).
dart_test(launch_integration_test SOURCES launch_integration_test.cc
  DEPS dart::core dart::dds fmt::fmt LABELS integration TIMEOUT 180)
target_compile_definitions(launch_integration_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(launch_integration_test dart)
# The loop under DDS Security (profile secure, an identity per service from the hosts file), with
# an outsider without credentials on the same domain and Discovery Server.
dart_test(launch_secure_test SOURCES launch_secure_test.cc
  DEPS dart::archive dart::core dart::dds fmt::fmt LABELS integration TIMEOUT 300)
target_compile_definitions(launch_secure_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(launch_secure_test dart)
