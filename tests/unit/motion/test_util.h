// Helpers shared by the motion tests: a per-test temp folder, the shared demo paths, and a
// check that a call fails with one dart::Error whose message holds given fragments.
#pragma once

#include "dart/test_support/expect_error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/error.h"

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

inline std::filesystem::path DemoNpz() {
  return std::filesystem::path(DART_SHARED_DIR) / "data/demos/omomo_sub3_largebox_003_g1.npz";
}
inline std::filesystem::path LafanCsv() {
  return std::filesystem::path(DART_SHARED_DIR) / "data/demos/lafan1_g1_walk2_subject1.csv";
}
inline std::filesystem::path G1Xml() {
  return std::filesystem::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof.xml";
}

using ::dart::test_support::ExpectError;

}  // namespace dart::motion::testing
