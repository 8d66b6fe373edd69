# The largest payloads of the loop between real processes over the loopback profile: the longest
# clip as an EvalJob and back inside an EvalResult (a `dart serve echo` process), the paper's
# full-size generator checkpoint inside a ModelUpdate to a `dart serve generator` process.
dart_test(large_payload_test SOURCES large_payload_test.cc
  DEPS dart::service_orchestrator dart::generator dart::robot dart::tasks dart::wire dart::dds
       dart::core fmt::fmt
  LABELS integration TIMEOUT 300)
target_compile_definitions(large_payload_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(large_payload_test dart)
