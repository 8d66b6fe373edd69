dart_test(fitness_test
  SOURCES fitness_function_test.cc fitness_options_test.cc fitness_result_test.cc
  DEPS dart::fitness dart::motion dart::robot dart::core nlohmann_json::nlohmann_json)
