cmake_minimum_required(VERSION 3.25)
project(dart VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(DART_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(DART_BUILD_TESTS "Build the tests" ON)
option(DART_BUILD_BENCHMARKS "Build the benchmarks" ON)
# Only the readers of user files (core, robot, motion, tasks) and their fuzz test: the small
# target that CI builds with the sanitizers (preset `fuzz`).
option(DART_READERS_ONLY "Build only the file readers and their fuzz test" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DartOptions)
include(DartIdl)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# The source tree root, where configs/ lives; the shared data folder beside the checkout.
set(DART_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
get_filename_component(DART_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" ABSOLUTE)

execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE DART_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DART_GIT_DESCRIBE)
  set(DART_GIT_DESCRIBE "unknown")
endif()

if(DART_READERS_ONLY)
  add_subdirectory(common)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/unit/fuzz)
  return()
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(deploy)
add_subdirectory(apps)

if(DART_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

if(DART_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
