#include "dart/motion/clip_stats.h"

#include <gtest/gtest.h>

#include "dart/motion/clip_io.h"
#include "test_util.h"

namespace dart::motion {
namespace {

TEST(ClipStats, SyntheticClipAgainstLimits) {
  Clip c;
  c.fps = 10;
  const int t = 11;
  c.root_pos = RowMatrix::Zero(t, 3);
  c.root_quat = RowMatrix::Zero(t, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = RowMatrix::Zero(t, 29);
  for (int f = 0; f < t; ++f) {
    c.root_pos.row(f) << 0.1 * f, 0, 0.7 + 0.01 * f;
    c.joint_pos(f, 3) = 0.2 * f;  // left knee 0 .. 2.0
  }
  c.contacts = RowMatrix::Zero(t, 1);
  c.contacts.topRows(4).setOnes();
  c.contact_names = {"left_foot"};
  JointLimits limits;
  limits.lower = Eigen::VectorXd::Constant(29, -1.0);
  limits.upper = Eigen::VectorXd::Constant(29, 1.5);
  const ClipStats s = ComputeClipStats(c, &limits);
  EXPECT_EQ(s.frames, 11);
  EXPECT_DOUBLE_EQ(s.duration, 1.0);
  EXPECT_NEAR(s.root.path_length_xy, 1.0, 1e-12);
  EXPECT_NEAR(s.root.displacement_xy, 1.0, 1e-12);
  EXPECT_NEAR(s.root.min_z, 0.7, 1e-12);
  EXPECT_NEAR(s.root.max_z, 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(s.joints[3].max, 2.0);
  EXPECT_EQ(s.joints[3].violation_frames, 3);  // 1.6, 1.8, 2.0 exceed 1.5: frames 8, 9, 10
  EXPECT_NEAR(s.joints[3].worst_excess, 0.5, 1e-12);
  EXPECT_EQ(s.joints[0].violation_frames, 0);
  EXPECT_FALSE(s.object.has_value());
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_NEAR(s.contacts[0].fraction, 4.0 / 11.0, 1e-12);
}

TEST(ClipStats, DemoWithTheG1Model) {
  const MjModelPtr model = LoadMjModel(testing::G1Xml());
  const JointLimits limits = G1JointLimits(model.get());
  const Clip demo = ReadClipNpz(testing::DemoNpz());
  const ClipStats s = ComputeClipStats(demo, &limits);
  ASSERT_TRUE(s.object.has_value());
  // The box is carried from about (0.68, 0.49) to (0.30, -0.90): 1.44 m apart.
  EXPECT_NEAR(s.object->displacement_xy, 1.44, 0.1);
  EXPECT_GT(s.object->max_z, s.object->start.z() + 0.3);  // lifted
  EXPECT_NEAR(s.root.min_z, 0.49, 0.03);                  // the deep squat (facts.md)
  for (const auto& j : s.joints) {
    EXPECT_LT(j.lower, j.upper) << j.name;
    EXPECT_TRUE(std::isfinite(j.lower)) << j.name;
  }
}

}  // namespace
}  // namespace dart::motion
