dart_test(policy_train_test SOURCES dagger_test.cc ppo_test.cc start_sampler_test.cc
  DEPS dart::policy_train dart::policy dart::tracking dart::motion dart::sim dart::robot
  TIMEOUT 300)
target_include_directories(policy_train_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/tracking)
