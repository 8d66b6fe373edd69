# `dart tracker train` end to end: the real binary, its checkpoint and CSV, resumed.
dart_test(tracker_train_e2e_test SOURCES tracker_train_e2e_test.cc
  DEPS dart::core LABELS e2e TIMEOUT 300)
target_compile_definitions(tracker_train_e2e_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(tracker_train_e2e_test dart)
