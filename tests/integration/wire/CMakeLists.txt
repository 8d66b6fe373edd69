# Wire compatibility with unitree_sdk2's middleware: cyclone_g1 (C, Cyclone DDS 0.10, its own IDL
# from facts.md's unitree_hg layout) plays the robot against the real `dart deploy` (Fast DDS).
# Also a standalone project for development:
#   cmake -S tests/integration/wire -B /tmp/wire -G Ninja && ninja -C /tmp/wire
if(NOT DEFINED PROJECT_NAME)
  cmake_minimum_required(VERSION 3.22)
  project(dart_wire LANGUAGES C)
endif()

find_package(CycloneDDS CONFIG QUIET)
if(NOT CycloneDDS_FOUND)
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "wire test: Cyclone DDS not found (apt-get install cyclonedds-dev "
      "cyclonedds-tools, scripts/setup.sh); CI=true may not skip it")
  endif()
  message(STATUS "wire test: Cyclone DDS not found (cyclonedds-dev), skipping tests/integration/wire")
  return()
endif()

# C type support from the IDL, generated into the build folder.
idlc_generate(TARGET wire_unitree_hg_cyclone FILES ${CMAKE_CURRENT_SOURCE_DIR}/unitree_hg_cyclone.idl)

find_package(Threads REQUIRED)
add_executable(cyclone_g1 cyclone_g1.c)
set_target_properties(cyclone_g1 PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(cyclone_g1 PRIVATE -Wall -Wextra)
target_link_libraries(cyclone_g1 PRIVATE wire_unitree_hg_cyclone CycloneDDS::ddsc m Threads::Threads)

# The gtest needs the project (dart, test support, the robot table): only inside it.
if(TARGET dart AND COMMAND dart_test)
  dart_test(wire_cyclone_test SOURCES wire_cyclone_test.cc
    DEPS dart::motion dart::robot nlohmann_json::nlohmann_json
    LABELS integration RUN_SERIAL TIMEOUT 120)
  target_compile_definitions(wire_cyclone_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart"
    CYCLONE_G1_BIN="$<TARGET_FILE:cyclone_g1>")
  add_dependencies(wire_cyclone_test dart cyclone_g1)
endif()
