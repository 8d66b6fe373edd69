# The Table II protocol library on the shared demo: variants, goal sets, quality measures, the physics
# of a clip, and a whole protocol with a tiny network (seconds).
dart_test(generator_eval_test
  SOURCES goals_test.cc protocol_test.cc quality_test.cc
  DEPS dart::generator_eval dart::generator dart::tasks dart::motion dart::robot dart::core
       nlohmann_json::nlohmann_json)
