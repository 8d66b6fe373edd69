find_package(SQLite3 REQUIRED)
add_executable(archive_kill_writer kill_writer.cc)
target_link_libraries(archive_kill_writer PRIVATE dart::archive dart_warnings)
target_include_directories(archive_kill_writer PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)

dart_test(archive_test
  SOURCES clip_codec_test.cc archive_test.cc kill_test.cc
  DEPS dart::archive dart::tasks dart::core SQLite::SQLite3)
add_dependencies(archive_test archive_kill_writer)
target_compile_definitions(archive_test PRIVATE
  ARCHIVE_KILL_WRITER="$<TARGET_FILE:archive_kill_writer>")

# `dart archive add|show|export` and `dart report` as processes on the shared demo (~20 s).
dart_test(archive_cli_test
  SOURCES archive_cli_test.cc
  DEPS dart::motion nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(archive_cli_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(archive_cli_test dart)
