#include "dart/motion/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>

#include "dart/motion/clip_io.h"
#include "test_util.h"

namespace dart::motion {
namespace {

using testing::DemoNpz;
using testing::ExpectError;
using testing::G1Xml;

// Bodies the demo's (holosoma) model and ours share, by name.
const char* const kSharedBodies[] = {
    "pelvis",
    "left_hip_pitch_link",
    "left_hip_roll_link",
    "left_hip_yaw_link",
    "left_knee_link",
    "left_ankle_pitch_link",
    "left_ankle_roll_link",
    "right_hip_pitch_link",
    "right_hip_roll_link",
    "right_hip_yaw_link",
    "right_knee_link",
    "right_ankle_pitch_link",
    "right_ankle_roll_link",
    "waist_yaw_link",
    "waist_roll_link",
    "torso_link",
    "left_shoulder_pitch_link",
    "left_shoulder_roll_link",
    "left_shoulder_yaw_link",
    "left_elbow_link",
    "left_wrist_roll_link",
    "left_wrist_pitch_link",
    "left_wrist_yaw_link",
    "right_shoulder_pitch_link",
    "right_shoulder_roll_link",
    "right_shoulder_yaw_link",
    "right_elbow_link",
    "right_wrist_roll_link",
    "right_wrist_pitch_link",
    "right_wrist_yaw_link",
};

// Bounds on the position error of each shared body over every frame (m). The pelvis, legs and
// waist yaw have identical kinematics in both models and agree to float precision. The demo was
// retargeted to the original G1 29-DoF, whose waist differs from rev 1.0 (our model, Unitree's
// rev_1_0 MJCF/URDF): waist roll joint 35 mm above the waist yaw (rev 1.0: 44 mm), torso frame
// 19 mm above the roll joint (rev 1.0: 0), shoulders 237.78 mm above the torso frame (247.78).
// So waist_roll_link sits 9 mm and torso_link about 10 mm apart by definition, while the
// shoulders (same total height) differ only through the waist pivots: a few mm.
double PositionBound(const std::string& body) {
  if (body == "waist_roll_link" || body == "torso_link") return 0.011;
  if (body.find("shoulder") != std::string::npos || body.find("elbow") != std::string::npos ||
      body.find("wrist") != std::string::npos) {
    return 0.006;
  }
  return 1e-4;
}
// Orientations agree everywhere (the waist offsets are pure translations).
constexpr double kMaxRotationError = 1e-4;  // rad

TEST(ForwardKinematics, ReproducesTheDemosBodyPositions) {
  const MjModelPtr model = LoadMjModel(G1Xml());
  const Clip demo = ReadClipNpz(DemoNpz());
  Clip ours = demo;
  ComputeForwardKinematics(model.get(), ours);
  ASSERT_EQ(ours.body_names.front(), "pelvis");  // body 0 = pelvis, as BeyondMimic expects
  EXPECT_EQ(ours.num_bodies(), model->nbody - 1);
  EXPECT_EQ(ours.body_lin_vel_w.cols(), ours.body_pos_w.cols());

  std::printf(
      "FK of the demo's root + joints, our model vs the demo's body_pos_w/body_quat_w "
      "(%d frames)\n",
      demo.frames());
  std::printf("%-28s %12s %12s %12s %10s\n", "body", "mean pos mm", "max pos mm", "max rot deg",
              "bound mm");
  double worst = 0;
  for (const char* name : kSharedBodies) {
    const int a = demo.BodyIndex(name);
    const int b = ours.BodyIndex(name);
    ASSERT_GE(a, 0) << name;
    ASSERT_GE(b, 0) << name;
    double sum = 0, max_pos = 0, max_rot = 0;
    for (int t = 0; t < demo.frames(); ++t) {
      const double e = (demo.BodyPos(t, a) - ours.BodyPos(t, b)).norm();
      sum += e;
      max_pos = std::max(max_pos, e);
      max_rot = std::max(max_rot, demo.BodyQuat(t, a).angularDistance(ours.BodyQuat(t, b)));
    }
    std::printf("%-28s %12.4f %12.4f %12.5f %10.1f\n", name, 1e3 * sum / demo.frames(),
                1e3 * max_pos, max_rot * 180.0 / std::numbers::pi, 1e3 * PositionBound(name));
    EXPECT_LE(max_pos, PositionBound(name)) << name;
    EXPECT_LE(max_rot, kMaxRotationError) << name;
    worst = std::max(worst, max_pos);
  }
  std::printf(
      "worst position error %.3f mm (bounds: 0.1 mm pelvis/legs/waist yaw, 11 mm waist "
      "roll/torso, 6 mm arms)\n",
      1e3 * worst);
}

TEST(ForwardKinematics, VelocitiesAreFiniteDifferences) {
  const MjModelPtr model = LoadMjModel(G1Xml());
  Clip clip = ReadClipNpz(DemoNpz());
  ComputeForwardKinematics(model.get(), clip);
  const int torso = clip.BodyIndex("torso_link");
  const int t = 100;
  const Eigen::Vector3d fd = (clip.BodyPos(t + 1, torso) - clip.BodyPos(t - 1, torso)) * 25.0;
  EXPECT_LT((clip.body_lin_vel_w.block<1, 3>(t, 3 * torso).transpose() - fd).norm(), 1e-9);
  // The angular velocity integrates the orientation forward over two frames.
  const Eigen::Vector3d w = clip.body_ang_vel_w.block<1, 3>(t, 3 * torso).transpose();
  const Eigen::Quaterniond step(Eigen::AngleAxisd(w.norm() * 0.04, w.normalized()));
  const Eigen::Quaterniond predicted = step * clip.BodyQuat(t - 1, torso);
  EXPECT_LT(predicted.angularDistance(clip.BodyQuat(t + 1, torso)), 1e-9);
}

TEST(ForwardKinematics, ModelErrors) {
  ExpectError([] { LoadMjModel("/nonexistent/g1.xml"); }, {"/nonexistent/g1.xml", "not found"});
  const auto dir = testing::TempDir();
  {
    std::ofstream out(dir / "arm.xml");
    out << "<mujoco><worldbody><body name=\"b\"><freejoint/><geom size=\"0.1\"/>"
           "<body name=\"c\"><joint name=\"left_hip_pitch_joint\"/><geom size=\"0.1\"/>"
           "</body></body></worldbody></mujoco>";
  }
  const MjModelPtr small = LoadMjModel(dir / "arm.xml");
  Clip clip = ReadClipNpz(DemoNpz());
  ExpectError([&] { ComputeForwardKinematics(small.get(), clip); },
              {"no joint named 'left_hip_roll_joint'"});
  {
    std::ofstream out(dir / "bad.xml");
    out << "<mujoco><worldbody><body><geom size=\"oops\"/></body></worldbody></mujoco>";
  }
  ExpectError([&] { LoadMjModel(dir / "bad.xml"); }, {"bad.xml", "MuJoCo cannot load"});
}

}  // namespace
}  // namespace dart::motion
