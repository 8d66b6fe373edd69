#include "dart/tracking/tracker.h"

#include <gtest/gtest.h>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/policy/mlp_policy.h"
#include "dart/robot/robot_model.h"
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

}  // namespace
}  // namespace dart::tracking
