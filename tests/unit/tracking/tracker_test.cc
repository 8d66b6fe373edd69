#include "dart/tracking/tracker.h"

#include <gtest/gtest.h>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/policy/mlp_policy.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"
#include "dart/tracking/rollout.h"
#include "test_clips.h"

namespace dart::tracking {
namespace {

using testing::DemoClip;
using testing::StandingClip;

// Every registered tracker runs on a short real clip and returns well-formed commands and a
// well-formed rollout (style.md: one test that runs them all).
// (The policy tracker needs a checkpoint: a fresh, untrained one.)
TEST(TrackerRegistry, EveryTrackerRunsOnAShortClip) {
  const motion::Clip demo = DemoClip();
  ASSERT_FALSE(TrackerNames().empty());
  const std::filesystem::path policy = test_support::MakeTempDir("tracker_registry") / "p.npz";
  policy::MlpPolicy::Init(policy::ObservationSet::kBeyondMimic, {64, 32}, sim::Scene().joints(), 1)
      .Save(policy);
  for (const std::string& name : TrackerNames()) {
    SCOPED_TRACE(name);
    sim::Scene scene;
    std::unique_ptr<Tracker> tracker =
        name == "policy"
            ? MakeTracker(name, Config::Parse("checkpoint: " + policy.string(), "test"))
            : MakeTracker(name);
    EXPECT_EQ(tracker->name(), name);
    RolloutOptions options;
    options.max_frames = 25;
    const RolloutResult r = RunRollout(scene, *tracker, demo, options);
    EXPECT_GE(r.frames, 2);
    EXPECT_LE(r.frames, 25);
    EXPECT_EQ(r.rollout.frames(), r.frames);
    EXPECT_EQ(r.rollout.joint_pos.cols(), 29);
    EXPECT_EQ(r.rollout.contacts.cols(), static_cast<int>(RolloutContactNames().size()));
    EXPECT_TRUE(r.rollout.has_object());
    EXPECT_TRUE(r.rollout.joint_pos.allFinite());
    EXPECT_TRUE(r.sim_status.ok()) << r.sim_status.message;
  }
}

TEST(TrackerRegistry, UnknownNameSuggestsNearest) {
  try {
    MakeTracker("playbak");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'playback'?"), std::string::npos)
        << e.what();
  }
}

TEST(TrackerRegistry, UnknownConfigKeyIsReported) {
  const Config cfg = Config::Parse("kp_scal: 2\n", "tracker.yaml");
  try {
    MakeTracker("playback", cfg);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'kp_scale'?"), std::string::npos)
        << e.what();
  }
}

TEST(TrackerRegistry, TaskTrackerOptionsLieUnderTheUsersOverrides) {
  // configs/tasks/push.yaml tracks pushes with the measured hand forces; other tasks keep the
  // tracker's defaults; a user's config wins over the task's key by key.
  const auto push = tasks::LoadTask("push");
  const auto pick = tasks::LoadTask("pick_place");
  EXPECT_EQ(TaskTrackerConfig("wbc", *push).GetString("hand_forces"), "measured");
  EXPECT_FALSE(TaskTrackerConfig("wbc", *pick).Has("hand_forces"));
  EXPECT_FALSE(TaskTrackerConfig("playback", *push).Has("hand_forces"));
  const Config user = Config::Parse("hand_forces: model\nfilter: false\n", "user.yaml");
  const Config merged = TaskTrackerConfig("wbc", *push, user);
  EXPECT_EQ(merged.GetString("hand_forces"), "model");
  EXPECT_FALSE(merged.GetBool("filter"));
  EXPECT_NE(MakeTracker("wbc", *push, user), nullptr);
  // A bad key of either layer is reported with its origin.
  test_support::ExpectError(
      [&] { MakeTracker("wbc", *push, Config::Parse("hand_force: model\n", "user.yaml")); },
      {"hand_force"});
  const auto typo = tasks::LoadTask("push", {"tracker_options.wbcc.filter=false"});
  test_support::ExpectError([&] { MakeTracker("wbc", *typo); },
                            {"tracker_options.wbcc", "did you mean 'wbc'?"});
  const auto bad_value = tasks::LoadTask("push", {"tracker_options.wbc.hand_forces=gripped"});
  test_support::ExpectError([&] { MakeTracker("wbc", *bad_value); },
                            {"push.yaml (tracker_options.wbc)", "gripped"});
}

}  // namespace
}  // namespace dart::tracking
