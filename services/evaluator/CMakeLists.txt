# The evaluator service: worker threads that track and score the jobs addressed to it
# (dart serve evaluator --workers N, or embedded in dart run).
add_library(dart_service_evaluator src/job_evaluation.cc src/evaluator_service.cc)
add_library(dart::service_evaluator ALIAS dart_service_evaluator)
target_include_directories(dart_service_evaluator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_evaluator
  PUBLIC dart::dds dart::wire dart::tracking dart::fitness dart::robot dart::tasks
  PRIVATE dart_warnings dart::archive dart::policy fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(dart_service_evaluator PROPERTIES POSITION_INDEPENDENT_CODE ON)
