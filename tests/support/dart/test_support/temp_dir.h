// Temporary folders for tests: unique per process and name, and removed when the test program
// exits, unless a test failed (then they stay for a look, and their paths are printed).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace dart::test_support {

namespace detail {
struct CreatedDirs {
  std::vector<std::filesystem::path> dirs;
  ~CreatedDirs() {
    const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
    const bool keep = unit != nullptr && unit->Failed();
    for (const auto& dir : dirs) {
      if (keep) {
        std::fprintf(stderr, "test files kept in %s\n", dir.string().c_str());
        continue;
      }
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }
};
inline CreatedDirs& Created() {
  static CreatedDirs created;
  return created;
}
}  // namespace detail

// An empty folder <tmp>/dart_<tag>_<pid>, created now (emptied if it exists).
inline std::filesystem::path MakeTempDir(const std::string& tag) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dart_" + tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  detail::Created().dirs.push_back(dir);
  return dir;
}

}  // namespace dart::test_support
