dart_test(kinematics_test
  SOURCES whole_body_ik_test.cc clip_ik_test.cc
  DEPS dart::kinematics dart::robot dart::motion dart::core)
