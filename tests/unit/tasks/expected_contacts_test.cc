#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/tasks/task_registry.h"
#include "test_util.h"

namespace dart::tasks {
namespace {

using testing::ExpectError;
using testing::LinearClip;

std::vector<std::string> Labels(const Task& task) {
  std::vector<std::string> out;
  for (const auto& p : task.spec().contacts) out.push_back(p.Label());
  return out;
}

TEST(ExpectedContacts, PairsPerTask) {
  EXPECT_EQ(Labels(*LoadTask("push")),
            (std::vector<std::string>{"left_hand_box", "right_hand_box"}));
  EXPECT_EQ(Labels(*LoadTask("kick")),
            (std::vector<std::string>{"left_foot_box", "right_foot_box"}));
  EXPECT_EQ(Labels(*LoadTask("handoff")),
            (std::vector<std::string>{"left_hand_box", "right_hand_box"}));
  EXPECT_EQ(Labels(*LoadTask("pick_place")),
            (std::vector<std::string>{"left_hand_box", "right_hand_box"}));
  EXPECT_TRUE(LoadTask("none")->spec().contacts.empty());
  EXPECT_EQ(LoadTask("pick_place")->spec().contacts[0].phase, ContactPhase::kAirborne);
  EXPECT_EQ(LoadTask("push")->spec().contacts[0].phase, ContactPhase::kNear);
}

// Every contact name maps to a body and a collision geom of the robot model, and the probe
// point is that geom's centre.
TEST(ExpectedContacts, NamesMapToTheRobotModel) {
  const auto model =
      motion::LoadMjModel(std::filesystem::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof.xml");
  for (const ContactBody& cb : ContactBodies()) {
    SCOPED_TRACE(cb.name);
    const int body = mj_name2id(model.get(), mjOBJ_BODY, cb.body);
    const int geom = mj_name2id(model.get(), mjOBJ_GEOM, cb.geom);
    ASSERT_GE(body, 0);
    ASSERT_GE(geom, 0);
    EXPECT_EQ(model->geom_bodyid[geom], body);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(model->geom_pos[3 * geom + k], cb.probe[k], 1e-9);
  }
  ExpectError([] { FindContactBody("left_hnd"); }, {"left_hnd", "did you mean 'left_hand'"});
}

TEST(ExpectedContacts, PointBoxDistance) {
  const Eigen::Vector3d size(0.32, 0.30, 0.30);
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  EXPECT_DOUBLE_EQ(PointBoxDistance({0.1, 0, 0}, {0, 0, 0}, id, size), 0.0);  // inside
  EXPECT_NEAR(PointBoxDistance({0.26, 0, 0}, {0, 0, 0}, id, size), 0.10, 1e-12);
  EXPECT_NEAR(PointBoxDistance({0.19, 0.19, 0}, {0, 0, 0}, id, size), 0.05, 1e-12);
  // Rotated 90° about z: the 0.32 side now lies along y.
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(PointBoxDistance({0, 0.26, 0}, {0, 0, 0}, rz, size), 0.10, 1e-12);
  EXPECT_NEAR(PointBoxDistance({0.26, 0, 0}, {0, 0, 0}, rz, size), 0.11, 1e-12);
}

// A reference with "left_hand_box"-style columns: the schedule is those flags as they are.
TEST(ExpectedContacts, ReferenceFlagsWin) {
  const auto task = LoadTask("push");
  motion::Clip ref =
      LinearClip(5, {0, 0, 0.79}, {0, 0, 0.79}, 0.0, true, {5, 5, 0.15}, {5, 5, 0.15});
  ref.contact_names = {"right_hand_box", "left_hand_box"};
  ref.contacts = motion::RowMatrix::Zero(5, 2);
  ref.contacts(1, 0) = 1;
  ref.contacts(2, 1) = 1;
  ref.contacts(3, 1) = 1;
  const ContactSchedule s = task->ExpectedContacts(ref);
  ASSERT_EQ(s.expected.rows(), 5);
  ASSERT_EQ(s.expected.cols(), 2);
  EXPECT_EQ(s.pairs[0].Label(), "left_hand_box");
  EXPECT_EQ(s.Count(0), 2);
  EXPECT_EQ(s.expected(2, 0), 1.0);
  EXPECT_EQ(s.Count(1), 1);
  EXPECT_EQ(s.expected(1, 1), 1.0);
}

// Derived flags need body poses: without them the error names the body and the fix.
TEST(ExpectedContacts, DerivedFlagsNeedBodies) {
  const motion::Clip ref =
      LinearClip(5, {0, 0, 0.79}, {0, 0, 0.79}, 0.0, true, {1, 0, 0.15}, {1, 0, 0.15});
  ExpectError([&] { LoadTask("kick")->ExpectedContacts(ref); },
              {"left_foot_box", "left_ankle_roll_link", "forward kinematics"});
  const motion::Clip no_box = LinearClip(5, {0, 0, 0.79}, {0, 0, 0.79}, 0.0, false);
  ExpectError([&] { LoadTask("push")->ExpectedContacts(no_box); },
              {"left_hand_box", "object trajectory"});
  EXPECT_EQ(LoadTask("none")->ExpectedContacts(no_box).expected.cols(), 0);
}

// On the shared demo (body poses from the file) pick-and-place expects both hands on the box
// while it is carried, never at the start or the end (box on the floor), and push (any phase)
// expects at least as many frames.
TEST(ExpectedContacts, SharedDemoCarryPhase) {
  const motion::Clip demo = motion::ReadClip(testing::DemoNpz());
  ASSERT_TRUE(demo.has_bodies());
  const ContactSchedule pick = LoadTask("pick_place")->ExpectedContacts(demo);
  const ContactSchedule push = LoadTask("push")->ExpectedContacts(demo);
  ASSERT_EQ(pick.expected.rows(), demo.frames());
  const int last = demo.frames() - 1;
  for (int p = 0; p < 2; ++p) {
    SCOPED_TRACE(pick.pairs[p].Label());
    EXPECT_GT(pick.Count(p), demo.frames() / 4);
    EXPECT_LE(pick.Count(p), push.Count(p));
    EXPECT_EQ(pick.expected(0, p), 0.0);
    EXPECT_EQ(pick.expected(last, p), 0.0);
    // Every expected frame has the box lifted.
    for (int t = 0; t < demo.frames(); ++t) {
      if (pick.expected(t, p) > 0.5) {
        ASSERT_GT(demo.object_pos(t, 2) - demo.object_pos(0, 2), 0.03) << "frame " << t;
      }
    }
  }
  // The carry: the box is lifted over one span of frames (53..256 at 50 fps), and both hands
  // are expected over (nearly) all of it.
  int airborne = 0;
  for (int t = 0; t < demo.frames(); ++t)
    airborne += demo.object_pos(t, 2) - demo.object_pos(0, 2) > 0.03;
  EXPECT_GT(airborne, 150);
  for (int p = 0; p < 2; ++p) EXPECT_GE(pick.Count(p), 0.95 * airborne);
  // The demo does not kick: its feet come near the box in few frames, if any.
  const ContactSchedule kick = LoadTask("kick")->ExpectedContacts(demo);
  EXPECT_LT(kick.Count(0) + kick.Count(1), demo.frames() / 10);
}

}  // namespace
}  // namespace dart::tasks
