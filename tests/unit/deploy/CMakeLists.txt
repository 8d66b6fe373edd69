dart_test(deploy_test SOURCES state_machine_test.cc low_cmd_test.cc clip_source_test.cc
  DEPS dart::deploy dart::robot dart::archive)
# Real Fast DDS and a 500 Hz loop: alone on the machine (RUN_SERIAL) so its timing bounds hold.
dart_test(deploy_runner_test SOURCES deploy_runner_test.cc
  DEPS dart::deploy dart::robot dart::dds RUN_SERIAL TIMEOUT 60)
