// Seed demonstrations: seeds are deterministic, the kick's foot meets the box; bad goals,
// unreachable keyframes and non-converging IK fail with errors that name the keyframe and the
// residual (default_seeds_test.cc checks every default seed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tasks/task_registry.h"

namespace dart::seeds {
namespace {

SeedOptions OptionsWith(const std::string& yaml) {
  return SeedOptions::FromConfig(Config::Parse(yaml, "<test>"));
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const robot::RobotModel& Robot() {
  static const robot::RobotModel robot = robot::RobotModel::Load();
  return robot;
}

TEST(Seeds, AreDeterministic) {
  const auto task = tasks::LoadTask("kick");
  const SeedOptions options = SeedOptions::Load();
  const Eigen::Vector2d goal(1.9, 0.3);
  const Seed a = MakeSeed(*task, goal, Robot(), options);
  const Seed b = MakeSeed(*task, goal, Robot(), options);
  EXPECT_EQ(a.clip.joint_pos, b.clip.joint_pos);
  EXPECT_EQ(a.clip.root_pos, b.clip.root_pos);
  EXPECT_EQ(a.clip.object_pos, b.clip.object_pos);
}

TEST(Seeds, KickStrikesTheBoxWithAFoot) {
  const auto task = tasks::LoadTask("kick");
  const Seed s = MakeSeed(*task, Eigen::Vector2d(1.6, -0.4), Robot(), SeedOptions::Load());
  // The task's expected contacts (derived from the poses) see a foot at the box.
  const tasks::ContactSchedule contacts = task->ExpectedContacts(s.clip);
  EXPECT_GT(contacts.expected.sum(), 0.0);
  // The box is still before the strike and at rest at the end.
  const int last = s.clip.frames() - 1;
  EXPECT_LT((s.clip.ObjectPos(last) - s.clip.ObjectPos(last - 5)).norm(), 1e-6);
  EXPECT_LT((s.clip.ObjectPos(10) - s.clip.ObjectPos(0)).norm(), 1e-9);
}

// The reach bends from the hips (body.hinge: pelvis pitched forward) instead of squatting; with
// the hinge off the pelvis stays near upright.
TEST(Seeds, PickPlaceReachBendsFromTheHips) {
  const auto task = tasks::LoadTask("pick_place");
  const Eigen::Vector2d goal(1.2, 0.3);
  auto max_tilt = [&](const SeedOptions& o) {
    const Seed s = MakeSeed(*task, goal, Robot(), o);
    double tilt = 0;
    for (int t = 0; t < s.clip.frames(); ++t) {
      const Eigen::Vector3d up = s.clip.RootQuat(t) * Eigen::Vector3d::UnitZ();
      tilt = std::max(tilt, std::acos(std::clamp(up.z(), -1.0, 1.0)));
    }
    return tilt;
  };
  const SeedOptions defaults = SeedOptions::Load();
  ASSERT_DOUBLE_EQ(defaults.body.hinge, 1.0);
  EXPECT_GT(max_tilt(defaults), 0.8);
  EXPECT_LT(max_tilt(OptionsWith("body: {hinge: 0.0}")), 0.6);
}

TEST(Seeds, GoalOutsideTheSeedRangeIsAnError) {
  const auto push = tasks::LoadTask("push");
  const SeedOptions options = SeedOptions::Load();
  const std::string far =
      ErrorOf([&] { MakeSeed(*push, Eigen::Vector2d(2.5, 1.0), Robot(), options); });
  EXPECT_NE(far.find("outside the seed distance range"), std::string::npos) << far;
  const std::string near =
      ErrorOf([&] { MakeSeed(*push, Eigen::Vector2d(0.9, 0.0), Robot(), options); });
  EXPECT_NE(near.find("0.400 m from the seed origin"), std::string::npos) << near;
  const auto handoff = tasks::LoadTask("handoff");
  const std::string high =
      ErrorOf([&] { MakeSeed(*handoff, Eigen::Vector2d(1.25, 0.4), Robot(), options); });
  EXPECT_NE(high.find("seed goal height = 1.25 is outside the seed range"), std::string::npos)
      << high;
  const std::string dims =
      ErrorOf([&] { MakeSeed(*push, Eigen::Vector3d(1, 0, 0), Robot(), options); });
  EXPECT_NE(dims.find("a goal has 2 values"), std::string::npos) << dims;
}

TEST(Seeds, UnreachableKeyframeNamesTheKeyframeAndTheResidual) {
  // Palms 1.6 m above the floor on a box lying on it: the keyframes with the palms on the box
  // cannot be solved; the worst one (the carry) is named with its residuals.
  const auto task = tasks::LoadTask("pick_place");
  const SeedOptions options = OptionsWith("body: {grasp_height: 1.6}\n");
  const std::string e =
      ErrorOf([&] { MakeSeed(*task, Eigen::Vector2d(1.2, 0.2), Robot(), options); });
  EXPECT_NE(e.find("keyframe 'carry'"), std::string::npos) << e;
  EXPECT_NE(e.find("is not reachable"), std::string::npos) << e;
  EXPECT_NE(e.find("left_palm position"), std::string::npos) << e;
  EXPECT_NE(e.find("(tolerance 0.02)"), std::string::npos) << e;
}

TEST(Seeds, NonConvergingIkIsAnError) {
  const auto task = tasks::LoadTask("push");
  const SeedOptions options = OptionsWith("ik: {max_iterations: 1, com_tolerance: 1.0e-6}\n");
  const std::string e =
      ErrorOf([&] { MakeSeed(*task, Eigen::Vector2d(1.6, 0.0), Robot(), options); });
  EXPECT_NE(e.find("keyframe '"), std::string::npos) << e;
  EXPECT_NE(e.find("IK did not converge after 1 iterations"), std::string::npos) << e;
}

TEST(Seeds, OptionsRejectUnknownKeysAndBadValues) {
  const std::string unknown = ErrorOf([] { OptionsWith("gait: {step_lenght: 0.2}\n"); });
  EXPECT_NE(unknown.find("step_lenght"), std::string::npos) << unknown;
  const std::string bad = ErrorOf([] { OptionsWith("gait: {step_length: 2.0}\n"); });
  EXPECT_NE(bad.find("step_length"), std::string::npos) << bad;
  const std::string lists =
      ErrorOf([] { OptionsWith("goals: {push: {distance: [1.0, 1.5], angle_deg: [0]}}\n"); });
  EXPECT_NE(lists.find("same length"), std::string::npos) << lists;
}

// tasks.<task> overrides win over the shared keys and over the built-in per-task defaults; a
// task without an override gets the shared value.
TEST(Seeds, TaskOverridesApplyToTheirTaskOnly) {
  const SeedOptions defaults = OptionsWith("");
  EXPECT_DOUBLE_EQ(defaults.ForTask("push").body.lean, 0.02);  // built in
  EXPECT_DOUBLE_EQ(defaults.ForTask("pick_place").body.lean, defaults.body.lean);
  EXPECT_DOUBLE_EQ(defaults.ForTask("handoff").script.lift, 1.0);  // built in
  EXPECT_DOUBLE_EQ(defaults.ForTask("kick").gait.weight_shift, 0.4);
  EXPECT_DOUBLE_EQ(defaults.ForTask("push").gait.weight_shift, defaults.gait.weight_shift);
  EXPECT_DOUBLE_EQ(defaults.ForTask("pick_place").script.lift, defaults.script.lift);

  const SeedOptions o = OptionsWith(
      "script: {lift: 0.9, settle: 0.4}\n"
      "tasks: {handoff: {script: {lift: 1.2}}, kick: {gait: {weight_shift: 0.5}}}\n");
  EXPECT_DOUBLE_EQ(o.ForTask("handoff").gait.weight_shift, 0.4);  // built in
  EXPECT_DOUBLE_EQ(o.ForTask("handoff").script.lift, 1.2);
  EXPECT_DOUBLE_EQ(o.ForTask("handoff").script.reach, 1.0);   // built in, not overridden
  EXPECT_DOUBLE_EQ(o.ForTask("handoff").script.settle, 0.4);  // shared
  EXPECT_DOUBLE_EQ(o.ForTask("pick_place").script.lift, 0.9);
  EXPECT_DOUBLE_EQ(o.ForTask("kick").gait.weight_shift, 0.5);
  EXPECT_DOUBLE_EQ(o.ForTask("push").gait.weight_shift, o.gait.weight_shift);

  // The override changes the clip: a slower hand-off lift makes a longer hand-off.
  const auto task = tasks::LoadTask("handoff");
  const Eigen::Vector2d goal(1.0, 0.35);
  const Seed fast = MakeSeed(*task, goal, Robot(), OptionsWith(""));
  const Seed slow =
      MakeSeed(*task, goal, Robot(), OptionsWith("tasks: {handoff: {script: {lift: 1.5}}}\n"));
  EXPECT_EQ(slow.clip.frames() - fast.clip.frames(), 25);  // 0.5 s at 50 fps
}

TEST(Seeds, TaskOverridesRejectUnknownTasksAndKeys) {
  const std::string task = ErrorOf([] { OptionsWith("tasks: {pusj: {}}\n"); });
  EXPECT_NE(task.find("tasks.pusj: not a seed task"), std::string::npos) << task;
  const std::string key = ErrorOf([] { OptionsWith("tasks: {push: {body: {leen: 0.0}}}\n"); });
  EXPECT_NE(key.find("tasks.push.body.leen"), std::string::npos) << key;
  const std::string value =
      ErrorOf([] { OptionsWith("tasks: {push: {script: {reach: 0.01}}}\n"); });
  EXPECT_NE(value.find(">= 0.05 s"), std::string::npos) << value;
}

// The registry: every script authors a registered task, its built-in goals lie in the task's
// seed range, configs/seeds reads goals.<task> with the keys of the script's goal form, and an
// unknown name gets the nearest one.
TEST(Seeds, ScriptRegistryCoversTheSeedTasks) {
  const std::vector<std::string> tasks_known = tasks::TaskNames();
  ASSERT_EQ(SeedScriptRegistry().size(), 4u);
  for (const SeedScript& script : SeedScriptRegistry()) {
    EXPECT_NE(std::find(tasks_known.begin(), tasks_known.end(), script.task), tasks_known.end())
        << script.task;
    EXPECT_NE(script.author, nullptr) << script.task;
    EXPECT_EQ(&FindSeedScript(script.task), &script);
    const auto task = tasks::LoadTask(script.task);
    const std::vector<Eigen::VectorXd> goals = DefaultSeedGoals(*task, OptionsWith(""));
    EXPECT_EQ(goals.size(), script.default_goals.size()) << script.task;
    for (const auto& g : goals) EXPECT_NO_THROW(RequireSeedGoal(*task, g)) << script.task;
  }
  EXPECT_EQ(SeedTaskNames(), (std::vector<std::string>{"push", "kick", "handoff", "pick_place"}));
  EXPECT_NE(FindSeedScript("handoff").correction, nullptr);  // the presenting-distance re-solve
  const SeedOptions o = OptionsWith(
      "goals: {handoff: {height: [1.0], distance: [0.38]}, kick: {distance: [1.5], angle_deg: "
      "[0]}}\n");
  ASSERT_EQ(o.goals.Of("handoff").size(), 1u);
  EXPECT_EQ(o.goals.Of("handoff")[0], Eigen::Vector2d(1.0, 0.38));
  EXPECT_EQ(o.goals.Of("kick")[0], Eigen::Vector2d(1.5, 0.0));
  EXPECT_EQ(o.goals.Of("push").size(), 4u);  // the built-in ones
  const std::string wrong_keys =
      ErrorOf([] { OptionsWith("goals: {handoff: {distance: [0.4], angle_deg: [0]}}\n"); });
  EXPECT_NE(wrong_keys.find("goals.handoff.height"), std::string::npos) << wrong_keys;
  const std::string near = ErrorOf([] { FindSeedScript("kik"); });
  EXPECT_NE(near.find("did you mean 'kick'"), std::string::npos) << near;
}

TEST(Seeds, UnknownTaskIsAnError) {
  const auto task = tasks::LoadTask("none");
  const std::string e =
      ErrorOf([&] { MakeSeed(*task, Eigen::Vector2d(1.0, 0.0), Robot(), SeedOptions::Load()); });
  EXPECT_NE(e.find("has no seed script"), std::string::npos) << e;
}

}  // namespace
}  // namespace dart::seeds
