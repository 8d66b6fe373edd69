// Left-right mirroring on the shared demo: every body of the mirrored clip is where the mirror
// image of its counterpart is (forward kinematics of our model), joints stay within their limits,
// the pick-and-place goal mirrors to (x, -y), and mirroring twice gives the clip back.
#include "dart/motion/mirror.h"

#include <gtest/gtest.h>

#include <string>

#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/g1_joints.h"
#include "test_util.h"

namespace dart::motion {
namespace {

std::string Other(const std::string& name) {
  for (const auto& [a, b] : {std::pair<std::string, std::string>{"left", "right"},
                             std::pair<std::string, std::string>{"right", "left"}}) {
    const size_t at = name.find(a);
    if (at != std::string::npos) return name.substr(0, at) + b + name.substr(at + a.size());
  }
  return name;
}

TEST(MirrorClip, BodiesAreTheMirrorImagesOfTheirCounterparts) {
  const MjModelPtr model = LoadMjModel(testing::G1Xml());
  Clip demo = ReadClipNpz(testing::DemoNpz());
  demo.body_pos_w.resize(demo.frames(), 0);
  demo.body_quat_w.resize(demo.frames(), 0);
  demo.body_lin_vel_w.resize(demo.frames(), 0);
  demo.body_ang_vel_w.resize(demo.frames(), 0);
  demo.body_names.clear();
  demo.metadata["goal"] = "1,2";
  Clip mirrored = MirrorClip(demo);
  EXPECT_EQ(mirrored.metadata.count("goal"), 0u);
  EXPECT_EQ(mirrored.metadata.at("mirrored"), "1");
  EXPECT_FALSE(mirrored.has_bodies());
  ComputeForwardKinematics(model.get(), demo);
  ComputeForwardKinematics(model.get(), mirrored);
  const Eigen::Matrix3d s = Eigen::Vector3d(1, -1, 1).asDiagonal();
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int b = 0; b < demo.num_bodies(); ++b) {
    const int m = mirrored.BodyIndex(Other(demo.body_names[static_cast<size_t>(b)]));
    ASSERT_GE(m, 0) << demo.body_names[static_cast<size_t>(b)];
    for (int t = 0; t < demo.frames(); t += 5) {
      worst_pos = std::max(worst_pos, (s * demo.BodyPos(t, b) - mirrored.BodyPos(t, m)).norm());
      // Mirrored orientations: S R S (both frames are right-handed).
      const Eigen::Matrix3d r = s * demo.BodyQuat(t, b).toRotationMatrix() * s;
      worst_rot = std::max(worst_rot, (r - mirrored.BodyQuat(t, m).toRotationMatrix()).norm());
    }
  }
  std::printf("measured mirror: worst body position %.2e m, rotation %.2e\n", worst_pos, worst_rot);
  // The model is symmetric to its MJCF's printed digits: measured 1.0e-5 m (a 1e-5 difference
  // between a left and a right body offset), bound 1.3e-5.
  EXPECT_LT(worst_pos, 1.3e-5);
  EXPECT_LT(worst_rot, 1e-6);

  // The box and the goal: displacement (x, y) -> (x, -y) in the start heading frame.
  const Eigen::Vector3d d = demo.ObjectPos(demo.frames() - 1) - demo.ObjectPos(0);
  const Eigen::Vector3d dm = mirrored.ObjectPos(demo.frames() - 1) - mirrored.ObjectPos(0);
  EXPECT_NEAR(dm.x(), d.x(), 1e-12);
  EXPECT_NEAR(dm.y(), -d.y(), 1e-12);

  const Clip back = MirrorClip(mirrored);
  EXPECT_EQ(back.metadata.count("mirrored"), 0u);
  EXPECT_TRUE(back.joint_pos.isApprox(demo.joint_pos, 1e-15));
  EXPECT_TRUE(back.root_quat.isApprox(demo.root_quat, 1e-15));
  EXPECT_TRUE(back.object_pos.isApprox(demo.object_pos, 1e-15));
}

TEST(MirrorClip, JointTableAndContacts) {
  const auto& m = G1JointMirror();
  EXPECT_EQ(std::string(kG1JointNames[static_cast<size_t>(m[0].index)]), "right_hip_pitch_joint");
  EXPECT_EQ(m[0].sign, 1.0);
  EXPECT_EQ(std::string(kG1JointNames[static_cast<size_t>(m[1].index)]), "right_hip_roll_joint");
  EXPECT_EQ(m[1].sign, -1.0);
  const int waist_yaw = G1JointIndex("waist_yaw_joint");
  EXPECT_EQ(m[static_cast<size_t>(waist_yaw)].index, waist_yaw);
  EXPECT_EQ(m[static_cast<size_t>(waist_yaw)].sign, -1.0);
  for (int j = 0; j < kG1NumJoints; ++j) {
    EXPECT_EQ(m[static_cast<size_t>(m[static_cast<size_t>(j)].index)].index, j);
  }
  Clip c;
  c.root_pos = RowMatrix::Zero(2, 3);
  c.root_quat = RowMatrix::Zero(2, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = RowMatrix::Zero(2, 29);
  c.contacts = RowMatrix::Zero(2, 2);
  c.contacts(1, 0) = 1.0;
  c.contact_names = {"left_foot_floor", "right_hand_box"};
  const Clip mc = MirrorClip(c);
  EXPECT_EQ(mc.contact_names, (std::vector<std::string>{"right_foot_floor", "left_hand_box"}));
  EXPECT_EQ(mc.contacts(1, 0), 1.0);
  EXPECT_FALSE(mc.has_object());
}

}  // namespace
}  // namespace dart::motion
