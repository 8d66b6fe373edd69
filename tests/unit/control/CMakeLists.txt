dart_test(control_test
  SOURCES contact_solver_test.cc whole_body_controller_test.cc
  DEPS dart::control dart::sim dart::robot dart::core)
