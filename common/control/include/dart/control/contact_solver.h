// The whole-body QP of the controller and its contact-force core. Unknowns: the generalised
// acceleration a (n dofs, the first 6 the unactuated floating base) and non-negative
// friction-pyramid coefficients lambda at the contact points (forces f = D lambda):
//
//   min  ||W^(1/2) (a - a_des)||^2 + sum_t w_t ||J_t a - b_t||^2
//        + rho ||M_b a + h_b - k_b - J_b' D lambda||^2 + eps ||lambda||^2
//   s.t. C a = c                 (stance feet do not accelerate: contact consistency)
//        lambda >= 0             (forces inside the pyramids inscribed in the friction cones)
//
// M_b, h_b, k_b are the base rows of the joint-space inertia, the bias forces and known external
// generalised forces: the base has no actuator, so only contacts can move it, and rho (large)
// makes that equation all but hard. With the points at the corners of a sole, non-negative
// pyramid forces keep the centre of pressure on the sole: the friction-cone and CoP limits of a
// contact-wrench QP. The equality is eliminated exactly (a = a0 + N z, N a basis of C's null
// space); z is then a linear function of lambda (least squares), which leaves a non-negative
// least-squares problem in lambda solved exactly by the Lawson-Hanson NNLS of dart::feasibility.
// The joint torques follow from the joint rows: tau = (M a + h - k - J' f)_joints.
// What the contacts cannot supply is reported as the residual J_b' f - (M_b a_des + h_b - k_b):
// zero when the desired motion is feasible.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dart::control {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct ContactSolverOptions {
  double mu = 0.7;               // friction coefficient of the pyramids
  int edges = 4;                 // pyramid edges per point (>= 3); inscribed in the cone of mu
  double regularisation = 1e-6;  // eps, per N^2
  double dynamics_weight = 1e4;  // rho, per N^2: the base equation of motion
  // Weights of the acceleration error, qvel order of a free joint: 3 linear (world), 3 angular
  // (body frame); joints use joint_weight.
  Vector6d weights = (Vector6d() << 1, 1, 1, 1, 1, 1).finished();
  double joint_weight = 0.01;
  double min_normal = 0.0;  // N, lower bound on each point's normal force (0: none)
};

// One contact point: where it is, its surface normal (into the robot) and its Jacobian rows.
struct ContactPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // 3 x n translational Jacobian of the point (world frame), n the robot's dofs, base first.
  Eigen::MatrixXd jacobian;
  // Extra force regulariser of this point (per N^2, added to eps): a point being unloaded
  // (a foot about to lift off, or just touching down) carries only what the others cannot.
  double regularisation = 0.0;
};

// A weighted acceleration task: weight ||J a - target||^2 joins the objective (e.g. the CoM
// acceleration, a swing foot's acceleration).
struct AccelerationTask {
  Eigen::MatrixXd jacobian;  // r x n
  Eigen::VectorXd target;    // r
  double weight = 1.0;
};

struct WholeBodyProblem {
  Eigen::MatrixXd mass;     // n x n joint-space inertia (n >= 6, base first)
  Eigen::VectorXd bias;     // n: Coriolis, centrifugal and gravity forces
  Eigen::VectorXd known;    // n: known external generalised forces (empty: none)
  Eigen::VectorXd desired;  // n: a_des
  std::vector<ContactPoint> points;
  Eigen::MatrixXd constraint;      // m x n: C (m = 0: none)
  Eigen::VectorXd constraint_rhs;  // m: c
  std::vector<AccelerationTask> tasks;
};

struct ContactSolution {
  Eigen::VectorXd acceleration;            // a (n)
  Eigen::VectorXd torque;                  // (M a + h - k - J' f) without the base rows (n - 6)
  Eigen::VectorXd lambda;                  // pyramid coefficients, edges per point
  std::vector<Eigen::Vector3d> forces;     // per point, world frame (N)
  Vector6d base_delta = Vector6d::Zero();  // a - a_des on the base
  Vector6d residual = Vector6d::Zero();    // J_b' f - (M_b a_des + h_b - k_b)
  double dynamics_error = 0.0;             // |M_b a + h_b - k_b - J_b' f| (N, ~0: rho made it hard)
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero();  // sum of the point forces (N)
  int iterations = 0;
  bool converged = true;
  double ResidualForce() const { return residual.head<3>().norm(); }   // N
  double ResidualMoment() const { return residual.tail<3>().norm(); }  // N m
};

// Unit edge directions of the pyramid inscribed in the friction cone of `mu` about `normal`.
std::vector<Eigen::Vector3d> PyramidEdges(const Eigen::Vector3d& normal, double mu, int edges);

// Solves the QP. Throws dart::Error for bad sizes or options.
ContactSolution SolveWholeBody(const WholeBodyProblem& problem,
                               const ContactSolverOptions& options);

// The floating base alone (n = 6, no constraint): m_bb the base inertia, r = M_b a_des + h_b the
// generalised force the desired base motion needs. Hand-made cases use this form.
ContactSolution SolveContactForces(const Matrix6d& m_bb, const Vector6d& r,
                                   const std::vector<ContactPoint>& points,
                                   const ContactSolverOptions& options);

}  // namespace dart::control
