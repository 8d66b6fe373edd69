# Warnings for our own targets, sanitizers for the debug preset.
add_library(dart_warnings INTERFACE)
target_compile_options(dart_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough -Wformat=2)

if(DART_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# dart_library(NAME SOURCES ... DEPS ...): one target per common/ folder, dart::NAME.
function(dart_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(dart_${name} ${ARG_SOURCES})
  add_library(dart::${name} ALIAS dart_${name})
  target_include_directories(dart_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(dart_${name} PUBLIC ${ARG_DEPS} PRIVATE dart_warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(dart_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# dart_test(NAME SOURCES ... DEPS ... LABELS ... [RUN_SERIAL]): a GoogleTest executable registered
# with ctest; RUN_SERIAL: its tests run alone (they change the machine's network, for example).
function(dart_test name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main dart_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    DART_SOURCE_DIR="${DART_SOURCE_DIR}" DART_SHARED_DIR="${DART_SHARED_DIR}"
    DART_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(serial FALSE)
  if(ARG_RUN_SERIAL)
    set(serial TRUE)
  endif()
  list(LENGTH ARG_LABELS label_count)
  if(label_count GREATER 1)
    # gtest_discover_tests cannot pass a list-valued property ("e2e;slow"): its labels would
    # become property names and TIMEOUT would be lost. Such an executable is one ctest test.
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
      RUN_SERIAL ${serial} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial})
  endif()
endfunction()
