dart_test(sim_test
  SOURCES scene_test.cc pd_control_test.cc contacts_test.cc fall_detector_test.cc
  DEPS dart::sim dart::motion dart::core)
