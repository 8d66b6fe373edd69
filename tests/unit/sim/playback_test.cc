// PD playback of the shared demo's joints (50 fps = one frame per control step) from its first
// frame, real gains: the scene runs without a SimError despite the demo's box starting 7 cm in
// the floor and in the hands, and the fall detector stops it at about the time facts.md reports
// (1.2 s).
#include <gtest/gtest.h>

#include "dart/motion/finite_difference.h"
#include "dart/sim/contacts.h"
#include "dart/sim/fall_detector.h"
#include "test_util.h"

namespace dart::sim {
namespace {

TEST(Playback, DemoWithRealGainsFallsAfterAboutOneSecond) {
  const motion::Clip clip = motion::ReadClip(testing::DemoPath());
  ASSERT_DOUBLE_EQ(clip.fps, 50.0);
  Scene scene(testing::Options(true));
  ASSERT_DOUBLE_EQ(scene.control_dt(), 1.0 / clip.fps);
  const motion::RowMatrix joint_vel = motion::Differentiate(clip.joint_pos, clip.fps);
  scene.SetState(clip, 0);
  ASSERT_TRUE(scene.status().ok()) << scene.status().message;
  const FallDetector detector;
  double fall_time = -1;
  std::string reason;
  int hand_box_steps = 0;
  for (int f = 1; f < clip.frames(); ++f) {
    JointVector q, dq;
    for (int j = 0; j < kNumJoints; ++j) {
      q[j] = clip.joint_pos(f, j);
      dq[j] = joint_vel(f, j);
    }
    PdCommand cmd = PdCommand::Hold(scene.joints(), q);
    cmd.dq = dq;
    const StepResult r = scene.Step(cmd);
    ASSERT_TRUE(r.status.ok()) << "frame " << f << ": " << r.status.message;
    hand_box_steps += QueryContacts(scene).hand_box();
    const FallCheck c = detector.Check(scene, FallReference::FromClip(clip, f));
    if (c.fallen) {
      fall_time = f / clip.fps;
      reason = c.reason;
      break;
    }
  }
  std::printf("demo playback, real gains: fall at %.2f s (%s), hand-box contact in %d steps\n",
              fall_time, reason.c_str(), hand_box_steps);
  ASSERT_GT(fall_time, 0) << "the PD playback did not fall";
  EXPECT_GT(fall_time, 0.5);
  EXPECT_LT(fall_time, 2.5);
}

}  // namespace
}  // namespace dart::sim
