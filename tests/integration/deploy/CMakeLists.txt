# deploy -> sim-bridge over real Fast DDS, the MuJoCo G1 in real time: alone on the machine.
dart_test(deploy_sim_test SOURCES deploy_sim_test.cc
  DEPS dart::deploy dart::seeds dart::tracking dart::tasks dart::fitness dart::sim dart::policy
       dart::policy_train
  LABELS integration RUN_SERIAL TIMEOUT 120)
target_include_directories(deploy_sim_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/tracking)
