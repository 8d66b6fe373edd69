dart_test(policy_test SOURCES policy_test.cc
  DEPS dart::policy dart::tracking dart::motion dart::sim dart::robot)
target_include_directories(policy_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/tracking)
