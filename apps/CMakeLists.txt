# The `dart` command-line program: main.cc plus one cmd_<name>.cc per subcommand group.
file(GLOB DART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dart/*.cc)
# cli_checks.cc (the exit-code rule) and cmd_deploy.cc are shared with the standalone programs
# dart-deploy and dart-sim-bridge (apps/deploy/): compiled once.
set(DART_CLI_SHARED ${CMAKE_CURRENT_SOURCE_DIR}/dart/cli_checks.cc
                    ${CMAKE_CURRENT_SOURCE_DIR}/dart/cmd_deploy.cc)
list(REMOVE_ITEM DART_CLI_SOURCES ${DART_CLI_SHARED})
add_library(dart_cli_shared OBJECT ${DART_CLI_SHARED})
target_include_directories(dart_cli_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dart)
target_link_libraries(dart_cli_shared PUBLIC CLI11::CLI11 dart::deploy dart::tasks dart::tracking
                                             dart::robot dart::motion dart::core
                                      PRIVATE dart_warnings)
add_executable(dart ${DART_CLI_SOURCES})
target_link_libraries(dart PRIVATE dart_cli_shared)
target_include_directories(dart PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dart PRIVATE dart_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# Every library and service library the CLI fronts.
foreach(lib core robot motion sim tracking dds tasks fitness render feasibility filter seeds generator
            generator_eval curriculum archive report deploy policy policy_train policy_export)
  if(TARGET dart_${lib})
    target_link_libraries(dart PRIVATE dart::${lib})
  endif()
endforeach()
file(GLOB service_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/services/*)
foreach(dir ${service_dirs})
  get_filename_component(service ${dir} NAME)
  if(TARGET dart_service_${service})
    target_link_libraries(dart PRIVATE dart::service_${service})
  endif()
endforeach()
# `dart seeds panel` draws its picture with OpenCV (core and imgproc come with dart::render).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(dart PRIVATE opencv_imgcodecs)
set_target_properties(dart PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# dart-deploy, dart-sim-bridge: `dart deploy` / `dart sim-bridge` as programs of their own.
foreach(tool deploy sim-bridge)
  string(REPLACE "-" "_" source ${tool})
  add_executable(dart-${tool} deploy/dart_${source}.cc)
  target_link_libraries(dart-${tool} PRIVATE dart_cli_shared dart_warnings)
  set_target_properties(dart-${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
