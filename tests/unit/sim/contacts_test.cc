// Contact queries on real MuJoCo contacts: standing, a box between the hands, a box dropped on a
// foot, a box on the floor, and a fallen robot.
#include "dart/sim/contacts.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace dart::sim {
namespace {

using testing::HoldDefaultScaled;
using testing::Options;

TEST(Contacts, StandingHasBothFeetOnTheFloorAndNothingElse) {
  Scene scene(Options(true));  // the box rests 1 m in front, on the floor
  const PdCommand cmd = HoldDefaultScaled(scene.joints(), 3.0, 3.0);
  for (int i = 0; i < 25; ++i) ASSERT_TRUE(scene.Step(cmd).status.ok());  // 0.5 s
  const ContactSummary c = QueryContacts(scene);
  EXPECT_TRUE(c.both_feet_floor());
  EXPECT_GE(c.left_foot_floor, 3);
  EXPECT_GE(c.right_foot_floor, 3);
  EXPECT_FALSE(c.any_non_foot_floor()) << GeomNames(scene, c.non_foot_floor_geoms);
  EXPECT_FALSE(c.hand_box());
  EXPECT_FALSE(c.foot_box());
  // The soles carry the weight: robot 33.34 kg -> 327 N.
  const double weight = 33.341 * 9.81;
  EXPECT_NEAR(c.left_foot_force + c.right_foot_force, weight, 0.1 * weight);
  EXPECT_GT(c.left_foot_force, 0.25 * weight);
  EXPECT_GT(c.right_foot_force, 0.25 * weight);
  // The box on the floor: its weight.
  EXPECT_GE(c.box_floor, 1);
  EXPECT_NEAR(c.box_floor_force, 2.0 * 9.81, 0.5);
  std::printf(
      "feet %.1f + %.1f N (weight %.1f; %d + %d contacts), box on floor %.2f N (%d), %d "
      "contacts\n",
      c.left_foot_force, c.right_foot_force, weight, c.left_foot_floor, c.right_foot_floor,
      c.box_floor_force, c.box_floor, c.total);
}

TEST(Contacts, BoxBetweenTheHandsTouchesBoth) {
  SceneOptions o = Options(true);
  // In the default pose the hands are about 0.4 m apart in front of the pelvis (the same box as
  // tests/unit/robot/scene_include_test.cc).
  o.box_size = {0.16, 0.43, 0.16};
  o.box_pos = {0.2, 0.0, 0.68};
  Scene scene(o);
  const ContactSummary c = QueryContacts(scene);
  EXPECT_TRUE(c.both_hands_box()) << c.left_hand_box << " " << c.right_hand_box;
  EXPECT_FALSE(c.foot_box());
  EXPECT_EQ(c.box_floor, 0);
}

// The shared demo carries the box between frames ~100 and ~200: posed there (with the default
// 0.32 x 0.30 x 0.30 m box at the demo's box pose) both hands touch it and it is off the floor; at
// the first frame it rests on the floor, away from the hands.
TEST(Contacts, TheDemoCarryingTheBoxHasBothHandsOnIt) {
  const motion::Clip clip = motion::ReadClip(testing::DemoPath());
  Scene scene(Options(true));
  for (int frame : {100, 150, 200}) {
    scene.SetState(clip, frame);
    const ContactSummary c = QueryContacts(scene);
    EXPECT_TRUE(c.both_hands_box()) << "frame " << frame;
    EXPECT_EQ(c.box_floor, 0) << "frame " << frame;
    EXPECT_FALSE(c.foot_box()) << "frame " << frame;
  }
  scene.SetState(clip, 0);
  const ContactSummary c = QueryContacts(scene);
  EXPECT_FALSE(c.hand_box());
  EXPECT_TRUE(c.both_feet_floor());
}

TEST(Contacts, BoxDroppedOnAFootTouchesIt) {
  SceneOptions o = Options(true);
  o.box_size = {0.08, 0.08, 0.08};
  o.box_mass = 2.0;
  Scene scene(o);
  // 5 cm above the toes of the left sole (the sole centre is 3.5 cm ahead of the ankle, the toe
  // 12.5 cm; the sole box is 1.6 cm high), clear of the shin, which leans forward above.
  const int site = mj_name2id(scene.model(), mjOBJ_SITE, "left_foot");
  ASSERT_GE(site, 0);
  const Eigen::Vector3d sole(scene.data()->site_xpos + 3 * site);
  scene.SetBoxPose({sole.x() + 0.085, sole.y(), 0.09});
  const mjData* d = scene.data();
  // Nothing touches the box before it falls.
  int touching = 0;
  for (int c = 0; c < d->ncon; ++c) {
    touching +=
        d->contact[c].geom1 == scene.ids().box_geom || d->contact[c].geom2 == scene.ids().box_geom;
  }
  ASSERT_EQ(touching, 0);
  const PdCommand cmd = HoldDefaultScaled(scene.joints(), 3.0, 3.0);
  int left = 0, right = 0;
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(scene.Step(cmd).status.ok());
    const ContactSummary c = QueryContacts(scene);
    left = std::max(left, c.left_foot_box);
    right = std::max(right, c.right_foot_box);
  }
  EXPECT_GE(left, 1);
  EXPECT_EQ(right, 0);
}

TEST(Contacts, AFallenRobotTouchesTheFloorWithMoreThanItsFeet) {
  Scene scene(Options(false));
  // Zero gains: the robot collapses.
  PdCommand cmd;
  for (int i = 0; i < 75; ++i) ASSERT_TRUE(scene.Step(cmd).status.ok());  // 1.5 s
  const ContactSummary c = QueryContacts(scene);
  EXPECT_TRUE(c.any_non_foot_floor());
  EXPECT_FALSE(c.non_foot_floor_geoms.empty());
  std::printf("fallen: %s\n", GeomNames(scene, c.non_foot_floor_geoms).c_str());
}

}  // namespace
}  // namespace dart::sim
