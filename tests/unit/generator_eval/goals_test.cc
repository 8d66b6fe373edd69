// The protocol's goal sets: the seeds' span (default: the seed distance band within the seeds'
// headings, or the seeds' box for a task without a band) and the task's whole seed range.
#include "dart/generator_eval/goals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"

namespace dart::generator_eval {
namespace {

using test_support::ExpectError;

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::VectorXd Polar(double distance, double degrees) {
  Eigen::VectorXd g(2);
  g << distance * std::cos(degrees * kDeg), distance * std::sin(degrees * kDeg);
  return g;
}

double HeadingDeg(const Eigen::VectorXd& g) { return std::atan2(g[1], g[0]) / kDeg; }

TEST(GeneratorGoals, TheRegistry) {
  EXPECT_EQ(GoalSetNames(), (std::vector<std::string>{"seed_span", "seed_range"}));
  EXPECT_EQ(GoalSetFromName("seed_range"), GoalSet::kSeedRange);
  EXPECT_EQ(GoalSetName(GoalSet::kSeedSpan), "seed_span");
  ExpectError([] { GoalSetFromName("seed_spam"); }, {"did you mean 'seed_span'", "seed_range"});
}

// The four default pick-and-place seeds' goals lie at about -30 .. +20 deg, 1-2 m away: the
// default goal set stays in that sector, the whole seed range goes all round the ring.
TEST(GeneratorGoals, PickPlaceSeedSpanIsTheSeedsSector) {
  const auto task = tasks::LoadTask("pick_place");
  const std::vector<Eigen::VectorXd> seeds = {Polar(1.9, -30.0), Polar(1.2, 20.0), Polar(1.5, 5.0),
                                              Polar(1.1, -10.0)};
  const GoalRegion span = MakeGoalRegion(*task, GoalSet::kSeedSpan, seeds);
  ASSERT_TRUE(span.heading_from && span.heading_to);
  EXPECT_NEAR(std::remainder(*span.heading_from, 2 * std::numbers::pi) / kDeg, -30.0, 1e-9);
  EXPECT_NEAR(*span.heading_to / kDeg, 20.0, 1e-9);
  EXPECT_NE(span.Describe().find("headings -30.0 .. 20.0 deg (4 seed goals)"), std::string::npos)
      << span.Describe();
  for (const Eigen::VectorXd& s : seeds) EXPECT_TRUE(span.Contains(s));
  EXPECT_FALSE(span.Contains(Polar(1.5, 25.0)));
  EXPECT_FALSE(span.Contains(Polar(2.1, 0.0)));  // outside the 1-2 m band

  const auto a = ProtocolGoals(*task, span, 200, 2), b = ProtocolGoals(*task, span, 200, 2);
  ASSERT_EQ(a.size(), 200u);
  double lo = 180, hi = -180;
  int near = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_TRUE(task->spec().seed.Contains(a[i]));
    EXPECT_TRUE(span.Contains(a[i]));
    lo = std::min(lo, HeadingDeg(a[i]));
    hi = std::max(hi, HeadingDeg(a[i]));
    near += a[i].norm() < std::sqrt(2.5) ? 1 : 0;  // the inner half of the annulus' area
  }
  // Uniform over the sector: both ends reached (200 draws over 50 deg), area-uniform radius.
  EXPECT_GT(lo, -30.0 - 1e-9);
  EXPECT_LT(lo, -28.0);
  EXPECT_LT(hi, 20.0 + 1e-9);
  EXPECT_GT(hi, 18.0);
  EXPECT_GT(near, 70);
  EXPECT_LT(near, 130);
  EXPECT_NE(a[0], ProtocolGoals(*task, span, 1, 3)[0]);

  // The whole seed range: the ring, goals behind the robot included.
  const GoalRegion ring = MakeGoalRegion(*task, GoalSet::kSeedRange, {});
  EXPECT_EQ(ring.Describe(), "the task's seed range");
  int behind = 0;
  for (const Eigen::VectorXd& g : ProtocolGoals(*task, ring, 200, 2)) {
    EXPECT_TRUE(task->spec().seed.Contains(g));
    behind += g[0] < 0.0 ? 1 : 0;
  }
  EXPECT_GT(behind, 50);
  EXPECT_EQ(ring.ToJson()["goal_set"], "seed_range");
  EXPECT_EQ(span.ToJson()["seed_goals"], 4);

  ExpectError([&] { MakeGoalRegion(*task, GoalSet::kSeedSpan, {}); },
              {"no seed goals", "seed_range"});
  ExpectError([&] { ProtocolGoals(*task, span, 0, 1); }, {"at least one goal"});
}

// Seeds either side of the robot's back: the arc is the short one through 180 deg.
TEST(GeneratorGoals, TheSpanWrapsAroundBehind) {
  const auto task = tasks::LoadTask("pick_place");
  const GoalRegion span =
      MakeGoalRegion(*task, GoalSet::kSeedSpan, {Polar(1.5, 170.0), Polar(1.5, -170.0)});
  for (const Eigen::VectorXd& g : ProtocolGoals(*task, span, 100, 5)) {
    EXPECT_GE(std::abs(HeadingDeg(g)), 170.0 - 1e-9) << g.transpose();
  }
  EXPECT_NE(span.Describe().find("headings 170.0 .. 190.0 deg"), std::string::npos)
      << span.Describe();
}

// A task without a distance band (hand-off: height, distance): the box of the seeds' goals.
TEST(GeneratorGoals, HandoffSeedSpanIsTheSeedsBox) {
  const auto task = tasks::LoadTask("handoff");
  Eigen::VectorXd s0(2), s1(2);
  s0 << 0.95, 0.32;
  s1 << 1.05, 0.40;
  const GoalRegion span = MakeGoalRegion(*task, GoalSet::kSeedSpan, {s0, s1});
  ASSERT_TRUE(span.box_min);
  for (const Eigen::VectorXd& g : ProtocolGoals(*task, span, 100, 1)) {
    EXPECT_GE(g[0], 0.95);
    EXPECT_LE(g[0], 1.05);
    EXPECT_GE(g[1], 0.32);
    EXPECT_LE(g[1], 0.40);
  }
  EXPECT_NE(span.Describe().find("[0.950, 1.050] x [0.320, 0.400]"), std::string::npos)
      << span.Describe();
}

}  // namespace
}  // namespace dart::generator_eval
