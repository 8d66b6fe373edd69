# The monitor service: watches dart/status and the DDS graph (dart monitor, dart serve monitor).
add_library(dart_service_monitor src/graph_monitor.cc src/monitor_service.cc)
add_library(dart::service_monitor ALIAS dart_service_monitor)
target_include_directories(dart_service_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_monitor PUBLIC dart::dds nlohmann_json::nlohmann_json
  PRIVATE dart_warnings)
set_target_properties(dart_service_monitor PROPERTIES POSITION_INDEPENDENT_CODE ON)
