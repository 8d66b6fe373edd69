// The whole-body controller in real MuJoCo physics: the G1 holds its default pose with the real
// (soft) joint gains, which PD alone cannot (tests/unit/tracking: playback falls), with the
// contact forces carrying its weight.
#include "dart/control/whole_body_controller.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "dart/core/error.h"
#include "dart/sim/scene.h"

namespace dart::control {
namespace {

WbcReference DefaultReference(sim::Scene& scene, WholeBodyController& wbc) {
  scene.ResetToDefault();
  const mjData* d = scene.data();
  WbcReference ref;
  const int root = scene.ids().root_qpos;
  ref.pelvis_pos = Eigen::Vector3d(d->qpos[root], d->qpos[root + 1], d->qpos[root + 2]);
  ref.pelvis_quat = Eigen::Quaterniond(d->qpos[root + 3], d->qpos[root + 4], d->qpos[root + 5],
                                       d->qpos[root + 6]);
  ref.q = scene.pd().JointPositions(d);
  ref.com = wbc.Com(Eigen::Map<const Eigen::VectorXd>(d->qpos, scene.model()->nq));
  return ref;
}

struct StandResult {
  double pelvis_drop = 0;
  double max_com_error = 0;
  double max_joint_error = 0;
  double last_vertical_force = 0;
  double mean_residual = 0;
  int last_points = 0;
};

StandResult Stand(const WbcOptions& options, double seconds) {
  sim::SceneOptions so;
  so.with_box = false;
  sim::Scene scene(so);
  WholeBodyController wbc(scene.model(), scene.joints(), options);
  const WbcReference ref = DefaultReference(scene, wbc);
  StandResult r;
  const int steps = static_cast<int>(seconds / scene.control_dt());
  for (int k = 0; k < steps; ++k) {
    const WbcOutput out = wbc.Compute(scene.data(), ref);
    r.max_com_error = std::max(r.max_com_error, (out.com - ref.com).norm());
    r.mean_residual += out.contacts.ResidualForce() / steps;
    r.last_vertical_force = out.contacts.total_force.z();
    r.last_points = out.contact_points;
    EXPECT_TRUE(scene.Step(out.command).status.ok());
    const sim::JointVector q = scene.pd().JointPositions(scene.data());
    r.max_joint_error = std::max(r.max_joint_error, (q - ref.q).cwiseAbs().maxCoeff());
  }
  r.pelvis_drop = ref.pelvis_pos.z() - scene.data()->qpos[scene.ids().root_qpos + 2];
  return r;
}

TEST(WholeBodyController, HoldsTheDefaultPoseWithTheRealGains) {
  const StandResult r = Stand(WbcOptions{}, 4.0);
  std::printf("measured com %.5f m, drop %.5f m, joints %.4f rad, residual %.3f N\n",
              r.max_com_error, r.pelvis_drop, r.max_joint_error, r.mean_residual);
  // Measured (2026-12-17, elliptic friction cones): CoM 0.92 mm, pelvis drop 0.41 mm, joints
  // 0.023 rad, mean residual 0.83 N; bounds about 30 % above.
  EXPECT_LT(r.max_com_error, 0.0012);
  EXPECT_LT(std::abs(r.pelvis_drop), 0.00055);
  EXPECT_LT(r.max_joint_error, 0.03);
  EXPECT_EQ(r.last_points, 8);  // both soles, 4 corners each
  EXPECT_LT(r.mean_residual, 1.2);
  // The soles carry the robot's weight (33.34 kg).
  EXPECT_NEAR(r.last_vertical_force, 33.34 * 9.81, 10.0);
}

TEST(WholeBodyController, WithoutFeedForwardTheSameGainsSag) {
  WbcOptions pd_only;
  pd_only.feed_forward = false;
  const StandResult pd = Stand(pd_only, 1.0);
  const StandResult wbc = Stand(WbcOptions{}, 1.0);
  EXPECT_GT(pd.max_joint_error, 3.0 * wbc.max_joint_error);
}

TEST(WholeBodyController, OptionsFromYamlAndBadKeys) {
  const WbcOptions o = WbcOptions::FromConfig(
      Config::Parse("com_kp: 50\nmu: 0.5\nweight_angular: 2\nedges: 6\n", "test.yaml"));
  EXPECT_EQ(o.com_kp, 50.0);
  EXPECT_EQ(o.contact.mu, 0.5);
  EXPECT_EQ(o.contact.edges, 6);
  EXPECT_EQ(o.contact.weights[4], 2.0);
  try {
    WbcOptions::FromConfig(Config::Parse("com_kpp: 50\n", "test.yaml"));
    FAIL() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("com_kp"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WbcOptions::FromConfig(Config::Parse("mu: -1\n", "test.yaml")), Error);
}

// A reference with no stance sole while both soles are on the floor (the next stance foot has not
// touched down yet): with contact_fallback (the default) the soles on the floor carry the robot;
// without it the QP has no contact and its forces are none.
TEST(WholeBodyController, SolesOnTheFloorCarryTheRobotWhenTheReferenceHasNoStance) {
  sim::SceneOptions so;
  so.with_box = false;
  sim::Scene scene(so);
  for (const bool fallback : {true, false}) {
    WbcOptions options;
    options.contact_fallback = fallback;
    WholeBodyController wbc(scene.model(), scene.joints(), options);
    WbcReference ref = DefaultReference(scene, wbc);
    ref.left_stance = ref.right_stance = false;
    const WbcOutput out = wbc.Compute(scene.data(), ref);
    if (fallback) {
      EXPECT_EQ(out.contact_points, 8);
      EXPECT_TRUE(out.left_contact && out.right_contact);
      EXPECT_NEAR(out.contacts.total_force.z(), 33.34 * 9.81, 30.0);
    } else {
      EXPECT_EQ(out.contact_points, 0);
      EXPECT_NEAR(out.contacts.total_force.norm(), 0.0, 1e-9);
    }
  }
  // A lifted sole is not used: only a sole on the floor becomes a contact.
  WbcOptions options;
  WholeBodyController wbc(scene.model(), scene.joints(), options);
  WbcReference ref = DefaultReference(scene, wbc);
  ref.left_stance = ref.right_stance = false;
  scene.mutable_data()->qpos[scene.ids().root_qpos + 2] += 0.1;  // the whole robot 10 cm up
  EXPECT_EQ(wbc.Compute(scene.data(), ref).contact_points, 0);
}

}  // namespace
}  // namespace dart::control
