#include "dart/motion/resample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dart/motion/finite_difference.h"

namespace dart::motion {
namespace {

// A known motion: root moves on a line at 0.5 m/s and yaws at 1 rad/s; joint j = 0.1 j t;
// the object rotates about x at 2 rad/s.
Clip Analytic(double fps, double seconds) {
  const int t = static_cast<int>(std::round(seconds * fps)) + 1;
  Clip c;
  c.fps = fps;
  c.root_pos.resize(t, 3);
  c.root_quat.resize(t, 4);
  c.joint_pos.resize(t, 29);
  c.object_pos.resize(t, 3);
  c.object_quat.resize(t, 4);
  c.contacts.resize(t, 1);
  c.contact_names = {"left_foot"};
  for (int f = 0; f < t; ++f) {
    const double time = f / fps;
    c.root_pos.row(f) << 0.5 * time, 0.0, 0.8;
    QuatToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(1.0 * time, Eigen::Vector3d::UnitZ())),
               c.root_quat.row(f).data());
    for (int j = 0; j < 29; ++j) c.joint_pos(f, j) = 0.1 * j * time;
    c.object_pos.row(f) << 1.0, time, 0.2 + 0.1 * time;
    QuatToWxyz(Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * time, Eigen::Vector3d::UnitX())),
               c.object_quat.row(f).data());
    c.contacts(f, 0) = time < 0.5 ? 1.0 : 0.0;
  }
  return c;
}

TEST(Resample, AnalyticMotion30To50) {
  const Clip in = Analytic(30, 2.0);  // 61 frames
  const Clip out = Resample(in, 50);
  EXPECT_EQ(out.frames(), 101);
  EXPECT_DOUBLE_EQ(out.fps, 50);
  for (int k = 0; k < out.frames(); ++k) {
    const double time = k / 50.0;
    // Linear motions are reproduced exactly by lerp, constant-rate rotations by slerp.
    EXPECT_NEAR(out.root_pos(k, 0), 0.5 * time, 1e-12);
    EXPECT_NEAR(out.joint_pos(k, 28), 2.8 * time, 1e-12);
    EXPECT_NEAR(out.object_pos(k, 2), 0.2 + 0.1 * time, 1e-12);
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(time, Eigen::Vector3d::UnitZ()));
    EXPECT_LT(out.RootQuat(k).angularDistance(yaw), 1e-9) << k;
    const Eigen::Quaterniond roll(Eigen::AngleAxisd(2 * time, Eigen::Vector3d::UnitX()));
    EXPECT_LT(out.ObjectQuat(k).angularDistance(roll), 1e-9) << k;
    EXPECT_NEAR(out.RootQuat(k).norm(), 1.0, 1e-12);
  }
  EXPECT_EQ(out.contacts(0, 0), 1.0);
  EXPECT_EQ(out.contacts(100, 0), 0.0);
  // Unchanged rate returns the same clip.
  EXPECT_EQ(Resample(in, 30).frames(), in.frames());
}

TEST(Resample, SlerpTakesTheShortPath) {
  Clip c = Analytic(10, 0.1);  // 2 frames
  // Frame 1 is a 0.2 rad yaw stored as -q: slerp must not take the long way round.
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  QuatToWxyz(a, c.root_quat.row(0).data());
  Eigen::Quaterniond neg_b = b;
  neg_b.coeffs() = -neg_b.coeffs();
  QuatToWxyz(neg_b, c.root_quat.row(1).data());
  const Clip out = Resample(c, 20);  // frame 1 halfway
  ASSERT_EQ(out.frames(), 3);
  const Eigen::Quaterniond half(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(out.RootQuat(1).angularDistance(half), 1e-9);
}

TEST(FiniteDifference, AnalyticVelocities) {
  const Clip c = Analytic(50, 1.0);
  const RowMatrix v = Differentiate(c.root_pos, c.fps);
  const RowMatrix w = AngularVelocities(c.root_quat, c.fps);
  const RowMatrix wo = AngularVelocities(c.object_quat, c.fps);
  for (int f = 0; f < c.frames(); ++f) {
    EXPECT_NEAR(v(f, 0), 0.5, 1e-9);
    EXPECT_NEAR(w(f, 2), 1.0, 1e-9);
    EXPECT_NEAR(w(f, 0), 0.0, 1e-9);
    EXPECT_NEAR(wo(f, 0), 2.0, 1e-9);
  }
}

}  // namespace
}  // namespace dart::motion
