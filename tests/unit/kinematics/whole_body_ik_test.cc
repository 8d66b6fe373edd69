// Whole-body IK on the real G1 model: foot steps, CoM shifts, reaching, unreachable targets,
// orientation, determinism and name errors. Every check recomputes forward kinematics on its own
// mjData instead of trusting the solver's residuals.
#include "dart/kinematics/whole_body_ik.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "dart/core/error.h"
#include "dart/robot/robot_model.h"
#include "ik_test_util.h"

namespace dart::kinematics {
namespace {

using ik_test::Fk;
using ik_test::RotationError;

class WholeBodyIkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { robot_ = new robot::RobotModel(robot::RobotModel::Load()); }
  static void TearDownTestSuite() {
    delete robot_;
    robot_ = nullptr;
  }

  // Pose targets (position + orientation) that keep a site where it is in `q`.
  static void KeepSite(const WholeBodyIk& ik, const Eigen::VectorXd& q, const std::string& site,
                       IkProblem& p) {
    p.targets.push_back(Target::SitePosition(site, ik.SitePosition(q, site)));
    p.targets.push_back(Target::SiteOrientation(site, ik.SiteOrientation(q, site)));
  }

  // Every joint of the table within its limits.
  static void ExpectWithinLimits(const Eigen::VectorXd& q) {
    for (const robot::JointInfo& j : robot_->joints()) {
      EXPECT_GE(q[j.qpos_adr], j.lower) << j.name;
      EXPECT_LE(q[j.qpos_adr], j.upper) << j.name;
    }
  }

  static double TimedSolve(const WholeBodyIk& ik, const IkProblem& p, const Eigen::VectorXd& q0,
                           IkResult& out) {
    const auto start = std::chrono::steady_clock::now();
    out = ik.Solve(p, q0);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  }

  static robot::RobotModel* robot_;
};
robot::RobotModel* WholeBodyIkTest::robot_ = nullptr;

TEST_F(WholeBodyIkTest, LeftFootStepWithRightFootAndPelvisFixed) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  const int lf = robot_->sites().left_foot, rf = robot_->sites().right_foot;
  Fk fk(*robot_);
  fk.Set(q0);
  const Eigen::Vector3d lf_goal = fk.SitePos(lf) + Eigen::Vector3d(0.05, 0.0, 0.03);
  const Eigen::Matrix3d lf_rot = fk.SiteRot(lf), rf_rot = fk.SiteRot(rf);
  const Eigen::Vector3d rf_pos = fk.SitePos(rf), pelvis = fk.BodyPos(robot_->bodies().pelvis);

  IkProblem p;
  p.targets.push_back(Target::SitePosition("left_foot", lf_goal));
  p.targets.push_back(Target::SiteOrientation("left_foot", Eigen::Quaterniond(lf_rot)));
  KeepSite(ik, q0, "right_foot", p);
  p.locked_dofs = ik.RootDofs();
  IkResult r;
  const double ms = TimedSolve(ik, p, q0, r);
  ASSERT_TRUE(r.converged) << FormatResiduals(r);
  fk.Set(r.qpos);
  EXPECT_LT((fk.SitePos(lf) - lf_goal).norm(), 1e-3);
  EXPECT_LT(RotationError(fk.SiteRot(lf), lf_rot), 1e-3);
  EXPECT_LT((fk.SitePos(rf) - rf_pos).norm(), 1e-3);
  EXPECT_LT(RotationError(fk.SiteRot(rf), rf_rot), 1e-3);
  EXPECT_EQ((fk.BodyPos(robot_->bodies().pelvis) - pelvis).norm(), 0.0);  // root locked
  ExpectWithinLimits(r.qpos);
  std::printf("[ timing ] foot step: %d iterations, %.3f ms\n", r.iterations, ms);
}

TEST_F(WholeBodyIkTest, ComShiftWithBothFeetFixed) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  const int lf = robot_->sites().left_foot, rf = robot_->sites().right_foot;
  const Eigen::Vector3d com0 = fk.Com();
  for (const Eigen::Vector2d& shift :
       {Eigen::Vector2d(0.04, 0.0), Eigen::Vector2d(0.0, 0.04), Eigen::Vector2d(-0.04, 0.0)}) {
    SCOPED_TRACE(::testing::Message() << "shift " << shift.transpose());
    IkProblem p;
    KeepSite(ik, q0, "left_foot", p);
    KeepSite(ik, q0, "right_foot", p);
    p.targets.push_back(Target::ComXY(com0.head<2>() + shift));
    IkResult r;
    const double ms = TimedSolve(ik, p, q0, r);
    ASSERT_TRUE(r.converged) << FormatResiduals(r);
    fk.Set(r.qpos);
    EXPECT_LT((fk.Com().head<2>() - (com0.head<2>() + shift)).norm(), 1e-3);
    Fk fk0(*robot_);
    fk0.Set(q0);
    for (int s : {lf, rf}) {
      EXPECT_LT((fk.SitePos(s) - fk0.SitePos(s)).norm(), 1e-3);
      EXPECT_LT(RotationError(fk.SiteRot(s), fk0.SiteRot(s)), 1e-3);
    }
    ExpectWithinLimits(r.qpos);
    std::printf("[ timing ] com shift: %d iterations, %.3f ms\n", r.iterations, ms);
  }
}

TEST_F(WholeBodyIkTest, FullComTargetReached) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  const Eigen::Vector3d goal = fk.Com() + Eigen::Vector3d(0.02, 0.0, -0.05);  // crouch a little
  IkProblem p;
  KeepSite(ik, q0, "left_foot", p);
  KeepSite(ik, q0, "right_foot", p);
  p.targets.push_back(Target::Com(goal));
  const IkResult r = ik.Solve(p, q0);
  ASSERT_TRUE(r.converged) << FormatResiduals(r);
  fk.Set(r.qpos);
  EXPECT_LT((fk.Com() - goal).norm(), 1e-3);
}

TEST_F(WholeBodyIkTest, HandsToBoxFaces) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  const Eigen::Vector3d torso = fk.BodyPos(robot_->bodies().torso);
  // The two side faces of a 0.3 m wide box held 0.3 m in front of the torso, at chest height.
  const Eigen::Vector3d left = torso + Eigen::Vector3d(0.30, 0.15, 0.10);
  const Eigen::Vector3d right = torso + Eigen::Vector3d(0.30, -0.15, 0.10);
  IkProblem p;
  KeepSite(ik, q0, "left_foot", p);
  KeepSite(ik, q0, "right_foot", p);
  p.targets.push_back(Target::SitePosition("left_palm", left));
  p.targets.push_back(Target::SitePosition("right_palm", right));
  IkResult r;
  const double ms = TimedSolve(ik, p, q0, r);
  ASSERT_TRUE(r.converged) << FormatResiduals(r);
  fk.Set(r.qpos);
  const Eigen::Vector3d lp = fk.SitePos(robot_->sites().left_palm);
  const Eigen::Vector3d rp = fk.SitePos(robot_->sites().right_palm);
  EXPECT_LT((lp - left).norm(), 1e-3);
  EXPECT_LT((rp - right).norm(), 1e-3);
  EXPECT_NEAR((lp - rp).norm(), 0.30, 2e-3);
  ExpectWithinLimits(r.qpos);
  std::printf("[ timing ] hands to box: %d iterations, %.3f ms\n", r.iterations, ms);
}

TEST_F(WholeBodyIkTest, UnreachableTargetReportsResidualWithinLimits) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  IkProblem p;
  KeepSite(ik, q0, "left_foot", p);
  KeepSite(ik, q0, "right_foot", p);
  p.targets.push_back(Target::SitePosition(
      "left_palm", fk.SitePos(robot_->sites().left_palm) + Eigen::Vector3d(2.0, 0.0, 0.5)));
  IkResult r;
  const double ms = TimedSolve(ik, p, q0, r);
  EXPECT_FALSE(r.converged);
  ASSERT_EQ(r.residuals.size(), 5u);
  EXPECT_EQ(r.residuals[4].label, "left_palm position");
  EXPECT_GT(r.residuals[4].value, 0.1);
  EXPECT_FALSE(r.residuals[4].met());
  EXPECT_GT(r.MaxResidual(), 0.1);
  EXPECT_TRUE(r.qpos.allFinite());
  ExpectWithinLimits(r.qpos);
  // The report names the failed target and its residual, and RequireConverged throws with it.
  const std::string text = FormatResiduals(r);
  EXPECT_NE(text.find("left_palm position"), std::string::npos) << text;
  try {
    RequireConverged(r, "seed.yaml keyframe 3");
    FAIL() << "RequireConverged did not throw";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seed.yaml keyframe 3"), std::string::npos) << what;
    EXPECT_NE(what.find("left_palm position"), std::string::npos) << what;
  }
  std::printf("[ timing ] unreachable: %d iterations, %.3f ms, residual %.3f m\n", r.iterations, ms,
              r.residuals[4].value);
}

TEST_F(WholeBodyIkTest, LimitsHoldWhenTargetsPullPastThem) {
  // The knee cannot bend backwards: pulling the left foot up and behind the pelvis drives
  // several leg joints onto their limits, which must hold exactly.
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  IkProblem p;
  p.targets.push_back(Target::SitePosition(
      "left_foot", fk.SitePos(robot_->sites().left_foot) + Eigen::Vector3d(-0.6, 0.4, 0.5)));
  p.targets.push_back(Target::SitePosition(
      "right_palm", fk.SitePos(robot_->sites().right_palm) + Eigen::Vector3d(0.0, -1.0, -1.0)));
  p.locked_dofs = ik.RootDofs();
  const IkResult r = ik.Solve(p, q0);
  EXPECT_FALSE(r.converged);
  ExpectWithinLimits(r.qpos);
  int at_limit = 0;
  for (const robot::JointInfo& j : robot_->joints()) {
    if (r.qpos[j.qpos_adr] == j.lower || r.qpos[j.qpos_adr] == j.upper) ++at_limit;
  }
  EXPECT_GT(at_limit, 0);
}

TEST_F(WholeBodyIkTest, FootFlatOrientationHolds) {
  WholeBodyIk ik(*robot_);
  Eigen::VectorXd q0 = robot_->DefaultQpos();
  q0[robot_->joints().Get("left_ankle_pitch_joint").qpos_adr] += 0.3;
  q0[robot_->joints().Get("left_ankle_roll_joint").qpos_adr] += 0.15;
  q0[robot_->joints().Get("left_hip_yaw_joint").qpos_adr] += 0.2;
  const int lf = robot_->sites().left_foot;
  Fk fk(*robot_);
  fk.Set(q0);
  ASSERT_GT(std::acos(fk.SiteRot(lf)(2, 2)), 0.2);  // the sole is tilted to start with
  // Flat: rotate the sole so its z axis is world z, keeping its heading.
  const Eigen::Matrix3d rot = fk.SiteRot(lf);
  const Eigen::Quaterniond flat =
      Eigen::Quaterniond::FromTwoVectors(rot.col(2), Eigen::Vector3d::UnitZ()) *
      Eigen::Quaterniond(rot);
  IkProblem p;
  p.targets.push_back(Target::SiteOrientation("left_foot", flat));
  p.targets.push_back(Target::SitePosition("left_foot", fk.SitePos(lf)));
  p.locked_dofs = ik.RootDofs();
  const IkResult r = ik.Solve(p, q0);
  ASSERT_TRUE(r.converged) << FormatResiduals(r);
  fk.Set(r.qpos);
  EXPECT_LT(std::acos(std::min(1.0, fk.SiteRot(lf)(2, 2))), 1e-3);
  EXPECT_LT(RotationError(fk.SiteRot(lf), flat.toRotationMatrix()), 1e-3);
  ExpectWithinLimits(r.qpos);
}

TEST_F(WholeBodyIkTest, LockedJointsDoNotMove) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  Fk fk(*robot_);
  fk.Set(q0);
  IkProblem p;
  p.targets.push_back(Target::SitePosition(
      "left_palm", fk.SitePos(robot_->sites().left_palm) + Eigen::Vector3d(0.1, 0.0, 0.1)));
  p.locked_dofs = ik.RootDofs();
  for (const char* name :
       {"waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint", "left_elbow_joint"}) {
    p.locked_dofs.push_back(ik.JointDof(name));
  }
  const IkResult r = ik.Solve(p, q0);
  ASSERT_TRUE(r.converged) << FormatResiduals(r);
  for (const char* name :
       {"waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint", "left_elbow_joint"}) {
    const int a = robot_->joints().Get(name).qpos_adr;
    EXPECT_EQ(r.qpos[a], q0[a]) << name;
  }
  EXPECT_EQ(r.qpos.head(7), q0.head(7));
}

TEST_F(WholeBodyIkTest, Deterministic) {
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  IkResult results[2];
  for (IkResult& r : results) {
    WholeBodyIk ik(*robot_);  // a fresh solver each time
    IkProblem p;
    KeepSite(ik, q0, "left_foot", p);
    KeepSite(ik, q0, "right_foot", p);
    p.targets.push_back(Target::ComXY(ik.Com(q0).head<2>() + Eigen::Vector2d(0.03, 0.02)));
    p.targets.push_back(Target::SitePosition(
        "right_palm", ik.SitePosition(q0, "right_palm") + Eigen::Vector3d(0.2, 0.0, 0.2)));
    r = ik.Solve(p, q0);
    // A second solve on the same instance must not depend on its scratch state.
    const IkResult again = ik.Solve(p, q0);
    ASSERT_EQ(again.qpos.size(), r.qpos.size());
    EXPECT_EQ(std::memcmp(again.qpos.data(), r.qpos.data(),
                          sizeof(double) * static_cast<size_t>(r.qpos.size())),
              0);
  }
  ASSERT_EQ(results[0].qpos.size(), results[1].qpos.size());
  EXPECT_EQ(std::memcmp(results[0].qpos.data(), results[1].qpos.data(),
                        sizeof(double) * static_cast<size_t>(results[0].qpos.size())),
            0);
  EXPECT_EQ(results[0].iterations, results[1].iterations);
}

TEST_F(WholeBodyIkTest, UnknownNamesFailWithNearest) {
  WholeBodyIk ik(*robot_);
  const Eigen::VectorXd q0 = robot_->DefaultQpos();
  IkProblem p;
  p.targets.push_back(Target::SitePosition("left_fot", Eigen::Vector3d::Zero()));
  try {
    ik.Solve(p, q0);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("left_fot"), std::string::npos) << what;
    EXPECT_NE(what.find("left_foot"), std::string::npos) << what;
  }
  p.targets[0] = Target::BodyOrientation("pelvsi", Eigen::Quaterniond::Identity());
  try {
    ik.Solve(p, q0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pelvis"), std::string::npos) << e.what();
  }
  p.targets.clear();
  p.locked_dofs = {99};
  EXPECT_THROW(ik.Solve(p, q0), Error);
  EXPECT_THROW(ik.Solve(IkProblem{}, Eigen::VectorXd::Zero(3)), Error);
}

}  // namespace
}  // namespace dart::kinematics
