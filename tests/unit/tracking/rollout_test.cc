#include "dart/tracking/rollout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/resample.h"
#include "dart/robot/robot_model.h"
#include "dart/tracking/playback_tracker.h"
#include "test_clips.h"

namespace dart::tracking {
namespace {

using testing::DemoClip;
using testing::StandingClip;

// The first frame of a rollout is the reference's start state, exactly.
TEST(Rollout, StartsFromTheReferenceFrame) {
  const motion::Clip demo = DemoClip();
  sim::Scene scene;
  PlaybackTracker tracker;
  RolloutOptions options;
  options.start_frame = 10;
  options.max_frames = 5;
  const RolloutResult r = RunRollout(scene, tracker, demo, options);
  EXPECT_NEAR((r.rollout.root_pos.row(0) - demo.root_pos.row(10)).norm(), 0, 1e-9);
  EXPECT_NEAR((r.rollout.joint_pos.row(0) - demo.joint_pos.row(10)).norm(), 0, 1e-9);
  EXPECT_NEAR((r.rollout.object_pos.row(0) - demo.object_pos.row(10)).norm(), 0, 1e-9);
  EXPECT_EQ(r.rollout.metadata.at("rollout_tracker"), "playback");
}

// Stiff playback (kp x10: ~1000 N m/rad on the knees) of a standing reference stands for 2 s;
// the real gains do
// not hold the pose (facts.md: balance must come from the controller, not from stiffness).
TEST(Rollout, StiffPlaybackStandsRealGainsFall) {
  const motion::Clip standing = StandingClip(101);
  {
    sim::Scene scene;
    PlaybackOptions stiff;
    stiff.kp_scale = 10.0;
    PlaybackTracker tracker(stiff);
    const RolloutResult r = RunRollout(scene, tracker, standing);
    EXPECT_TRUE(r.completed) << r.reason;
    ASSERT_EQ(r.frames, 101);
    EXPECT_NEAR(r.tracked_duration, 2.0, 1e-9);
    EXPECT_NEAR(r.rollout.root_pos(100, 2), standing.root_pos(100, 2), 0.05);
    // Both feet on the floor, nothing else.
    EXPECT_EQ(r.rollout.contacts(100, 4), 1.0);
    EXPECT_EQ(r.rollout.contacts(100, 5), 1.0);
    EXPECT_EQ(r.rollout.contacts(100, 6), 0.0);
  }
  {
    sim::Scene scene;
    PlaybackTracker tracker;
    const RolloutResult r = RunRollout(scene, tracker, StandingClip(250));
    EXPECT_FALSE(r.completed);
    EXPECT_TRUE(r.fell);
    EXPECT_NE(r.reason.find("fell at frame"), std::string::npos) << r.reason;
    EXPECT_LT(r.tracked_duration, 4.9);
  }
}

// PD playback of the shared demo with the real gains falls early (facts.md: after about 1.2 s),
// without a simulation error although the demo's box starts 7 cm in the floor.
TEST(Rollout, PlaybackOfTheDemoFallsEarlyAndSaysWhy) {
  const motion::Clip demo = DemoClip();
  sim::Scene scene;
  PlaybackTracker tracker;
  const RolloutResult r = RunRollout(scene, tracker, demo);
  EXPECT_TRUE(r.fell);
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(r.sim_status.ok()) << r.sim_status.message;
  EXPECT_GT(r.tracked_duration, 0.5);
  EXPECT_LT(r.tracked_duration, 2.5);
  EXPECT_NE(r.reason.find("the reference"), std::string::npos) << r.reason;
  std::printf("playback on the demo: %s (tracked %.2f s of %.2f s)\n", r.reason.c_str(),
              r.tracked_duration, demo.duration());
}

TEST(Rollout, ReferenceAtTheWrongRateIsRejected) {
  motion::Clip demo = DemoClip();
  const motion::Clip slow = motion::Resample(demo, 30.0);
  sim::Scene scene;
  PlaybackTracker tracker;
  try {
    RunRollout(scene, tracker, slow);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("30 fps but the scene's control rate is 50 Hz"),
              std::string::npos)
        << e.what();
  }
}

// A non-finite command ends the rollout with a reason; it never throws or crashes.
TEST(Rollout, NonFiniteCommandEndsTheRolloutWithAReason) {
  class NanTracker : public Tracker {
   public:
    std::string name() const override { return "nan"; }
    void Reset(const motion::Clip&, int, const sim::Scene&) override {}
    sim::PdCommand Act(const sim::Scene& scene, int frame) override {
      sim::PdCommand cmd = sim::PdCommand::HoldDefault(scene.joints());
      if (frame >= 3) cmd.q[4] = std::nan("");
      return cmd;
    }
  };
  sim::Scene scene;
  NanTracker tracker;
  const RolloutResult r = RunRollout(scene, tracker, StandingClip(20));
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.sim_status.ok());
  EXPECT_EQ(r.frames, 3);
  EXPECT_NE(r.reason.find("simulation error at frame 3"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace dart::tracking
