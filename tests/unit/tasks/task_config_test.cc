// Bad task configs give one clear error naming the file, the key and what was wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "dart/tasks/task_registry.h"
#include "test_util.h"

namespace dart::tasks {
namespace {

using testing::ExpectError;

std::unique_ptr<Task> FromText(const std::string& text) {
  return MakeTask(Config::Parse(text, "bad.yaml"));
}

const char* kGood = R"(
task: push
goal: {x: {min: -0.5, max: 2.5}, y: {min: -1.8, max: 1.2}}
)";

TEST(TaskConfig, MinimalConfigTakesTheDefaults) {
  const auto task = FromText(kGood);
  ASSERT_TRUE(task->spec().box.has_value());
  EXPECT_DOUBLE_EQ(task->spec().box->mass, 2.0);
  EXPECT_DOUBLE_EQ(task->spec().box->friction, 0.8);
  EXPECT_DOUBLE_EQ(task->spec().box->size.x(), 0.32);
  EXPECT_DOUBLE_EQ(task->spec().axes[0].resolution, 0.02);
  EXPECT_EQ(task->spec().out_of_range, OutOfRange::kReject);
  EXPECT_TRUE(task->spec().contacts.empty());
}

TEST(TaskConfig, ShippedDefaults) {
  const auto push = LoadTask("push");
  EXPECT_DOUBLE_EQ(push->spec().axes[0].min, -0.5);
  EXPECT_DOUBLE_EQ(push->spec().axes[1].max, 1.2);
  EXPECT_EQ(push->bins().NumBins(), 150 * 150);
  const auto handoff = LoadTask("handoff");
  EXPECT_EQ(handoff->spec().axes[0].name, "height");
  EXPECT_EQ(handoff->bins().BinsPerAxis(), (std::vector<int>{30, 15}));
  EXPECT_EQ(LoadTask("none")->spec().out_of_range, OutOfRange::kClamp);
  EXPECT_FALSE(LoadTask("none")->has_box());
}

TEST(TaskConfig, OverridesApply) {
  const auto task =
      LoadTask("pick_place", {"box.mass=3.5", "goal.x.max=6", "goal.resolution=0.05"});
  EXPECT_DOUBLE_EQ(task->spec().box->mass, 3.5);
  EXPECT_DOUBLE_EQ(task->spec().axes[0].max, 6.0);
  EXPECT_EQ(task->bins().BinsOnAxis(0), 180);  // 9 m / 0.05
}

TEST(TaskConfig, UnknownKeysNameTheNearestValidKey) {
  ExpectError([] { FromText(std::string(kGood) + "bx: {mass: 2}\n"); },
              {"bad.yaml", "unknown key 'bx'", "did you mean 'box'"});
  ExpectError([] { FromText(std::string(kGood) + "box: {mas: 2}\n"); },
              {"bad.yaml", "unknown key 'box.mas'", "did you mean 'box.mass'"});
  ExpectError(
      [] {
        FromText(R"(
task: push
goal: {x: {min: -0.5, max: 2.5}, y: {min: -1.8, max: 1.2}, resolutoin: 0.05}
)");
      },
      {"unknown key 'goal.resolutoin'", "did you mean 'goal.resolution'"});
  ExpectError([] { FromText(std::string(kGood) + "seed: {goal_distanse: {min: 1, max: 2}}\n"); },
              {"unknown key 'seed.goal_distanse'", "did you mean 'seed.goal_distance'"});
  // `none` has no box: a box section is an unknown key there.
  ExpectError(
      [] {
        FromText(
            "task: none\ngoal: {x: {min: -1, max: 1}, y: {min: -1, max: 1}}\n"
            "box: {mass: 2}\n");
      },
      {"unknown key 'box'"});
  ExpectError([] { FromText("task: psh\n"); }, {"task", "did you mean 'push'"});
}

TEST(TaskConfig, RangesAreChecked) {
  ExpectError(
      [] { FromText("task: push\ngoal: {x: {min: 2.5, max: -0.5}, y: {min: -1.8, max: 1.2}}\n"); },
      {"bad.yaml", "goal.x", "min (2.5) must be less than max (-0.5)"});
  ExpectError(
      [] { FromText("task: push\ngoal: {x: {min: 1, max: 1}, y: {min: -1.8, max: 1.2}}\n"); },
      {"goal.x", "must be less than"});
  ExpectError(
      [] {
        FromText(std::string(kGood) + "seed: {goal_distance: {min: 2, max: 1}, origin: [0, 0]}\n");
      },
      {"seed.goal_distance", "min (2) must be less than max (1)"});
  ExpectError(
      [] {
        FromText(
            "task: push\ngoal: {resolution: 0, x: {min: -0.5, max: 2.5}, y: {min: -1.8, max: "
            "1.2}}\n");
      },
      {"bad.yaml", "goal.resolution"});
  ExpectError(
      [] {
        FromText(
            "task: push\ngoal: {x: {min: -0.5, max: 2.5, resolution: -1}, y: {min: -1.8, max: "
            "1.2}}\n");
      },
      {"goal.x.resolution"});
  ExpectError([] { FromText("task: push\ngoal: {x: {min: -0.5, max: 2.5}}\n"); }, {"goal.y"});
  ExpectError([] { FromText(std::string(kGood) + "box: {mass: -2}\n"); }, {"box.mass"});
  ExpectError([] { FromText(std::string(kGood) + "box: {size: [0.3, 0.3]}\n"); }, {"box.size"});
  ExpectError([] { FromText(std::string(kGood) + "seed: {x: {min: -1.0, max: 2.0}}\n"); },
              {"seed.x", "leaves the goal range"});
  ExpectError([] { FromText(std::string(kGood) + "seed: {goal_distance: {min: 1, max: 2}}\n"); },
              {"seed.origin"});
  ExpectError([] { FromText(std::string(kGood) + "contacts: {pairs: [{robot: left_hnd}]}\n"); },
              {"contacts.pairs[0].robot", "did you mean 'left_hand'"});
}

TEST(TaskConfig, TargetRegionDefaultsToTheGoalSpace) {
  const auto task = FromText(kGood);
  EXPECT_EQ(task->spec().target.min, Eigen::Vector2d(-0.5, -1.8));
  EXPECT_EQ(task->spec().target.max, Eigen::Vector2d(2.5, 1.2));
  const auto part = FromText(std::string(kGood) + "target: {x: {min: 0.5, max: 2.0}}\n");
  EXPECT_EQ(part->spec().target.min, Eigen::Vector2d(0.5, -1.8));
  EXPECT_EQ(part->spec().target.max, Eigen::Vector2d(2.0, 1.2));
  EXPECT_TRUE(part->spec().target.Contains(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_FALSE(part->spec().target.Contains(Eigen::Vector2d(0.4, 0.0)));
  // Every shipped task names its target, inside its goal space.
  for (const std::string& name : TaskNames()) {
    const auto shipped = LoadTask(name);
    EXPECT_EQ(shipped->spec().target.min.size(), shipped->dims()) << name;
  }
  ExpectError([] { FromText(std::string(kGood) + "target: {x: {min: -1.0, max: 2.0}}\n"); },
              {"bad.yaml", "target.x", "leaves the goal range"});
  ExpectError([] { FromText(std::string(kGood) + "target: {x: {min: 2.0, max: 1.0}}\n"); },
              {"target.x", "must be less than"});
  ExpectError([] { FromText(std::string(kGood) + "target: {z: {min: 0, max: 1}}\n"); },
              {"unknown key 'target.z'"});
}

TEST(TaskConfig, ErrorsNameTheFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("dart_tasks_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << "task: kick\ngoal: {x: {min: 3, max: 2}, y: {min: -1.8, max: 1.2}}\n";
  ExpectError([&] { LoadTaskFile(path); }, {path.string(), "goal.x", "must be less than"});
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dart::tasks
