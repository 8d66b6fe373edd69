// PD actuation: the torque law and its clamp, applied every physics step, the stand at high leg
// gains, the fall at the real gains, and blow-ups reported as SimError instead of crashing.
#include "dart/sim/pd_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dart/sim/fall_detector.h"
#include "dart/sim/scene.h"
#include "test_util.h"

namespace dart::sim {
namespace {

using testing::HoldDefaultScaled;
using testing::Options;

TEST(PdTorque, KnownErrorGivesKpTimesErrorClampedAtEffort) {
  JointVector effort = JointVector::Constant(25.0);
  PdCommand cmd;
  cmd.kp.setConstant(40.0);
  cmd.kd.setConstant(2.0);
  JointVector q = JointVector::Zero(), dq = JointVector::Zero();
  cmd.q[3] = 0.1;  // error 0.1 rad on joint 3 only
  int saturated = -1;
  JointVector tau = PdTorque(cmd, q, dq, effort, &saturated);
  EXPECT_DOUBLE_EQ(tau[3], 4.0);
  EXPECT_EQ(saturated, 0);
  for (int i = 0; i < kNumJoints; ++i) {
    if (i != 3) {
      EXPECT_DOUBLE_EQ(tau[i], 0.0);
    }
  }
  // Damping and feed-forward: kd (dq* - dq) + tau_ff.
  dq[3] = 0.5;
  cmd.tau[3] = 1.5;
  tau = PdTorque(cmd, q, dq, effort);
  EXPECT_DOUBLE_EQ(tau[3], 4.0 - 1.0 + 1.5);
  // Large error: clamped at +-effort, both signs.
  cmd.q[3] = 10.0;
  cmd.q[4] = -10.0;
  tau = PdTorque(cmd, q, dq, effort, &saturated);
  EXPECT_DOUBLE_EQ(tau[3], 25.0);
  EXPECT_DOUBLE_EQ(tau[4], -25.0);
  EXPECT_EQ(saturated, 2);
}

TEST(PdTorque, ValidateNamesTheBadField) {
  PdCommand cmd;
  EXPECT_EQ(ValidatePdCommand(cmd), "");
  cmd.kp[2] = -1;
  EXPECT_EQ(ValidatePdCommand(cmd), "kp[2] = -1");
  cmd.kp[2] = 1;
  cmd.q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidatePdCommand(cmd), "q[0] = nan");
}

TEST(PdController, AppliesToTheActuatorsInTheScene) {
  Scene scene(Options(false));
  const robot::JointTable& joints = scene.joints();
  PdCommand cmd = PdCommand::HoldDefault(joints);
  const robot::JointInfo& knee = joints.Get("left_knee_joint");
  EXPECT_DOUBLE_EQ(cmd.kp[knee.index], knee.kp);
  EXPECT_NEAR(knee.kp, 99.10, 0.01);  // facts.md
  cmd.q[knee.index] = knee.default_q + 0.2;
  PdController pd(joints);
  mjData* d = scene.mutable_data();
  pd.Apply(cmd, d);
  EXPECT_NEAR(d->ctrl[knee.actuator_id], knee.kp * 0.2, 1e-9);
  // A 3 rad error on a wrist (effort 5 N m) saturates.
  const robot::JointInfo& wrist = joints.Get("right_wrist_yaw_joint");
  cmd.q[wrist.index] = 3.0;
  pd.Apply(cmd, d);
  EXPECT_DOUBLE_EQ(d->ctrl[wrist.actuator_id], 5.0);
  EXPECT_EQ(pd.last_saturated(), 1);
}

TEST(PdController, StepRunsDecimationPhysicsStepsWithTheTorqueRecomputedEachStep) {
  Scene scene(Options(false));
  EXPECT_DOUBLE_EQ(scene.control_dt(), 0.02);
  const PdCommand cmd = PdCommand::HoldDefault(scene.joints());
  std::vector<double> torques;
  const int knee = scene.joints().Get("left_knee_joint").index;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(scene.PhysicsStep(cmd).ok());
    torques.push_back(scene.pd().last_torque()[knee]);
  }
  // The robot sags under gravity: the knee torque changes from one physics step to the next.
  EXPECT_NE(torques[0], torques[3]);
  const double t0 = scene.time();
  const StepResult r = scene.Step(cmd);
  EXPECT_TRUE(r.status.ok());
  EXPECT_EQ(r.physics_steps, 4);
  EXPECT_NEAR(scene.time() - t0, 0.02, 1e-12);
}

struct HoldResult {
  double min_z = 1e9, max_z = -1e9;
  double fall_time = -1;  // s, first control step the detector calls a fall
  std::string reason;
};

HoldResult Hold(Scene& scene, const PdCommand& cmd, double seconds) {
  scene.ResetToDefault();
  const FallReference ref = FallReference::FromScene(scene);
  const FallDetector detector;
  HoldResult r;
  const int pelvis = scene.ids().bodies.pelvis;
  const int steps = static_cast<int>(std::lround(seconds / scene.control_dt()));
  for (int i = 0; i < steps; ++i) {
    const StepResult s = scene.Step(cmd);
    EXPECT_TRUE(s.status.ok()) << s.status.message;
    const double z = scene.BodyPos(pelvis).z();
    r.min_z = std::min(r.min_z, z);
    r.max_z = std::max(r.max_z, z);
    const FallCheck c = detector.Check(scene, ref);
    if (c.fallen && r.fall_time < 0) {
      r.fall_time = scene.time();
      r.reason = c.reason;
    }
  }
  return r;
}

TEST(PdStand, LegGainsTimesThreeHoldTheDefaultPoseForOneSecond) {
  Scene scene(Options(false));
  const double z0 = scene.BodyPos(scene.ids().bodies.pelvis).z();
  // kp x3 on legs and waist (knee and hip roll ~300 N m/rad); kd x3 keeps the damping ratio's
  // growth modest and kd dt / inertia below the explicit limit.
  const HoldResult r = Hold(scene, HoldDefaultScaled(scene.joints(), 3.0, 3.0), 1.0);
  std::printf("x3 gains: pelvis z %.4f .. %.4f (start %.4f), %s\n", r.min_z, r.max_z, z0,
              r.fall_time < 0 ? "no fall" : r.reason.c_str());
  EXPECT_GT(r.min_z, z0 - 0.05);
  EXPECT_LT(r.max_z, z0 + 0.05);
  EXPECT_LT(r.fall_time, 0) << r.reason;
}

TEST(PdStand, RealGainsFallWithinTwoSecondsAndTheDetectorSaysWhy) {
  Scene scene(Options(false));
  const HoldResult r = Hold(scene, PdCommand::HoldDefault(scene.joints()), 3.0);
  std::printf("real gains: pelvis z min %.4f, fall at %.2f s: %s\n", r.min_z, r.fall_time,
              r.reason.c_str());
  ASSERT_GT(r.fall_time, 0) << "did not fall in 3 s";
  EXPECT_LT(r.fall_time, 2.0);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.reason.find("pelvis") != std::string::npos ||
              r.reason.find("torso") != std::string::npos)
      << r.reason;
}

TEST(SimError, NanInQvelIsReportedNotACrash) {
  Scene scene(Options(true));
  const PdCommand cmd = PdCommand::HoldDefault(scene.joints());
  ASSERT_TRUE(scene.Step(cmd).status.ok());
  scene.mutable_data()->qvel[10] = std::numeric_limits<double>::quiet_NaN();
  const double t = scene.time();
  StepResult r = scene.Step(cmd);
  EXPECT_EQ(r.status.error, SimError::kNonFinite);
  EXPECT_EQ(r.physics_steps, 0);
  EXPECT_NE(r.status.message.find("qvel[10]"), std::string::npos) << r.status.message;
  std::printf("%s\n", r.status.message.c_str());
  // The scene stays stopped until it is reset, and says why.
  r = scene.Step(cmd);
  EXPECT_EQ(r.status.error, SimError::kNonFinite);
  EXPECT_DOUBLE_EQ(scene.time(), t);
  scene.ResetToDefault();
  EXPECT_TRUE(scene.Step(cmd).status.ok());
}

TEST(SimError, ExplodingVelocityAndBadCommandsAreReported) {
  Scene scene(Options(true));
  PdCommand cmd = PdCommand::HoldDefault(scene.joints());
  scene.mutable_data()->qvel[20] = 5e4;
  EXPECT_EQ(scene.Step(cmd).status.error, SimError::kExploding);
  scene.ResetToDefault();
  cmd.tau[5] = std::numeric_limits<double>::infinity();
  const StepResult r = scene.Step(cmd);
  EXPECT_EQ(r.status.error, SimError::kBadCommand);
  EXPECT_NE(r.status.message.find("tau[5]"), std::string::npos) << r.status.message;
  EXPECT_STREQ(ToString(r.status.error), "bad_command");
}

// A NaN that enters past the state check (an applied force) makes MuJoCo reset mjData itself
// (mjWARN_BADQACC); the scene reports that instead of carrying on from qpos0.
TEST(SimError, MujocosOwnResetIsReported) {
  Scene scene(Options(true));
  const PdCommand cmd = PdCommand::HoldDefault(scene.joints());
  scene.mutable_data()->xfrc_applied[6 * scene.ids().bodies.torso] =
      std::numeric_limits<double>::quiet_NaN();
  const StepResult r = scene.Step(cmd);
  EXPECT_EQ(r.status.error, SimError::kMujocoReset) << r.status.message;
  EXPECT_NE(r.status.message.find("qacc"), std::string::npos) << r.status.message;
  EXPECT_EQ(r.physics_steps, 0);
}

}  // namespace
}  // namespace dart::sim
