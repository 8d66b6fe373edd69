// Every default seed of every task (what `dart run` writes on a fresh machine) is a valid
// 50 fps clip with the box, written and read back, reaches its goal by the task's own metric and
// stays under the seed thresholds (seed_check.h) in every check.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/temp_dir.h"

namespace dart::seeds {
namespace {

const robot::RobotModel& Robot() {
  static const robot::RobotModel robot = robot::RobotModel::Load();
  return robot;
}

class DefaultSeeds : public ::testing::TestWithParam<std::string> {};

TEST_P(DefaultSeeds, AreValidReachTheirGoalsAndPassTheChecks) {
  const std::string name = GetParam();
  const auto task = tasks::LoadTask(name);
  const SeedOptions options = SeedOptions::Load();
  const std::vector<Seed> seeds = MakeSeeds(*task, {}, Robot(), options);
  ASSERT_EQ(seeds.size(), name == "handoff" ? 2u : 4u);
  const SeedThresholds limits;
  const std::filesystem::path dir = test_support::MakeTempDir("seeds_" + name);
  const auto paths = WriteSeeds(seeds, dir);
  ASSERT_EQ(paths.size(), seeds.size());
  std::vector<Eigen::VectorXd> goals;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const Seed& s = seeds[i];
    SCOPED_TRACE(s.name);
    EXPECT_TRUE(task->spec().seed.Contains(s.goal));
    for (const auto& g : goals) EXPECT_GT((g - s.goal).norm(), 0.05) << "goals must differ";
    goals.push_back(s.goal);
    // The file is a valid clip: 50 fps, the box, contact columns.
    const motion::Clip clip = motion::ReadClipNpz(paths[i]);
    EXPECT_DOUBLE_EQ(clip.fps, 50.0);
    ASSERT_TRUE(clip.has_object());
    EXPECT_EQ(clip.frames(), s.clip.frames());
    // About 5 s: 3 s for a kick, 7.6 s for a 2 m carry at 0.3 m per 0.5 s step, 8.2 s for a 2 m
    // push at 0.3 m per 0.7 s step (docs/seeds.md).
    EXPECT_GE(clip.duration(), 2.5);
    EXPECT_LE(clip.duration(), 8.5);
    EXPECT_EQ(clip.metadata.at("task"), name);
    // The task's own metric on the clip gives the requested goal.
    const Eigen::VectorXd achieved = task->AchievedGoal(clip);
    EXPECT_LT((achieved - s.goal).norm(), 0.03) << achieved.transpose();
    // The box rests on the floor at the start.
    EXPECT_NEAR(clip.ObjectPos(0).z(), 0.5 * task->spec().box->size.z(), 1e-6);
    const SeedCheck c = CheckSeedClip(clip, *task, Robot(), paths[i].string());
    EXPECT_EQ(c.Failures(limits), "");
    EXPECT_LE(c.foot_sliding, limits.foot_sliding);
    EXPECT_LE(c.penetration, limits.penetration);
    EXPECT_EQ(c.joint_limit_violations, 0);
    EXPECT_LE(c.hand_box_distance, limits.hand_box_distance);
    EXPECT_EQ(c.box_airborne_unsupported, 0);
    if (name != "kick") {
      EXPECT_GT(c.hold_frames, 50) << "the hands hold the box";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllTasks, DefaultSeeds,
                         ::testing::Values("push", "kick", "handoff", "pick_place"));

}  // namespace
}  // namespace dart::seeds
