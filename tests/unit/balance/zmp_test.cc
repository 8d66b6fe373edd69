#include "dart/balance/zmp.h"

#include <gtest/gtest.h>

#include "dart/core/error.h"

namespace dart::balance {
namespace {

TEST(ZmpOfComPath, StaticCoMHasZmpBelowIt) {
  Trajectory2 com(10, 2);
  com.col(0).setConstant(0.3);
  com.col(1).setConstant(-0.1);
  const Trajectory2 zmp = ZmpOfComPath(com, 0.02, 0.7);
  EXPECT_LT((zmp - com).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ZmpOfComPath, ParabolaGivesConstantOffset) {
  // x = t^2: xddot = 2 everywhere, so p = x - 2 z_c / g, ends included.
  Trajectory2 com(20, 2);
  for (Eigen::Index k = 0; k < 20; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    com(k, 0) = t * t;
    com(k, 1) = 0;
  }
  const Trajectory2 zmp = ZmpOfComPath(com, 0.01, 0.5, 10.0);
  for (Eigen::Index k = 0; k < 20; ++k) EXPECT_NEAR(zmp(k, 0), com(k, 0) - 0.1, 1e-9);
}

TEST(ZmpOfComPath, BadInputFails) {
  EXPECT_THROW(ZmpOfComPath(Trajectory2::Zero(3, 2), 0.02, 0.7), Error);
  EXPECT_THROW(ZmpOfComPath(Trajectory2::Zero(5, 2), 0.0, 0.7), Error);
  EXPECT_THROW(ZmpOfComPath(Trajectory2::Zero(5, 2), 0.02, 0.0), Error);
}

}  // namespace
}  // namespace dart::balance
