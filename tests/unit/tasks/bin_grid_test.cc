#include "dart/tasks/bin_grid.h"

#include <gtest/gtest.h>

#include <random>

#include "test_util.h"

namespace dart::tasks {
namespace {

using testing::ExpectError;

BinGrid PushGrid(OutOfRange policy = OutOfRange::kReject) {
  return BinGrid("push", {{"x", "m", "", -0.5, 2.5, 0.02}, {"y", "m", "", -1.8, 1.2, 0.02}},
                 policy);
}

TEST(BinGrid, CountsBinsPerAxis) {
  const BinGrid g = PushGrid();
  EXPECT_EQ(g.BinsOnAxis(0), 150);  // 3.0 m / 0.02 m, not 151 from rounding
  EXPECT_EQ(g.BinsOnAxis(1), 150);
  EXPECT_EQ(g.NumBins(), 22500);
  // A range that is not a whole number of bins gets one short last bin.
  const BinGrid h("t", {{"a", "m", "", 0.0, 0.05, 0.02}});
  EXPECT_EQ(h.BinsOnAxis(0), 3);
  EXPECT_NEAR(h.Centre(std::vector<int>{2})[0], 0.045, 1e-12);
}

TEST(BinGrid, GoalToBinToCentreWithinHalfAResolution) {
  const BinGrid g = PushGrid();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.5, 2.5), uy(-1.8, 1.2);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d goal(ux(rng), uy(rng));
    const int64_t bin = g.BinIndex(goal);
    ASSERT_GE(bin, 0);
    ASSERT_LT(bin, g.NumBins());
    const Eigen::VectorXd centre = g.Centre(bin);
    EXPECT_LE((centre - goal).cwiseAbs().maxCoeff(), 0.01 + 1e-12) << goal.transpose();
    EXPECT_EQ(g.BinIndex(centre), bin);  // the centre lies in its own bin
  }
  // The edges: min is bin 0, max is in the last bin.
  EXPECT_EQ(g.BinIndex(Eigen::Vector2d(-0.5, -1.8)), 0);
  EXPECT_EQ(g.BinIndex(Eigen::Vector2d(2.5, 1.2)), g.NumBins() - 1);
  const Eigen::VectorXd first = g.Centre(0);
  EXPECT_NEAR(first[0], -0.49, 1e-12);
  EXPECT_NEAR(first[1], -1.79, 1e-12);
}

TEST(BinGrid, FlatIndexIsRowMajor) {
  const BinGrid g = PushGrid();
  const Eigen::Vector2d goal(-0.5 + 3 * 0.02 + 0.001, -1.8 + 7 * 0.02 + 0.001);
  EXPECT_EQ(g.Cell(goal), (std::vector<int>{3, 7}));
  EXPECT_EQ(g.BinIndex(goal), 3 * 150 + 7);
  EXPECT_EQ(g.Unflatten(3 * 150 + 7), (std::vector<int>{3, 7}));
}

TEST(BinGrid, OutOfRangeRejectedWithAClearError) {
  const BinGrid g = PushGrid();
  ExpectError([&] { g.BinIndex(Eigen::Vector2d(3.1, 0.0)); },
              {"task push", "goal x = 3.1 m", "outside the goal range [-0.5, 2.5]"});
  ExpectError([&] { g.BinIndex(Eigen::Vector3d(0, 0, 0)); }, {"3 values", "2 axes"});
  ExpectError([&] { g.BinIndex(Eigen::Vector2d(std::nan(""), 0.0)); }, {"not a finite"});
  ExpectError([&] { g.Centre(int64_t{22500}); }, {"bin index 22500", "[0, 22500)"});
  EXPECT_FALSE(g.Contains(Eigen::Vector2d(3.1, 0.0)));
  EXPECT_TRUE(g.Contains(Eigen::Vector2d(2.5, 1.2)));
}

TEST(BinGrid, OutOfRangeClampedToTheEdgeBins) {
  const BinGrid g = PushGrid(OutOfRange::kClamp);
  EXPECT_EQ(g.BinIndex(Eigen::Vector2d(9.0, -9.0)), g.BinIndex(Eigen::Vector2d(2.5, -1.8)));
  EXPECT_EQ(g.Cell(Eigen::Vector2d(-7.0, 7.0)), (std::vector<int>{0, 149}));
  const Eigen::VectorXd c = g.Clamp(Eigen::Vector2d(9.0, -9.0));
  EXPECT_DOUBLE_EQ(c[0], 2.5);
  EXPECT_DOUBLE_EQ(c[1], -1.8);
}

TEST(BinGrid, NormalisesToTheUnitBox) {
  const BinGrid g = PushGrid();
  const Eigen::VectorXd n = g.Normalise(Eigen::Vector2d(1.0, 1.2));
  EXPECT_NEAR(n[0], 0.5, 1e-12);
  EXPECT_NEAR(n[1], 1.0, 1e-12);
}

TEST(BinGrid, BadAxesGiveClearErrors) {
  ExpectError(
      [] {
        BinGrid("kick", {{"x", "m", "", 2.5, -0.5, 0.02}});
      },
      {"task kick", "axis 'x'", "min (2.5) must be less than max (-0.5)"});
  ExpectError(
      [] {
        BinGrid("kick", {{"y", "m", "", 0.0, 1.0, 0.0}});
      },
      {"axis 'y'", "resolution must be > 0"});
  ExpectError([] { BinGrid("kick", {}); }, {"at least one axis"});
}

}  // namespace
}  // namespace dart::tasks
