// The one test that runs every registered task: it loads the task's YAML and computes the
// achieved goal of a synthetic rollout whose answer is known by construction.
#include "dart/tasks/task_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "test_util.h"

namespace dart::tasks {
namespace {

using testing::ExpectError;
using testing::LinearClip;

struct Case {
  motion::Clip rollout;
  Eigen::VectorXd expected;
};

// One synthetic rollout per task with its hand-computed achieved goal.
std::map<std::string, Case> Cases() {
  std::map<std::string, Case> cases;
  const double half_pi = std::numbers::pi / 2;
  // Push / kick: the box slides from (0.5, 0) to (1.7, -0.4); the goal is that end point in world.
  cases["push"] = {
      LinearClip(60, {0, 0, 0.79}, {0.8, -0.2, 0.79}, 0.0, true, {0.5, 0, 0.15}, {1.7, -0.4, 0.15}),
      Eigen::Vector2d(1.7, -0.4)};
  cases["kick"] = {
      LinearClip(40, {0, 0, 0.79}, {0.1, 0, 0.79}, 0.3, true, {0.5, 0, 0.15}, {2.0, 0.9, 0.15}),
      Eigen::Vector2d(2.0, 0.9)};
  // Hand-off: at the end the box is at z 1.05, 0.3 m forward and 0.4 m left of the root (0.5 m).
  cases["handoff"] = {
      LinearClip(50, {1, 1, 0.79}, {1, 1, 0.75}, 0.0, true, {1.5, 1.0, 0.15}, {1.3, 1.4, 1.05}),
      Eigen::Vector2d(1.05, 0.5)};
  // Pick-and-place: the robot faces +y (yaw 90°), so its left is world -x; the box moves by
  // (-0.5, +1.5) in world: 1.5 forward and 0.5 left in the start heading frame.
  cases["pick_place"] = {LinearClip(80, {2, 3, 0.79}, {1.5, 4.5, 0.79}, half_pi, true,
                                    {2.0, 3.5, 0.15}, {1.5, 5.0, 0.15}),
                         Eigen::Vector2d(1.5, 0.5)};
  // None: the root walks (3, 4) in world facing -x (yaw 180°): -3 forward, -4 left.
  cases["none"] = {LinearClip(100, {1, 1, 0.79}, {4, 5, 0.79}, std::numbers::pi, false),
                   Eigen::Vector2d(-3.0, -4.0)};
  return cases;
}

TEST(TaskRegistry, ListsEveryTaskOnce) {
  EXPECT_EQ(TaskNames(),
            (std::vector<std::string>{"push", "kick", "handoff", "pick_place", "none"}));
}

TEST(TaskRegistry, EveryTaskLoadsItsYamlAndComputesItsAchievedGoal) {
  const auto cases = Cases();
  for (const std::string& name : TaskNames()) {
    SCOPED_TRACE(name);
    const auto it = cases.find(name);
    ASSERT_NE(it, cases.end()) << "add a synthetic rollout for task " << name;
    const auto task = LoadTaskFile(testing::TaskYaml(name));
    EXPECT_EQ(task->name(), name);
    const TaskEntry& entry = FindTask(name);
    ASSERT_EQ(task->dims(), static_cast<int>(entry.axes.size()));
    EXPECT_EQ(task->has_box(), entry.has_box);
    const Eigen::VectorXd goal = task->AchievedGoal(it->second.rollout);
    ASSERT_EQ(goal.size(), it->second.expected.size());
    EXPECT_LT((goal - it->second.expected).norm(), 1e-9)
        << "got " << goal.transpose() << ", expected " << it->second.expected.transpose();
    // The goal lies in the task's space and has a bin whose centre is within half a bin of it.
    ASSERT_TRUE(task->bins().Contains(goal)) << goal.transpose();
    const Eigen::VectorXd centre = task->bins().Centre(task->bins().BinIndex(goal));
    for (int i = 0; i < task->dims(); ++i) {
      EXPECT_LE(std::abs(centre[i] - goal[i]), 0.5 * task->spec().axes[i].resolution + 1e-12);
    }
    // Seed goals are drawn inside both the seed range and the goal space.
    std::mt19937_64 rng(3);
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd seed = task->SampleSeedGoal(rng);
      EXPECT_TRUE(task->spec().seed.Contains(seed));
      EXPECT_TRUE(task->bins().Contains(seed));
    }
  }
}

TEST(TaskRegistry, LoadsByNameFromConfigs) {
  for (const std::string& name : TaskNames()) {
    EXPECT_EQ(LoadTask(name)->name(), name);
  }
  ExpectError([] { LoadTask("pick_and_place"); },
              {"unknown task 'pick_and_place'", "did you mean 'pick_place'"});
}

TEST(TaskRegistry, BoxTasksNeedAnObjectTrajectory) {
  const auto task = LoadTask("push");
  const motion::Clip no_box = LinearClip(10, {0, 0, 0.79}, {1, 0, 0.79}, 0.0, false);
  ExpectError([&] { task->AchievedGoal(no_box); }, {"task push", "no object"});
  ExpectError([&] { task->AchievedGoal(motion::Clip{}); }, {"task push", "no frames"});
}

}  // namespace
}  // namespace dart::tasks
