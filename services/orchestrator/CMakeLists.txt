# The orchestrator service (Algorithm 1 with the dispatcher), the loop's typed configuration and
# the registry that builds every service of the loop from it.
add_library(dart_service_orchestrator src/pipeline_options.cc src/run_state.cc
  src/orchestrator_service.cc src/orchestrator_steps.cc src/seed_jobs.cc src/pipeline_services.cc src/pipeline_watch.cc src/pipeline_run.cc)
add_library(dart::service_orchestrator ALIAS dart_service_orchestrator)
target_include_directories(dart_service_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_orchestrator
  PUBLIC dart::dds dart::dispatch dart::wire dart::generator dart::motion
         dart::service_archive dart::service_trainer dart::service_generator
         dart::service_evaluator
  PRIVATE dart_warnings dart::archive dart::report dart::seeds dart::robot dart::tasks
          dart::tracking
          dart::fitness fmt::fmt yaml-cpp nlohmann_json::nlohmann_json)
set_target_properties(dart_service_orchestrator PROPERTIES POSITION_INDEPENDENT_CODE ON)
