# deploy -> sim-bridge over real Fast DDS, the MuJoCo G1 in real time: alone on the machine.
dart_test(deploy_sim_test SOURCES deploy_sim_test.cc
  DEPS dart::deploy dart::seeds dart::tracking dart::tasks dart::fitness dart::sim
  LABELS integration RUN_SERIAL TIMEOUT 120)
