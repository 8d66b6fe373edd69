#include "dart/motion/clip_io.h"

#include <gtest/gtest.h>

#include "dart/motion/g1_joints.h"
#include "dart/motion/npz.h"
#include "test_util.h"

namespace dart::motion {
namespace {

using testing::DemoNpz;
using testing::ExpectError;
using testing::TempDir;

void ExpectNear(const RowMatrix& a, const RowMatrix& b, double tol, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  if (a.size() == 0) return;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what;
}

void ExpectSameClip(const Clip& a, const Clip& b, double tol) {
  EXPECT_DOUBLE_EQ(a.fps, b.fps);
  ExpectNear(a.root_pos, b.root_pos, tol, "root_pos");
  ExpectNear(a.root_quat, b.root_quat, tol, "root_quat");
  ExpectNear(a.joint_pos, b.joint_pos, tol, "joint_pos");
  ExpectNear(a.object_pos, b.object_pos, tol, "object_pos");
  ExpectNear(a.object_quat, b.object_quat, tol, "object_quat");
  ExpectNear(a.contacts, b.contacts, tol, "contacts");
  EXPECT_EQ(a.contact_names, b.contact_names);
  EXPECT_EQ(a.body_names, b.body_names);
  ExpectNear(a.body_pos_w, b.body_pos_w, tol, "body_pos_w");
  ExpectNear(a.body_quat_w, b.body_quat_w, tol, "body_quat_w");
  ExpectNear(a.body_lin_vel_w, b.body_lin_vel_w, tol, "body_lin_vel_w");
  ExpectNear(a.body_ang_vel_w, b.body_ang_vel_w, tol, "body_ang_vel_w");
  EXPECT_EQ(a.metadata, b.metadata);
}

TEST(ClipIo, ReadsTheSharedDemo) {
  const Clip clip = ReadClipNpz(DemoNpz());
  EXPECT_EQ(clip.frames(), 325);
  EXPECT_DOUBLE_EQ(clip.fps, 50.0);
  EXPECT_NEAR(clip.duration(), 6.48, 1e-12);
  ASSERT_TRUE(clip.has_object());
  ASSERT_TRUE(clip.has_bodies());
  EXPECT_EQ(clip.num_bodies(), 52);
  EXPECT_EQ(clip.body_names.at(1), "pelvis");
  // The root columns of joint_pos are the pelvis body's pose.
  const int pelvis = clip.BodyIndex("pelvis");
  for (int t : {0, 100, 324}) {
    EXPECT_LT((clip.RootPos(t) - clip.BodyPos(t, pelvis)).norm(), 1e-6) << t;
    EXPECT_LT(clip.RootQuat(t).angularDistance(clip.BodyQuat(t, pelvis)), 1e-6) << t;
    EXPECT_NEAR(clip.RootQuat(t).norm(), 1.0, 1e-12);
  }
  // The box is picked at about (0.68, 0.49) and placed at about (0.30, -0.90) (facts.md).
  EXPECT_NEAR(clip.object_pos(0, 0), 0.68, 0.02);
  EXPECT_NEAR(clip.object_pos(0, 1), 0.49, 0.02);
  EXPECT_NEAR(clip.object_pos(324, 0), 0.30, 0.05);
  EXPECT_NEAR(clip.object_pos(324, 1), -0.90, 0.05);
  // Joint 0 of the file is left_hip_pitch_joint: the values land unchanged in column 0.
  const NpzEntries raw = ReadNpz(DemoNpz());
  const std::vector<double> jp = raw.at("joint_pos").ToDoubles();
  for (int j = 0; j < kG1NumJoints; ++j)
    EXPECT_DOUBLE_EQ(clip.joint_pos(10, j), jp[10 * 36 + 7 + j]);
}

TEST(ClipIo, DemoRoundTripThroughOurWriter) {
  const auto dir = TempDir();
  Clip demo = ReadClipNpz(DemoNpz());
  demo.metadata["task"] = "pick_and_place";
  demo.metadata["object_size"] = "0.471 0.459 0.408";
  WriteClipNpz(demo, dir / "ours.npz");
  const Clip back = ReadClipNpz(dir / "ours.npz");
  EXPECT_EQ(back.frames(), 325);
  ExpectSameClip(demo, back, 1e-6);

  // The file has the extended layout that holosoma/mjlab readers expect.
  const NpzEntries e = ReadNpz(dir / "ours.npz");
  EXPECT_EQ(e.at("joint_pos").shape, (std::vector<int64_t>{325, 36}));
  EXPECT_EQ(e.at("joint_vel").shape, (std::vector<int64_t>{325, 35}));
  EXPECT_EQ(e.at("fps").Descr(), "<i8");
  EXPECT_EQ(e.at("fps").shape, std::vector<int64_t>{1});
  EXPECT_EQ(e.at("joint_names").ToStrings().at(28), "right_wrist_yaw_joint");
  EXPECT_EQ(e.at("object_lin_vel_w").shape, (std::vector<int64_t>{325, 3}));
  EXPECT_EQ(e.at("metadata").ndim(), 0);
  // Our joint_vel's root block is the central difference of the root position.
  const std::vector<double> jv = e.at("joint_vel").ToDoubles();
  EXPECT_NEAR(jv[100 * 35 + 0], (demo.root_pos(101, 0) - demo.root_pos(99, 0)) * 25.0, 1e-9);
}

TEST(ClipIo, ReadsTheBeyondMimicLayout) {
  // joint_pos [T,29], no names: the root comes from body 0 of body_pos_w/body_quat_w.
  const auto dir = TempDir();
  const Clip demo = ReadClipNpz(DemoNpz());
  const int t = demo.frames();
  const int pelvis = demo.BodyIndex("pelvis");
  NpzEntries e;
  const int64_t fps = 50;
  e["fps"] = NpyArray::FromInt64s({1}, std::span<const int64_t>(&fps, 1));
  RowMatrix jp = demo.joint_pos;
  e["joint_pos"] = NpyArray::FromDoubles({t, 29}, std::span<const double>(jp.data(), jp.size()));
  e["joint_vel"] = e["joint_pos"];
  // Bodies from pelvis on, so body 0 is the pelvis (as in mjlab's files).
  const int b = demo.num_bodies() - pelvis;
  RowMatrix pos = demo.body_pos_w.rightCols(3 * b);
  RowMatrix quat = demo.body_quat_w.rightCols(4 * b);
  e["body_pos_w"] =
      NpyArray::FromDoubles({t, b, 3}, std::span<const double>(pos.data(), pos.size()));
  e["body_quat_w"] =
      NpyArray::FromDoubles({t, b, 4}, std::span<const double>(quat.data(), quat.size()));
  e["body_lin_vel_w"] =
      NpyArray::FromDoubles({t, b, 3}, std::span<const double>(pos.data(), pos.size()));
  e["body_ang_vel_w"] = e["body_lin_vel_w"];
  WriteNpz(dir / "bm.npz", e, true);
  const Clip clip = ReadClipNpz(dir / "bm.npz");
  EXPECT_EQ(clip.frames(), t);
  EXPECT_FALSE(clip.has_object());
  EXPECT_TRUE(clip.body_names.empty());
  ExpectNear(clip.root_pos, demo.root_pos, 1e-6, "root_pos");
  ExpectNear(clip.root_quat, demo.root_quat, 1e-6, "root_quat");
  ExpectNear(clip.joint_pos, demo.joint_pos, 0, "joint_pos");
}

TEST(ClipIo, MapsJointsByName) {
  // A file whose joints come in reverse order, with names saying so.
  const auto dir = TempDir();
  const int t = 4;
  RowMatrix jp(t, 36);
  std::vector<std::string> names;
  for (int j = 0; j < 29; ++j) names.push_back(std::string(kG1JointNames[28 - j]));
  for (int f = 0; f < t; ++f) {
    jp.block<1, 7>(f, 0) << 0, 0, 0.8, 1, 0, 0, 0;
    for (int j = 0; j < 29; ++j) jp(f, 7 + j) = 0.01 * (28 - j) + f;  // value = 0.01 * our index
  }
  NpzEntries e;
  const double fps = 30;
  e["fps"] = NpyArray::FromDoubles({}, std::span<const double>(&fps, 1));
  e["joint_pos"] = NpyArray::FromDoubles({t, 36}, std::span<const double>(jp.data(), jp.size()));
  e["joint_names"] = NpyArray::FromStrings({29}, names);
  WriteNpz(dir / "reversed.npz", e, false);
  const Clip clip = ReadClipNpz(dir / "reversed.npz");
  EXPECT_DOUBLE_EQ(clip.fps, 30);
  for (int f = 0; f < t; ++f) {
    for (int j = 0; j < 29; ++j) EXPECT_DOUBLE_EQ(clip.joint_pos(f, j), 0.01 * j + f);
  }

  names[3] = "left_knee";  // not a G1 joint name
  e["joint_names"] = NpyArray::FromStrings({29}, names);
  WriteNpz(dir / "unknown.npz", e, false);
  ExpectError([&] { ReadClipNpz(dir / "unknown.npz"); },
              {"unknown.npz", "'left_knee' is not a G1 29-DoF joint"});
}

TEST(ClipIo, ContactsAndMetadataRoundTrip) {
  const auto dir = TempDir();
  Clip clip;
  clip.fps = 25;
  const int t = 6;
  clip.root_pos = RowMatrix::Zero(t, 3);
  clip.root_quat = RowMatrix::Zero(t, 4);
  clip.root_quat.col(0).setOnes();
  clip.joint_pos = RowMatrix::Random(t, 29);
  clip.contacts = RowMatrix::Zero(t, 4);
  clip.contacts(2, 1) = 1;
  clip.contacts(5, 3) = 1;
  clip.contact_names = {"left_foot", "right_foot", "left_hand", "right_hand"};
  clip.metadata = {{"source", "synthetic"}, {"object_mass", "2.0"}};
  WriteClipNpz(clip, dir / "c.npz", false);
  const Clip back = ReadClipNpz(dir / "c.npz");
  ExpectSameClip(clip, back, 1e-12);
  EXPECT_EQ(ReadNpz(dir / "c.npz").at("contacts").Descr(), "|b1");
}

}  // namespace
}  // namespace dart::motion
