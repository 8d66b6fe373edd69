// Table II metrics on the shared demo itself (it reaches its own goal, carries the box in its
// hands) and on a clip that never lifts the box.
#include "dart/generator/ablation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::generator {
namespace {

// The shared demo with its body poses (forward kinematics), scored as pick-and-place against the
// goal it reaches itself.
struct ScoredDemo {
  motion::Clip demo;
  std::unique_ptr<tasks::Task> task;
  Eigen::VectorXd goal;
  ClipMetrics m;
};

ScoredDemo ScoreDemo() {
  ScoredDemo d;
  d.demo = motion::ReadClip(test_support::DemoNpz());
  const robot::RobotModel robot = robot::RobotModel::Load();
  motion::ComputeForwardKinematics(robot.model(), d.demo);
  d.task = tasks::LoadTask("pick_place");
  d.goal = d.task->AchievedGoal(d.demo);
  d.m = ScoreGeneratedClip(*d.task, d.goal, d.demo);
  return d;
}

TEST(GeneratorAblation, DemoScoresAsACleanCarry) {
  const ScoredDemo scored = ScoreDemo();
  const motion::Clip& demo = scored.demo;
  const tasks::Task* task = scored.task.get();
  const Eigen::VectorXd& goal = scored.goal;
  const ClipMetrics& m = scored.m;
  std::printf("demo: path %.2f m, straightness %.2f, hand-object %.3f m over %d airborne frames\n",
              m.path_length, m.straightness, m.hand_object, m.airborne_frames);
  EXPECT_NEAR(m.goal_error, 0.0, 1e-12);
  EXPECT_TRUE(m.success);
  EXPECT_GT(m.path_length, 1.0);  // the box travels from (0.68, 0.49) to (0.30, -0.90)
  EXPECT_GT(m.straightness, 0.3);
  EXPECT_LE(m.straightness, 1.0);
  EXPECT_GT(m.airborne_frames, 50);
  EXPECT_LT(m.hand_object, 0.4);  // hands at the sides of a 0.47 m box

  // 0.5 m off in x: no success; the summary averages.
  const Eigen::VectorXd off = goal + Eigen::Vector2d(0.5, 0.0);
  const ClipMetrics miss = ScoreGeneratedClip(*task, off, demo);
  EXPECT_NEAR(miss.goal_error, 0.5, 1e-9);
  EXPECT_FALSE(miss.success);
  const MetricsSummary s = Summarise({m, miss});
  EXPECT_EQ(s.clips, 2);
  EXPECT_DOUBLE_EQ(s.success, 0.5);
  EXPECT_NEAR(s.goal_error, 0.25, 1e-9);

  // A box that stays on the floor is never airborne.
  motion::Clip still = motion::SliceFrames(demo, 0, 20);
  for (int t = 0; t < still.frames(); ++t) still.object_pos.row(t) = demo.object_pos.row(0);
  EXPECT_TRUE(std::isnan(ScoreGeneratedClip(*task, goal, still).hand_object));

  motion::Clip bare = motion::SliceFrames(demo, 0, 20);
  bare.body_pos_w.resize(20, 0);
  bare.body_quat_w.resize(20, 0);
  bare.body_names.clear();
  test_support::ExpectError([&] { ScoreGeneratedClip(*task, goal, bare); }, {"forward kinematics"});
}

// The contact schedule: a box the hands carry gains speed only while they hold it; a box that
// slides off on its own while the robot is still walking to it is counted as untouched.
TEST(GeneratorAblation, ContactScheduleCountsABoxMovedByNothing) {
  const ScoredDemo d = ScoreDemo();
  std::printf("demo: %d contact frames, %d untouched frames of %d\n", d.m.contact_frames,
              d.m.untouched_frames, d.demo.frames());
  EXPECT_GT(d.m.contact_frames, 150);  // held about 200 frames
  EXPECT_LE(d.m.untouched_frames, 2);  // measured 1 (the set-down)

  // The first 40 frames (the robot walks towards the box) with the box sliding away in x at
  // 2 m/s^2 from frame 5: every frame it gains speed untouched, from the one where it passes
  // 0.05 m/s.
  motion::Clip slide = motion::SliceFrames(d.demo, 0, 40);
  for (int t = 0; t < slide.frames(); ++t) {
    const double s = std::max(0, t - 5) / slide.fps;
    slide.object_pos.row(t) = d.demo.object_pos.row(0);
    slide.object_pos(t, 0) += 0.5 * 2.0 * s * s;
  }
  const ClipMetrics moved = ScoreGeneratedClip(*d.task, d.goal, slide);
  EXPECT_EQ(moved.contact_frames, 0);
  EXPECT_GE(moved.untouched_frames, 30);
  EXPECT_NEAR(Summarise({d.m, moved}).untouched_frames,
              0.5 * (d.m.untouched_frames + moved.untouched_frames), 1e-12);
}

}  // namespace
}  // namespace dart::generator
