// The fall detector compares with the reference: a deep but correct squat is no fall, a pelvis
// 0.25 m below the reference or a torso 60 deg off it is.
#include "dart/sim/fall_detector.h"

#include <gtest/gtest.h>

#include <numbers>

#include "dart/core/error.h"
#include "test_util.h"

namespace dart::sim {
namespace {

using testing::DemoPath;
using testing::Options;

TEST(FallDetector, MatchingTheReferenceIsNoFallEvenBentOver) {
  const motion::Clip clip = motion::ReadClip(DemoPath());
  Scene scene(Options(true));
  const FallDetector detector;
  double max_tilt = 0.0;
  for (int frame = 0; frame < clip.frames(); frame += 10) {
    scene.SetState(clip, frame);
    const FallReference ref = FallReference::FromClip(clip, frame);
    ASSERT_TRUE(ref.torso_quat.has_value());
    const FallCheck c = detector.Check(scene, ref);
    EXPECT_FALSE(c.fallen) << "frame " << frame << ": " << c.reason;
    EXPECT_LT(c.torso_angle_error, 1e-3);  // the clip's torso is the FK of its joints
    const Eigen::Quaterniond torso = scene.BodyQuat(scene.ids().bodies.torso);
    max_tilt = std::max(max_tilt, std::acos(std::clamp(torso.toRotationMatrix()(2, 2), -1.0, 1.0)));
  }
  // The demo bends far over: an upright-based test would call that a fall.
  EXPECT_GT(max_tilt, 60.0 * std::numbers::pi / 180.0);
}

TEST(FallDetector, PelvisDropAndOrientationErrorsAreFallsWithAReason) {
  Scene scene(Options(false));
  const FallReference ref = FallReference::FromScene(scene);
  const FallDetector detector;
  EXPECT_FALSE(detector.Check(scene, ref).fallen);

  mjData* d = scene.mutable_data();
  d->qpos[2] -= 0.2;
  mj_forward(scene.model(), d);
  EXPECT_FALSE(detector.Check(scene, ref).fallen);
  d->qpos[2] -= 0.1;
  mj_forward(scene.model(), d);
  FallCheck c = detector.Check(scene, ref);
  EXPECT_TRUE(c.fallen);
  EXPECT_NEAR(c.pelvis_drop, 0.3, 1e-9);
  EXPECT_NE(c.reason.find("pelvis 0.300 m below the reference"), std::string::npos) << c.reason;

  // Tilt the whole robot 70 deg about x: torso and pelvis both off; torso is reported.
  scene.ResetToDefault();
  const Eigen::Quaterniond tilt(
      Eigen::AngleAxisd(70.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()));
  d->qpos[3] = tilt.w();
  d->qpos[4] = tilt.x();
  d->qpos[5] = tilt.y();
  d->qpos[6] = tilt.z();
  mj_forward(scene.model(), d);
  c = detector.Check(scene, ref);
  EXPECT_TRUE(c.fallen);
  EXPECT_NEAR(c.pelvis_angle_error, 70.0 * std::numbers::pi / 180.0, 1e-9);
  EXPECT_NE(c.reason.find("torso orientation 70.0 deg"), std::string::npos) << c.reason;

  // 50 deg is inside the default threshold, outside a 45 deg one.
  const Eigen::Quaterniond small(
      Eigen::AngleAxisd(50.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()));
  d->qpos[3] = small.w();
  d->qpos[4] = small.x();
  d->qpos[5] = small.y();
  d->qpos[6] = small.z();
  mj_forward(scene.model(), d);
  EXPECT_FALSE(detector.Check(scene, ref).fallen);
  FallThresholds strict;
  strict.max_orientation_error = 45.0 * std::numbers::pi / 180.0;
  EXPECT_TRUE(FallDetector(strict).Check(scene, ref).fallen);

  // Without a torso reference only the pelvis orientation counts.
  FallReference pelvis_only = ref;
  pelvis_only.torso_quat.reset();
  c = FallDetector(strict).Check(scene, pelvis_only);
  EXPECT_NE(c.reason.find("pelvis orientation"), std::string::npos) << c.reason;
}

TEST(FallDetector, FrameOutOfRangeIsAnError) {
  const motion::Clip clip = motion::ReadClip(DemoPath());
  EXPECT_THROW(FallReference::FromClip(clip, clip.frames()), Error);
}

}  // namespace
}  // namespace dart::sim
