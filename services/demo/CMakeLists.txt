# Stand-in services that exercise the bus with real IDL types (dart serve heartbeat|echo|probe):
# the integration tests run them as real processes.
add_library(dart_service_demo src/demo_services.cc)
add_library(dart::service_demo ALIAS dart_service_demo)
target_include_directories(dart_service_demo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_demo PUBLIC dart::dds dart::wire PRIVATE dart_warnings)
set_target_properties(dart_service_demo PROPERTIES POSITION_INDEPENDENT_CODE ON)
