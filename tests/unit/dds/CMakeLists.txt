dart_test(dds_test SOURCES discovery_test.cc idl_types_test.cc initial_peers_test.cc pubsub_test.cc
  service_test.cc
  security_test.cc statistics_test.cc
  DEPS dart::dds dart::idl_deploy
  TIMEOUT 120)
