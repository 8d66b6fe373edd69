// Whole-body inverse kinematics on the G1 (floating base: qpos = 7 free-joint values + 29
// joints, qvel-space steps of size nv) by iterated weighted damped least squares with MuJoCo
// Jacobians (mj_jacSite / mj_jacBody / mj_jacSubtreeCom after mj_kinematics + mj_comPos; steps
// applied with mj_integratePos). Levenberg-Marquardt: a step that raises the cost is rejected and
// the damping raised. Joint limits: each step is clamped to the limits and re-linearised; a joint
// resting on a limit whose step pushes outward is frozen for that step (a simple active set), so
// the solver does not stall against a limit. Single-threaded and deterministic: the same input
// gives a bit-identical qpos.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dart/kinematics/ik_target.h"
#include "dart/robot/robot_model.h"

namespace dart::kinematics {

struct IkOptions {
  int max_iterations = 200;
  double damping = 1e-3;          // initial LM damping lambda (added to the normal equations)
  double min_damping = 1e-6;      // lambda shrinks by 10 after an accepted step, not below this
  double max_damping = 1e6;       // lambda grows by 10 after a rejected step; above this: stop
  double max_step = 0.2;          // largest qvel-space step norm per iteration (rad, m)
  double step_tolerance = 1e-10;  // stop when the accepted step norm falls below this
  // Stop when an accepted step (posture term already dropped) lowers the cost by less than this
  // fraction: the targets are out of reach and the solve has settled.
  double stall_tolerance = 1e-8;
};

// One solve: the targets, a posture regulariser and locked dofs.
struct IkProblem {
  std::vector<Target> targets;
  // Pulls every free dof towards this qpos (size nq) with `posture_weight`, in the tangent space
  // (mj_differentiatePos); empty = the initial qpos. It picks one solution among the many the
  // targets allow; it is small so that it biases the targets by far less than their tolerance.
  Eigen::VectorXd posture_reference;
  double posture_weight = 1e-4;
  // qvel indices (0..nv-1) that do not move: e.g. RootDofs() to fix the pelvis.
  std::vector<int> locked_dofs;
};

struct TargetResidual {
  std::string label;  // Target::Label()
  TargetKind kind = TargetKind::kPosition;
  double value = 0.0;  // m (positions, CoM) or rad (orientation)
  double tolerance = 0.0;
  bool met() const { return value <= tolerance; }
  const char* unit() const { return kind == TargetKind::kOrientation ? "rad" : "m"; }
};

struct IkResult {
  Eigen::VectorXd qpos;                   // size nq, joints within their limits
  std::vector<TargetResidual> residuals;  // one per target, in IkProblem::targets order
  int iterations = 0;
  bool converged = false;  // every target within its tolerance
  double MaxResidual() const;
};

// "left_foot position 0.1340 m (tolerance 0.0001), com xy 0.00001 m (ok)": every target.
std::string FormatResiduals(const IkResult& result);
// Throws dart::Error "<context>: IK did not converge after N iterations: <residuals>" unless
// the result converged (e.g. context = "seed.yaml keyframe 3").
void RequireConverged(const IkResult& result, const std::string& context);

class WholeBodyIk {
 public:
  // Keeps a pointer to `robot`, which must outlive the solver.
  explicit WholeBodyIk(const robot::RobotModel& robot, IkOptions options = {});

  // Solves from `initial_qpos` (size nq). Throws dart::Error for a target naming an unknown
  // body or site (with the nearest valid name), a bad size or a locked dof out of range; a
  // solve that does not converge is not an error: see IkResult::converged and residuals.
  IkResult Solve(const IkProblem& problem, const Eigen::VectorXd& initial_qpos) const;

  // Forward kinematics helpers (world frame) for building targets.
  Eigen::Vector3d SitePosition(const Eigen::VectorXd& qpos, const std::string& site) const;
  Eigen::Quaterniond SiteOrientation(const Eigen::VectorXd& qpos, const std::string& site) const;
  Eigen::Vector3d BodyPosition(const Eigen::VectorXd& qpos, const std::string& body) const;
  Eigen::Quaterniond BodyOrientation(const Eigen::VectorXd& qpos, const std::string& body) const;
  Eigen::Vector3d Com(const Eigen::VectorXd& qpos) const;  // of the robot (pelvis subtree)
  // Position and orientation targets that hold a site where it is at `qpos` (e.g. a stance
  // foot's sole): {SitePosition, SiteOrientation}.
  std::vector<Target> HoldSitePose(const Eigen::VectorXd& qpos, const std::string& site,
                                   double weight = 1.0) const;

  // The six qvel indices of the free joint, and the qvel index of a named joint.
  std::vector<int> RootDofs() const;
  int JointDof(const std::string& joint) const;

  const robot::RobotModel& robot() const { return *robot_; }
  const IkOptions& options() const { return options_; }

 private:
  void Forward(const Eigen::VectorXd& qpos) const;

  const robot::RobotModel* robot_;
  IkOptions options_;
  robot::DataPtr data_;  // scratch; Solve is const but not re-entrant on one instance
};

}  // namespace dart::kinematics
