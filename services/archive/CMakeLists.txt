# The archive service: the run's archive and curricula on the topics (results in, acks, goal
# batches and stats out; the orchestrator's resume state kept; the report rebuilt).
add_library(dart_service_archive src/archive_keeper.cc src/archive_service.cc)
add_library(dart::service_archive ALIAS dart_service_archive)
target_include_directories(dart_service_archive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_archive
  PUBLIC dart::dds dart::wire dart::archive dart::curriculum dart::tasks
  PRIVATE dart_warnings dart::report dart::fitness fmt::fmt)
set_target_properties(dart_service_archive PROPERTIES POSITION_INDEPENDENT_CODE ON)
