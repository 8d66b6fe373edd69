// The scene: G1 from the robot file through MuJoCo's VFS, with and without the box; box values as
// asked; state from a frame of the shared demo, velocities in MuJoCo's free-joint convention.
#include "dart/sim/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dart/core/error.h"
#include "test_util.h"

namespace dart::sim {
namespace {

using testing::DemoPath;
using testing::Options;

TEST(Scene, LoadsWithoutBox) {
  Scene scene(Options(false));
  const mjModel* m = scene.model();
  EXPECT_EQ(m->nq, 36);
  EXPECT_EQ(m->nv, 35);
  EXPECT_EQ(m->nu, 29);
  EXPECT_FALSE(scene.has_box());
  EXPECT_EQ(scene.ids().box_body, -1);
  EXPECT_EQ(scene.ids().root_qpos, 0);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.005);
  EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  EXPECT_EQ(scene.joints().size(), 29);
  EXPECT_NEAR(mj_getTotalmass(m), 33.341, 1e-3);
  // Default pose: pelvis at the numerics' height.
  EXPECT_DOUBLE_EQ(scene.data()->qpos[2], 0.7585);
  EXPECT_DOUBLE_EQ(scene.data()->qpos[scene.joints().Get("left_knee_joint").qpos_adr], 0.669);
}

TEST(Scene, DefaultBoxHasTheAskedValues) {
  Scene scene(Options(true));
  const mjModel* m = scene.model();
  ASSERT_TRUE(scene.has_box());
  EXPECT_EQ(m->nq, 43);
  EXPECT_EQ(m->nv, 41);
  const int g = scene.ids().box_geom;
  const int b = scene.ids().box_body;
  EXPECT_EQ(m->geom_bodyid[g], b);
  EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
  EXPECT_NEAR(m->geom_size[3 * g + 0], 0.16, 1e-12);  // half of 0.32
  EXPECT_NEAR(m->geom_size[3 * g + 1], 0.15, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * g + 2], 0.15, 1e-12);
  EXPECT_NEAR(m->body_mass[b], 2.0, 1e-9);
  EXPECT_NEAR(m->geom_friction[3 * g], 0.8, 1e-12);
  EXPECT_EQ(m->geom_condim[g], 4);
  EXPECT_EQ(m->geom_contype[g], 1);
  EXPECT_EQ(m->geom_conaffinity[g], 3);
  // Inertia of a solid box: m (b^2 + c^2) / 12 about x.
  EXPECT_NEAR(m->body_inertia[3 * b], 2.0 * (0.30 * 0.30 + 0.30 * 0.30) / 12, 1e-9);
  EXPECT_EQ(scene.ids().box_qpos, 36);
  EXPECT_EQ(scene.ids().box_dof, 35);
  EXPECT_DOUBLE_EQ(scene.data()->qpos[36], 1.0);  // box_pos x
  // Total: robot + box.
  EXPECT_NEAR(mj_getTotalmass(m), 33.341 + 2.0, 1e-3);
}

TEST(Scene, GeomRolesAndMove) {
  Scene scene(Options(true));
  const SceneIds& ids = scene.ids();
  EXPECT_EQ(scene.role(ids.floor_geom), GeomRole::kFloor);
  EXPECT_EQ(scene.role(ids.box_geom), GeomRole::kBox);
  EXPECT_EQ(scene.role(ids.left_foot_geom), GeomRole::kLeftFoot);
  EXPECT_EQ(scene.role(ids.right_foot_geom), GeomRole::kRightFoot);
  EXPECT_EQ(scene.role(ids.left_hand_geom), GeomRole::kLeftHand);
  EXPECT_EQ(scene.role(ids.right_hand_geom), GeomRole::kRightHand);
  EXPECT_EQ(scene.role(scene.GeomId("left_wrist_collision")), GeomRole::kLeftHand);  // pitch link
  EXPECT_EQ(scene.role(scene.GeomId("right_wrist_collision")), GeomRole::kRightHand);
  EXPECT_EQ(scene.role(scene.GeomId("left_shin_collision")), GeomRole::kRobotOther);
  EXPECT_EQ(scene.role(scene.GeomId("pelvis_collision")), GeomRole::kRobotOther);
  try {
    scene.GeomId("left_hand_colision");
    FAIL() << "expected dart::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"left_hand_collision\""), std::string::npos)
        << e.what();
  }
  scene.SetBoxPose({0.5, 0.2, 0.3},
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR((scene.BodyPos(ids.box_body) - Eigen::Vector3d(0.5, 0.2, 0.3)).norm(), 0, 1e-12);
  EXPECT_NEAR(scene.data()->qpos[ids.box_qpos + 6], std::sin(0.15), 1e-12);
  EXPECT_THROW(Scene(Options(false)).SetBoxPose({0, 0, 0}), Error);
  const mjModel* m = scene.model();
  Scene moved = std::move(scene);
  EXPECT_EQ(moved.model(), m);
  EXPECT_TRUE(moved.Step(PdCommand::HoldDefault(moved.joints())).status.ok());
}

TEST(Scene, BoxOptionsOverride) {
  SceneOptions o = Options(true);
  o.box_size = {0.4, 0.2, 0.1};
  o.box_mass = 5.5;
  o.box_friction = 0.3;
  o.box_condim = 3;
  Scene scene(o);
  const mjModel* m = scene.model();
  const int g = scene.ids().box_geom;
  EXPECT_NEAR(m->geom_size[3 * g + 0], 0.2, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * g + 1], 0.1, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * g + 2], 0.05, 1e-12);
  EXPECT_NEAR(m->body_mass[scene.ids().box_body], 5.5, 1e-9);
  EXPECT_NEAR(m->geom_friction[3 * g], 0.3, 1e-12);
  EXPECT_EQ(m->geom_condim[g], 3);
}

// The box slides on the floor with its own friction (an explicit box-floor pair; MuJoCo's
// default rule would take the floor's 1.0): launched at v it stops after v^2 / (2 mu g).
TEST(Scene, BoxSlidesWithItsOwnFriction) {
  for (const double mu : {0.3, 0.8}) {
    SceneOptions o = Options(true);
    o.box_friction = mu;
    Scene scene(o);
    const SceneIds& ids = scene.ids();
    scene.SetBoxPose({3.0, 0.0, 0.15 + 1e-4}, Eigen::Quaterniond::Identity());
    const double v = 2.0;
    scene.mutable_data()->qvel[ids.box_dof] = v;
    for (int k = 0; k < 1000; ++k) scene.PhysicsStep(PdCommand::HoldDefault(scene.joints()));
    const double slid = scene.BodyPos(ids.box_body).x() - 3.0;
    const double expected = v * v / (2 * mu * 9.81);  // 0.68 m (0.3), 0.25 m (0.8)
    // Measured 0.675 m and 0.2415 m (5 % short: the soft contact); MuJoCo's maximum rule gave
    // 0.184 m for both (the floor's 1.0).
    EXPECT_NEAR(slid, expected, 0.08 * expected) << "mu " << mu;
  }
}

// Friction cones are elliptic: a box launched (and spinning) in any direction slides straight
// and equally far. With MuJoCo's default pyramidal cones -15 deg became -25.6 deg, 20 deg 30.9
// deg, and the distance varied from 1.55 m (0 deg) to 2.16 m (45 deg).
TEST(Scene, BoxSlidesStraightInEveryDirection) {
  for (const double deg : {0.0, -15.0, -30.0, 20.0, 45.0}) {
    SceneOptions o = Options(true);
    o.box_friction = 0.3;
    Scene scene(o);
    EXPECT_EQ(scene.model()->opt.cone, mjCONE_ELLIPTIC);
    const SceneIds& ids = scene.ids();
    const double a = deg * std::numbers::pi / 180;
    scene.SetBoxPose({3.0, 0.0, 0.15 + 1e-4},
                     Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())));
    mjData* d = scene.mutable_data();
    d->qvel[ids.box_dof] = 3 * std::cos(a);
    d->qvel[ids.box_dof + 1] = 3 * std::sin(a);
    d->qvel[ids.box_dof + 5] = 3.0;  // rad/s of spin
    for (int k = 0; k < 1000; ++k) scene.PhysicsStep(PdCommand::HoldDefault(scene.joints()));
    const Eigen::Vector3d p = scene.BodyPos(ids.box_body) - Eigen::Vector3d(3.0, 0.0, 0.0);
    // Measured: 1.1 deg to the right of the launch (the spin), 1.553 m every time.
    EXPECT_NEAR(std::atan2(p.y(), p.x()) * 180 / std::numbers::pi, deg, 1.5) << deg;
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 9.0 / (2 * 0.3 * 9.81), 0.04) << deg;
  }
}

TEST(Scene, OptionsFromConfig) {
  const Config c = Config::Parse(
      "box_size: [0.5, 0.4, 0.3]\nbox_mass: 3\nbox_friction: 1.1\ndecimation: 2\n", "<test>");
  const SceneOptions o = SceneOptions::FromConfig(c);
  c.CheckNoUnknownKeys();
  EXPECT_DOUBLE_EQ(o.box_size.y(), 0.4);
  EXPECT_DOUBLE_EQ(o.box_mass, 3.0);
  EXPECT_DOUBLE_EQ(o.box_friction, 1.1);
  EXPECT_EQ(o.decimation, 2);
  EXPECT_DOUBLE_EQ(o.timestep, 0.005);  // untouched default
  const Config bad = Config::Parse("box_mass: -1\n", "<test>");
  EXPECT_THROW(SceneOptions::FromConfig(bad), Error);
}

TEST(Scene, MissingRobotFileNamesIt) {
  SceneOptions o = Options(true);
  o.robot_file = "/nonexistent/g1.xml";
  try {
    Scene scene(o);
    FAIL() << "expected dart::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/g1.xml"), std::string::npos) << e.what();
  }
  o = Options(true);
  o.box_mass = 0;
  EXPECT_THROW(Scene{o}, Error);
}

TEST(Scene, SetStateReproducesTheDemoFrame) {
  const motion::Clip clip = motion::ReadClip(DemoPath());
  ASSERT_TRUE(clip.has_object());
  Scene scene(Options(true));
  for (int frame : {0, 100, clip.frames() - 1}) {
    scene.SetState(clip, frame);
    ASSERT_TRUE(scene.status().ok()) << scene.status().message;
    const mjData* d = scene.data();
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(d->qpos[k], clip.root_pos(frame, k));
    const Eigen::Quaterniond q = clip.RootQuat(frame).normalized();
    EXPECT_NEAR(d->qpos[3], q.w(), 1e-12);
    EXPECT_NEAR(d->qpos[4], q.x(), 1e-12);
    EXPECT_NEAR(d->qpos[5], q.y(), 1e-12);
    EXPECT_NEAR(d->qpos[6], q.z(), 1e-12);
    for (const robot::JointInfo& j : scene.joints()) {
      EXPECT_DOUBLE_EQ(d->qpos[j.qpos_adr], clip.joint_pos(frame, j.index)) << j.name;
    }
    const int b = scene.ids().box_qpos;
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(d->qpos[b + k], clip.object_pos(frame, k));
    EXPECT_NEAR(scene.time(), frame / clip.fps, 1e-12);
    // mj_forward ran: the pelvis body is where the root is.
    EXPECT_NEAR((scene.BodyPos(scene.ids().bodies.pelvis) - clip.RootPos(frame)).norm(), 0, 1e-9);
  }
  EXPECT_THROW(scene.SetState(clip, clip.frames()), Error);
  EXPECT_THROW(scene.SetState(clip, -1), Error);
}

// In a two-frame slice the velocity at frame 0 is the forward difference, so integrating qpos by
// qvel over one clip period must land on frame 1. For the free joints' quaternions that holds
// exactly only if the angular velocity is in the body frame, as MuJoCo's free joint expects
// (mj_integratePos: q <- q * exp(w dt / 2)).
TEST(Scene, SetStateVelocitiesFollowTheFreeJointConvention) {
  const motion::Clip clip = motion::ReadClip(DemoPath());
  Scene scene(Options(true));
  const mjModel* m = scene.model();
  double max_ang = 0.0, max_box_ang = 0.0;
  for (int frame : {0, 60, 150, 200, 250}) {
    motion::Clip pair = motion::SliceFrames(clip, frame, frame + 2);
    pair.object_pos.col(2).array() += 1.0;  // off the floor, where a box keeps its velocity
    scene.SetState(pair, 0);
    std::vector<mjtNum> qpos(scene.data()->qpos, scene.data()->qpos + m->nq);
    const std::vector<mjtNum> qvel(scene.data()->qvel, scene.data()->qvel + m->nv);
    mj_integratePos(m, qpos.data(), qvel.data(), 1.0 / clip.fps);
    scene.SetState(pair, 1);
    const mjData* d = scene.data();
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(qpos[k], d->qpos[k], 1e-9) << "root " << k;
    const int b = scene.ids().box_qpos;
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(qpos[b + k], d->qpos[b + k], 1e-9) << "box " << k;
    for (const robot::JointInfo& j : scene.joints()) {
      EXPECT_NEAR(qpos[j.qpos_adr], d->qpos[j.qpos_adr], 1e-9) << j.name;
    }
    max_ang = std::max(max_ang, Eigen::Map<const Eigen::Vector3d>(qvel.data() + 3).norm());
    max_box_ang =
        std::max(max_box_ang,
                 Eigen::Map<const Eigen::Vector3d>(qvel.data() + scene.ids().box_dof + 3).norm());
  }
  // The root and the box do turn: the check is not vacuous.
  EXPECT_GT(max_ang, 0.05);
  std::printf("max root angular speed %.3f rad/s, box %.3f rad/s\n", max_ang, max_box_ang);
}

// A box lying on the floor starts at rest whatever the clip's next frame does (a generated clip
// whose box leaps away in one frame must not launch it); a box off the floor keeps the clip's
// velocity.
TEST(Scene, SetStateStartsABoxOnTheFloorAtRest) {
  Scene scene(Options(true));
  const double half = 0.5 * scene.options().box_size.z();
  motion::Clip clip = motion::ReadClip(DemoPath());
  clip = motion::SliceFrames(clip, 0, 2);
  for (const double z : {half, half + 0.005, half + 0.2}) {
    clip.object_pos.row(0) << 1.0, 0.0, z;
    clip.object_pos.row(1) << 1.8, 0.2, z;  // 0.82 m in one frame
    clip.object_quat.row(0) << 1, 0, 0, 0;
    clip.object_quat.row(1) << 1, 0, 0, 0;
    scene.SetState(clip, 0);
    const double speed =
        Eigen::Map<const Eigen::Vector3d>(scene.data()->qvel + scene.ids().box_dof).norm();
    if (z < half + 0.01) {
      EXPECT_EQ(speed, 0.0) << "box centre at " << z;
    } else {
      EXPECT_NEAR(speed, 0.8246 * clip.fps, 1e-3 * clip.fps) << "box centre at " << z;
    }
  }
  // Tilted 45 degrees about x on its edge: the lowest corner decides, not the centre.
  const double edge = 0.5 * std::hypot(scene.options().box_size.y(), scene.options().box_size.z());
  clip.object_pos.row(0) << 1.0, 0.0, edge;
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitX()));
  clip.object_quat.row(0) << tilt.w(), tilt.x(), tilt.y(), tilt.z();
  scene.SetState(clip, 0);
  EXPECT_EQ(Eigen::Map<const Eigen::Vector3d>(scene.data()->qvel + scene.ids().box_dof).norm(),
            0.0);
}

TEST(Scene, SetStateRejectsABadClip) {
  motion::Clip clip = motion::ReadClip(DemoPath());
  clip.joint_pos.conservativeResize(Eigen::NoChange, 28);
  Scene scene(Options(true));
  EXPECT_THROW(scene.SetState(clip, 0), Error);
}

}  // namespace
}  // namespace dart::sim
