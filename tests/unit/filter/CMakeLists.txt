dart_test(filter_test
  SOURCES contact_schedule_test.cc dynamics_filter_test.cc
  DEPS dart::filter dart::feasibility dart::kinematics dart::motion dart::robot dart::core)
