# dart launch: the hosts file (configs/hosts/*.yaml: which host runs which of the loop's services),
# the command line of every process on every host, and the launcher that starts them over their
# remote prefix (ssh, ip netns exec), shows their status from dart/status and stops them all.
add_library(dart_service_launch src/hosts_config.cc src/launch_plan.cc src/launcher.cc)
add_library(dart::service_launch ALIAS dart_service_launch)
target_include_directories(dart_service_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_launch PUBLIC dart::dds dart::core dart::service_orchestrator
  PRIVATE dart_warnings fmt::fmt yaml-cpp)
set_target_properties(dart_service_launch PROPERTIES POSITION_INDEPENDENT_CODE ON)
