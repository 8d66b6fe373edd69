dart_test(curriculum_test
  SOURCES distance_field_test.cc curriculum_test.cc
  DEPS dart::curriculum dart::tasks dart::core)
