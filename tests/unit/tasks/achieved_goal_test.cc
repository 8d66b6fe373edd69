// Achieved goals on real and edge-case rollouts.
#include <gtest/gtest.h>

#include <cmath>

#include "dart/motion/clip_io.h"
#include "dart/tasks/task_registry.h"
#include "test_util.h"

namespace dart::tasks {
namespace {

using testing::ExpectError;
using testing::LinearClip;

// The shared demo carries the box from (0.68, 0.49) to (0.30, -0.90). As pick_place its goal is
// that displacement in the heading frame of the first root pose, computed here from the raw
// quaternion with the closed-form yaw, independently of the library's rotation code.
TEST(AchievedGoal, SharedDemoAsPickPlace) {
  const motion::Clip demo = motion::ReadClip(testing::DemoNpz());
  ASSERT_TRUE(demo.has_object());
  const int last = demo.frames() - 1;
  EXPECT_NEAR(demo.object_pos(0, 0), 0.68, 0.01);
  EXPECT_NEAR(demo.object_pos(0, 1), 0.49, 0.01);
  EXPECT_NEAR(demo.object_pos(last, 0), 0.30, 0.01);
  EXPECT_NEAR(demo.object_pos(last, 1), -0.90, 0.01);

  const double w = demo.root_quat(0, 0), x = demo.root_quat(0, 1), y = demo.root_quat(0, 2),
               z = demo.root_quat(0, 3);
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  const double dx = demo.object_pos(last, 0) - demo.object_pos(0, 0);
  const double dy = demo.object_pos(last, 1) - demo.object_pos(0, 1);
  const double forward = std::cos(yaw) * dx + std::sin(yaw) * dy;
  const double left = -std::sin(yaw) * dx + std::cos(yaw) * dy;

  const auto task = LoadTask("pick_place");
  const Eigen::VectorXd goal = task->AchievedGoal(demo);
  ASSERT_EQ(goal.size(), 2);
  EXPECT_NEAR(goal[0], forward, 1e-9);
  EXPECT_NEAR(goal[1], left, 1e-9);
  // The demo's robot starts facing about -y, so the box goes ~1.4 m forward and ~0.3 m right.
  EXPECT_NEAR(yaw, -1.61, 0.05);
  EXPECT_NEAR(goal[0], 1.41, 0.03);
  EXPECT_NEAR(goal[1], -0.33, 0.03);
  // A seed goal: 1-2 m away, inside the goal space.
  EXPECT_TRUE(task->spec().seed.Contains(goal));
  EXPECT_TRUE(task->bins().Contains(goal));
}

// The achieved goal does not depend on where the robot starts or which way it faces.
TEST(AchievedGoal, PickPlaceIsInvariantToTheStartPose) {
  const auto task = LoadTask("pick_place");
  const motion::Clip a =
      LinearClip(30, {0, 0, 0.79}, {1, 0, 0.79}, 0.0, true, {0.4, 0, 0.15}, {1.6, 0.3, 0.15});
  // The same motion rotated by 2 rad about z and shifted by (5, -2).
  const Eigen::AngleAxisd r(2.0, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d shift(5, -2, 0);
  const motion::Clip b = LinearClip(
      30, r * Eigen::Vector3d(0, 0, 0.79) + shift, r * Eigen::Vector3d(1, 0, 0.79) + shift, 2.0,
      true, r * Eigen::Vector3d(0.4, 0, 0.15) + shift, r * Eigen::Vector3d(1.6, 0.3, 0.15) + shift);
  EXPECT_LT((task->AchievedGoal(a) - Eigen::Vector2d(1.2, 0.3)).norm(), 1e-9);
  EXPECT_LT((task->AchievedGoal(b) - task->AchievedGoal(a)).norm(), 1e-9);
}

// Hand-off at `release`: the last frame a hand touches the box, not the end of the rollout.
TEST(AchievedGoal, HandoffAtRelease) {
  const auto task = LoadTask("handoff", {"handoff.moment=release"});
  motion::Clip c =
      LinearClip(11, {0, 0, 0.79}, {0, 0, 0.79}, 0.0, true, {0.2, 0, 0.5}, {0.7, 0, 1.5});
  // Box at frame 6: (0.5, 0, 1.1).
  c.contact_names = {"left_foot", "left_hand_box", "right_hand_box"};
  c.contacts = motion::RowMatrix::Zero(11, 3);
  c.contacts.col(0).setOnes();  // a foot on the floor is not a hand on the box
  c.contacts(3, 1) = 1;
  c.contacts(6, 2) = 1;
  const Eigen::VectorXd goal = task->AchievedGoal(c);
  EXPECT_NEAR(goal[0], 1.1, 1e-9);
  EXPECT_NEAR(goal[1], 0.5, 1e-9);
  // At `end` (the default) the last frame counts.
  const Eigen::VectorXd end = LoadTask("handoff")->AchievedGoal(c);
  EXPECT_NEAR(end[0], 1.5, 1e-9);
  EXPECT_NEAR(end[1], 0.7, 1e-9);
  // `release` without hand-box columns is a clear error.
  c.contact_names = {"left_foot", "right_foot", "left_hand"};
  ExpectError([&] { task->AchievedGoal(c); }, {"handoff.moment is 'release'", "left_hand_box"});
}

}  // namespace
}  // namespace dart::tasks
