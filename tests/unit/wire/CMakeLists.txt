dart_test(wire_test SOURCES clip_message_test.cc result_message_test.cc DEPS dart::wire dart::dds
  TIMEOUT 120)
