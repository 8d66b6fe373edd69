# The loop under faults with real processes: an evaluator and the archive SIGKILLed (each service
# its own `dart serve` process), `dart run` SIGKILLed and resumed; `dart run --processes` against
# the embedded run (deterministic mode: the same archive).
dart_test(faults_e2e_test SOURCES faults_e2e_test.cc
  DEPS dart::service_orchestrator dart::archive dart::core dart::dds fmt::fmt
  LABELS "e2e;slow" TIMEOUT 900)
target_compile_definitions(faults_e2e_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(faults_e2e_test dart)
