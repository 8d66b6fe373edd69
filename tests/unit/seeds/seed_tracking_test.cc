// KF -> DF on the default seeds (docs/seeds.md, "Evaluation of the default seeds"): the
// authored seeds tracked in MuJoCo by the default wbc tracker. Each assertion is a result the
// docs report: which seeds the robot tracks to the end and what happens to the box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dart/core/config.h"
#include "dart/fitness/fitness_function.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_maker.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"

namespace dart::seeds {
namespace {

tracking::EvalReport TrackClip(const std::string& task_name, const motion::Clip& clip,
                               const std::string& tracker_yaml = "") {
  const auto task = tasks::LoadTask(task_name);
  // The task's tracker_options under the test's own, as `dart eval` builds it.
  const auto tracker = tracking::MakeTracker("wbc", *task, Config::Parse(tracker_yaml, "<test>"));
  const fitness::FitnessFunction fit;
  return tracking::EvaluateReference(*task, *tracker, clip, fit);
}

tracking::EvalReport Track(const std::string& task_name, size_t index,
                           const std::string& tracker_yaml = "") {
  const std::vector<Seed> seeds = MakeDefaultSeeds(task_name);
  EXPECT_LT(index, seeds.size());
  return TrackClip(task_name, seeds.at(index).clip, tracker_yaml);
}

// The pushes (configs/tasks/push.yaml's tracker_options, which every command applies, plain
// `dart eval` included): the measured hand-box forces as the hands' loads, the palms pressed
// towards where the reference has the box (`hand_anchor: path`). Issue 18's bar: every default
// push tracked to the end and ending within 0.2 m of its goal. Measured (docs/seeds.md): 0.098,
// 0.109, 0.1995 and 0.190 m; the bound is the bar + 10 % (push_02 sits on it). Palms on the box as
// before (`hand_anchor: reference`, where the box is while it is on the floor), the boxes lag
// their paths and two of the four fall (push_01, push_03).
TEST(SeedTracking, EveryPushIsTrackedToTheEndAndEndsNearItsGoal) {
  const double measured[] = {0.098, 0.109, 0.1995, 0.190};
  const std::vector<Seed> seeds = MakeDefaultSeeds("push");
  ASSERT_EQ(seeds.size(), 4U);
  for (size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const tracking::EvalReport r = TrackClip("push", seeds[i].clip);
    EXPECT_TRUE(r.rollout.completed) << r.rollout.reason;
    ASSERT_TRUE(r.errors.has_box);
    ASSERT_EQ(r.achieved_goal.size(), 2);
    const double to_goal = (r.achieved_goal - seeds[i].goal).norm();
    std::printf("push_0%zu: the box ends %.4f m from its goal (measured %.4f)\n", i, to_goal,
                measured[i]);
    EXPECT_LT(to_goal, 0.22);
    EXPECT_LT(r.errors.box_max_lift, 0.04) << "the box slides, it is not tipped over";
  }
  const tracking::EvalReport before = TrackClip("push", seeds[3].clip, "hand_anchor: reference");
  EXPECT_FALSE(before.rollout.completed);
}

// Hand-off: both seeds tracked to the end, the box lifted from the floor towards the goal
// height: lifted 0.66 and 0.78 m, fitness 0.464 and 0.482 (docs/seeds.md).
TEST(SeedTracking, HandoffSeedsAreTrackedToTheEndWithTheBoxLifted) {
  const double lift[] = {0.66, 0.78}, fitness[] = {0.464, 0.482};
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const tracking::EvalReport r = Track("handoff", i);
    EXPECT_TRUE(r.rollout.completed) << r.rollout.reason;
    EXPECT_GT(r.errors.box_max_lift, 0.8 * lift[i]);
    EXPECT_NEAR(r.fitness.fitness, fitness[i], 0.03);
  }
}

// A hand-off presented close to the chest (1.0 m up, 0.30 m out, the nearest distance of the
// seed range): with the box rising before it comes in (script.present_rise 0.3) the box is
// presented 0.84 m up and 0.318 m out; lifted on the straight line from the floor, 0.81 m up and
// 0.361 m out (with pyramidal friction cones that box hit the thighs and dropped to the floor).
TEST(SeedTracking, HandoffCloseToTheChestComesInCloserWhenItRisesFirst) {
  const auto task = tasks::LoadTask("handoff");
  const robot::RobotModel robot = robot::RobotModel::Load();
  const Eigen::Vector2d goal(1.0, 0.301);
  const auto tracker = tracking::MakeTracker("wbc", Config::Parse("", "<test>"));
  const fitness::FitnessFunction fit;
  auto track = [&](const std::string& yaml) {
    const Seed seed =
        MakeSeed(*task, goal, robot, SeedOptions::FromConfig(Config::Parse(yaml, "<test>")));
    return tracking::EvaluateReference(*task, *tracker, seed.clip, fit);
  };
  const tracking::EvalReport rises = track("");
  EXPECT_TRUE(rises.rollout.completed) << rises.rollout.reason;
  ASSERT_EQ(rises.achieved_goal.size(), 2);
  EXPECT_GT(rises.achieved_goal[0], 0.7) << "the box is presented, not dropped";
  const tracking::EvalReport straight = track("tasks: {handoff: {script: {present_rise: 0}}}");
  ASSERT_EQ(straight.achieved_goal.size(), 2);
  // Distance errors 0.017 and 0.060 m.
  EXPECT_LT(std::abs(rises.achieved_goal[1] - goal[1]), 0.03);
  EXPECT_GT(std::abs(straight.achieved_goal[1] - goal[1]), 0.045);
}

// Pick-and-place: every seed is carried to the end and put down near its place (the grip at
// the box centre and the hands anchored on the reference box while it is carried).
// Measured (docs/seeds.md): lifted 0.50-0.53 m, set down 0.18, 0.13, 0.16 and 0.15 m from the
// reference's place; bounds about 30 % off.
TEST(SeedTracking, PickPlaceSeedsAreCarriedToTheEnd) {
  const double final_error[] = {0.23, 0.17, 0.21, 0.20};
  for (size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const tracking::EvalReport r = Track("pick_place", i);
    EXPECT_TRUE(r.rollout.completed) << r.rollout.reason;
    EXPECT_GT(r.errors.box_max_lift, 0.45);
    EXPECT_LT(r.errors.box_final_error, final_error[i]);
  }
}

// The same seed with the hands on the box where it actually is (hand_anchor: box, the option
// before): the box sags in the hands and stays far from its reference, 0.282 m on average
// against 0.074 m (docs/seeds.md; with pyramidal friction cones the longest carry also fell).
TEST(SeedTracking, PickPlaceIsCarriedWorseWithTheHandsAnchoredOnTheActualBox) {
  const tracking::EvalReport on_box = Track("pick_place", 1, "hand_anchor: box");
  const tracking::EvalReport on_reference = Track("pick_place", 1);
  EXPECT_GT(on_box.errors.box_mean, 2.9 * on_reference.errors.box_mean)
      << on_box.errors.box_mean << " vs " << on_reference.errors.box_mean;
}

// Kick: every default seed is tracked to the end and sends the box at least 70 % of its goal
// distance, ending within 0.3 m of the goal (issue 18's bar). Measured (docs/seeds.md): moved
// 100-104 % of 1.0-2.0 m, final errors 0.04, 0.08, 0.08, 0.13 m, fitness 0.832-0.600.
TEST(SeedTracking, KicksSendTheBoxToTheirGoals) {
  const auto task = tasks::LoadTask("kick");
  const std::vector<Seed> seeds = MakeDefaultSeeds("kick");
  ASSERT_EQ(seeds.size(), 4u);
  const double final_error[] = {0.06, 0.11, 0.11, 0.17};  // measured + 30 %
  const Eigen::Vector2d origin(0.5, 0.0);                 // configs/tasks/kick.yaml seed.origin
  for (size_t i = 0; i < seeds.size(); ++i) {
    SCOPED_TRACE(i);
    const tracking::EvalReport r = Track("kick", i);
    EXPECT_TRUE(r.rollout.completed) << r.rollout.reason;
    EXPECT_DOUBLE_EQ(r.fitness.contact.value, 1.0);
    EXPECT_TRUE(r.fitness.elite) << r.fitness.fitness;
    const Eigen::Vector2d goal = seeds[i].goal.head<2>();
    ASSERT_EQ(r.achieved_goal.size(), 2);
    const Eigen::Vector2d reached = r.achieved_goal.head<2>();
    EXPECT_GT((reached - origin).norm(), 0.7 * (goal - origin).norm());
    EXPECT_LT((reached - goal).norm(), final_error[i]);
  }
}

}  // namespace
}  // namespace dart::seeds
