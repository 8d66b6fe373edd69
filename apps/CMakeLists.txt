# The `dart` command-line program: main.cc plus one cmd_<name>.cc per subcommand group.
file(GLOB DART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dart/*.cc)
add_executable(dart ${DART_CLI_SOURCES})
target_include_directories(dart PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dart PRIVATE dart_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# Every library and service library the CLI fronts.
foreach(lib core robot motion sim tracking dds tasks fitness render feasibility filter seeds generator
            generator_eval curriculum archive report deploy)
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
