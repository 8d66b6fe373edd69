#include <gtest/gtest.h>

#include "dart/core/blas_check.h"

namespace dart {
namespace {

// scripts/setup.sh installs libopenblas0-pthread and selects it for libblas.so.3; libtorch is
// ~13x slower on the reference BLAS, so a machine without it must be noticed.
TEST(BlasCheck, SetUpMachineSelectsOpenBlas) {
  const BlasInfo info = DetectBlas();
  ASSERT_FALSE(info.path.empty()) << "no libblas.so.3 found";
  EXPECT_TRUE(info.openblas) << "libblas.so.3 resolves to " << info.path
                             << "; run scripts/setup.sh";
  EXPECT_TRUE(WarnIfSlowBlas());
}

}  // namespace
}  // namespace dart
