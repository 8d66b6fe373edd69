# The generator service: the current generator checkpoint, goal batches in, candidate
# references out (dart serve generator, or embedded in dart run).
add_library(dart_service_generator src/generator_service.cc)
add_library(dart::service_generator ALIAS dart_service_generator)
target_include_directories(dart_service_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_generator
  PUBLIC dart::dds dart::wire dart::generator dart::tasks
  PRIVATE dart_warnings fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(dart_service_generator PROPERTIES POSITION_INDEPENDENT_CODE ON)
