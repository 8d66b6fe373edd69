// Helpers shared by the motion tests: a per-test temp folder, the shared demo paths, and a
// check that a call fails with one dart::Error whose message holds given fragments.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/error.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::motion::testing {

inline std::filesystem::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dart_motion_" + std::to_string(getpid()) + "_" +
                                                info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

using test_support::DemoNpz;
inline std::filesystem::path LafanCsv() { return test_support::LafanWalkCsv(); }
inline std::filesystem::path G1Xml() {
  return std::filesystem::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof.xml";
}

using ::dart::test_support::ExpectError;

}  // namespace dart::motion::testing
