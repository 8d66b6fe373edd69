# Multi-process tests over real DDS: the dart binary as separate processes on their own domain.
dart_test(dds_integration_test SOURCES two_process_test.cc
  DEPS dart::dds nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
target_compile_definitions(dds_integration_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(dds_integration_test dart)
