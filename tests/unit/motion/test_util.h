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
#include "dart/test_support/temp_dir.h"

namespace dart::motion::testing {

// A folder of the running test, removed when the test program exits (kept if a test failed).
inline std::filesystem::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return test_support::MakeTempDir(std::string("motion_") + info->test_suite_name() + "_" +
                                   info->name());
}

using test_support::DemoNpz;
inline std::filesystem::path LafanCsv() { return test_support::LafanWalkCsv(); }
inline std::filesystem::path G1Xml() {
  return std::filesystem::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof.xml";
}

using ::dart::test_support::ExpectError;

}  // namespace dart::motion::testing
