// The temporal low-pass filter of generated clips: a ramp keeps its shape, frame-to-frame jitter
// goes, orientations stay unit quaternions, sigma 0 changes nothing.
#include "dart/motion/smooth.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dart::motion {
namespace {

Clip JitteryRamp(int frames) {
  Clip c;
  c.root_pos = RowMatrix::Zero(frames, 3);
  c.root_quat = RowMatrix::Zero(frames, 4);
  c.joint_pos = RowMatrix::Zero(frames, 29);
  c.object_pos = RowMatrix::Zero(frames, 3);
  c.object_quat = RowMatrix::Zero(frames, 4);
  for (int t = 0; t < frames; ++t) {
    const double jitter = (t % 2 == 0 ? 0.05 : -0.05);
    c.root_pos(t, 0) = 0.01 * t + jitter;
    c.joint_pos(t, 3) = 0.5 + 0.005 * t + jitter;
    const double yaw = 0.01 * t + jitter;  // about z
    c.root_quat.row(t) << std::cos(yaw / 2), 0, 0, std::sin(yaw / 2);
    c.object_quat.row(t) << -1, 0, 0, 0;  // the identity, on the other hemisphere
  }
  c.metadata["goal"] = "1,2";
  return c;
}

TEST(SmoothClip, RemovesJitterKeepsTheRamp) {
  const Clip c = JitteryRamp(100);
  const Clip s = SmoothClip(c, 2.0);
  double worst_joint = 0.0, worst_root = 0.0, worst_yaw = 0.0;
  for (int t = 10; t < 90; ++t) {  // away from the clamped edges
    worst_joint = std::max(worst_joint, std::abs(s.joint_pos(t, 3) - (0.5 + 0.005 * t)));
    worst_root = std::max(worst_root, std::abs(s.root_pos(t, 0) - 0.01 * t));
    const double yaw = 2.0 * std::atan2(s.root_quat(t, 3), s.root_quat(t, 0));
    worst_yaw = std::max(worst_yaw, std::abs(yaw - 0.01 * t));
  }
  std::printf("measured smoothing of a +-0.05 jitter: joint %.2e, root %.2e, yaw %.2e\n",
              worst_joint, worst_root, worst_yaw);
  // Measured 3.8e-5 for each (from the jitter's 0.05): bound 5e-5.
  EXPECT_LT(worst_joint, 5e-5);
  EXPECT_LT(worst_root, 5e-5);
  EXPECT_LT(worst_yaw, 5e-5);
  for (int t = 0; t < s.frames(); ++t) {
    EXPECT_NEAR(s.root_quat.row(t).norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(s.object_quat(t, 0)), 1.0, 1e-12);
  }
  EXPECT_EQ(s.metadata.at("goal"), "1,2");
  const Clip same = SmoothClip(c, 0.0);
  EXPECT_TRUE(same.joint_pos.isApprox(c.joint_pos));
}

}  // namespace
}  // namespace dart::motion
