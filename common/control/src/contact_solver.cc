#include "dart/control/contact_solver.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <numbers>

#include "dart/core/error.h"
#include "dart/feasibility/nnls.h"

namespace dart::control {

std::vector<Eigen::Vector3d> PyramidEdges(const Eigen::Vector3d& normal, double mu, int edges) {
  const Eigen::Vector3d n = normal.normalized();
  Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::UnitY());
  if (t1.norm() < 1e-6) t1 = n.cross(Eigen::Vector3d::UnitX());
  t1.normalize();
  const Eigen::Vector3d t2 = n.cross(t1);
  // Edges at mu cos(pi / edges) span a pyramid whose faces touch the cone from inside.
  const double mu_in = mu * std::cos(std::numbers::pi / edges);
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(edges));
  for (int j = 0; j < edges; ++j) {
    const double th = 2.0 * std::numbers::pi * j / edges;
    dirs.push_back((n + mu_in * (std::cos(th) * t1 + std::sin(th) * t2)).normalized());
  }
  return dirs;
}

ContactSolution SolveWholeBody(const WholeBodyProblem& p, const ContactSolverOptions& options) {
  const int n = static_cast<int>(p.mass.rows());
  if (n < 6 || p.mass.cols() != n) {
    Fail("whole-body QP: the inertia is {} x {}, expected n x n with n >= 6", p.mass.rows(),
         p.mass.cols());
  }
  if (p.bias.size() != n || p.desired.size() != n || (p.known.size() != 0 && p.known.size() != n)) {
    Fail("whole-body QP: bias, desired and known need {} entries", n);
  }
  const int m = static_cast<int>(p.constraint.rows());
  if (m > 0 && (p.constraint.cols() != n || p.constraint_rhs.size() != m)) {
    Fail("whole-body QP: the constraint is {} x {} with {} right-hand sides, expected {} columns",
         m, p.constraint.cols(), p.constraint_rhs.size(), n);
  }
  if (options.edges < 3) Fail("contact solver: edges = {}, expected >= 3", options.edges);
  if (!(options.mu > 0)) Fail("contact solver: mu = {}, expected > 0", options.mu);
  if (!(options.regularisation > 0)) {
    Fail("contact solver: regularisation = {}, expected > 0", options.regularisation);
  }
  if (!(options.dynamics_weight > 0)) {
    Fail("contact solver: dynamics_weight = {}, expected > 0", options.dynamics_weight);
  }
  if ((options.weights.array() < 0).any() || options.joint_weight < 0) {
    Fail("contact solver: negative acceleration weight");
  }
  {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(p.mass.topLeftCorner(6, 6));
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 1e-12).all()) {
      Fail("contact solver: the base inertia is not positive definite");
    }
  }
  const int k = options.edges;
  const int np = static_cast<int>(p.points.size());
  const int nl = k * np;

  // A: base generalised force per unit coefficient (6 x nl); full: n x nl.
  Eigen::MatrixXd a_full(n, nl);
  std::vector<std::vector<Eigen::Vector3d>> dirs;
  dirs.reserve(p.points.size());
  for (int i = 0; i < np; ++i) {
    const ContactPoint& c = p.points[static_cast<size_t>(i)];
    if (c.jacobian.rows() != 3 || c.jacobian.cols() != n) {
      Fail("contact solver: point {} has a {} x {} Jacobian, expected 3 x {}", i, c.jacobian.rows(),
           c.jacobian.cols(), n);
    }
    dirs.push_back(PyramidEdges(c.normal, options.mu, k));
    for (int j = 0; j < k; ++j) {
      a_full.col(k * i + j) = c.jacobian.transpose() * dirs.back()[static_cast<size_t>(j)];
    }
  }
  const Eigen::MatrixXd a_base = a_full.topRows(6);
  const Eigen::VectorXd known = p.known.size() == n ? p.known : Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd m_b = p.mass.topRows(6);
  const Eigen::VectorXd hk_b = (p.bias - known).head(6);

  // Minimum normal force: lambda = lambda0 + mu, mu >= 0.
  Eigen::VectorXd lambda0 = Eigen::VectorXd::Zero(nl);
  if (options.min_normal > 0) {
    for (int i = 0; i < np; ++i) {
      const Eigen::Vector3d nn = p.points[static_cast<size_t>(i)].normal.normalized();
      for (int j = 0; j < k; ++j) {
        lambda0[k * i + j] =
            options.min_normal / (k * nn.dot(dirs[static_cast<size_t>(i)][static_cast<size_t>(j)]));
      }
    }
  }

  // a = a0 + N z over the constraint's solutions.
  Eigen::VectorXd a0 = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd null;
  if (m > 0) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.constraint,
                                                Eigen::ComputeFullV | Eigen::ComputeFullU);
    const Eigen::VectorXd s = svd.singularValues();
    int rank = 0;
    const double tol = 1e-9 * std::max(1.0, s.size() ? s[0] : 0.0);
    while (rank < s.size() && s[rank] > tol) ++rank;
    const Eigen::MatrixXd& v = svd.matrixV();
    const Eigen::MatrixXd& u = svd.matrixU();
    a0 = v.leftCols(rank) * (s.head(rank).cwiseInverse().asDiagonal() *
                             (u.leftCols(rank).transpose() * p.constraint_rhs));
    null = v.rightCols(n - rank);
  } else {
    null = Eigen::MatrixXd::Identity(n, n);
  }
  Eigen::VectorXd w(n);
  w.head(6) = options.weights;
  w.tail(n - 6).setConstant(options.joint_weight);
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const double sr = std::sqrt(options.dynamics_weight);
  const int nz = static_cast<int>(null.cols());

  // Least squares in z for fixed lambda: G z ~ g0 + H lambda. Rows: the acceleration error,
  // the tasks, the base dynamics (last 6).
  int task_rows = 0;
  for (const AccelerationTask& t : p.tasks) {
    if (t.jacobian.cols() != n || t.jacobian.rows() != t.target.size() || t.weight < 0) {
      Fail("whole-body QP: a task is {} x {} with {} targets and weight {}, expected r x {}",
           t.jacobian.rows(), t.jacobian.cols(), t.target.size(), t.weight, n);
    }
    task_rows += static_cast<int>(t.jacobian.rows());
  }
  const int rows = n + task_rows + 6;
  Eigen::MatrixXd g(rows, nz);
  Eigen::VectorXd g0(rows);
  g.topRows(n) = sw.asDiagonal() * null;
  g0.head(n) = sw.cwiseProduct(p.desired - a0);
  int row = n;
  for (const AccelerationTask& t : p.tasks) {
    const int rt = static_cast<int>(t.jacobian.rows());
    const double st = std::sqrt(t.weight);
    g.middleRows(row, rt) = st * (t.jacobian * null);
    g0.segment(row, rt) = st * (t.target - t.jacobian * a0);
    row += rt;
  }
  g.bottomRows(6) = sr * (m_b * null);
  g0.tail(6) = -sr * (m_b * a0 + hk_b);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(rows, nl);
  h.bottomRows(6) = sr * a_base;

  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(g);
  // P = projector onto range(G)'s complement, applied as x - Q1 Q1' x.
  const int r = static_cast<int>(qr.rank());
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, rows);
  const Eigen::MatrixXd q1 = q.leftCols(r);
  auto project = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    return x - q1 * (q1.transpose() * x);
  };

  ContactSolution sol;
  sol.lambda = lambda0;
  if (nl > 0) {
    // Per-point regularisers by scaling: mu_j = s_j lambda_j, eps |mu|^2 = sum (eps + e_i)
    // lambda^2.
    Eigen::VectorXd scale(nl);
    for (int i = 0; i < np; ++i) {
      const double extra = std::max(0.0, p.points[static_cast<size_t>(i)].regularisation);
      scale.segment(k * i, k).setConstant(
          std::sqrt((options.regularisation + extra) / options.regularisation));
    }
    const Eigen::MatrixXd ph = project(h) * scale.cwiseInverse().asDiagonal();
    const Eigen::VectorXd b = -project(g0 + h * lambda0);
    const feasibility::NnlsResult nn = feasibility::SolveNnls(ph, b, options.regularisation);
    sol.lambda = nn.x.cwiseQuotient(scale) + lambda0;
    sol.iterations = nn.iterations;
    sol.converged = nn.converged;
  }
  const Eigen::VectorXd rhs = g0 + h * sol.lambda;
  const Eigen::VectorXd z = nz > 0 ? Eigen::VectorXd(qr.solve(rhs)) : Eigen::VectorXd(0);
  sol.acceleration = a0 + (nz > 0 ? Eigen::VectorXd(null * z) : Eigen::VectorXd::Zero(n));

  const Eigen::VectorXd supplied = a_full * sol.lambda;  // J' f
  sol.residual = supplied.head(6) - (m_b * p.desired + hk_b);
  sol.base_delta = (sol.acceleration - p.desired).head(6);
  sol.dynamics_error = (m_b * sol.acceleration + hk_b - supplied.head(6)).norm();
  sol.torque = (p.mass * sol.acceleration + p.bias - known - supplied).tail(n - 6);
  sol.forces.reserve(p.points.size());
  for (int i = 0; i < np; ++i) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int j = 0; j < k; ++j) {
      f += sol.lambda[k * i + j] * dirs[static_cast<size_t>(i)][static_cast<size_t>(j)];
    }
    sol.forces.push_back(f);
    sol.total_force += f;
  }
  return sol;
}

ContactSolution SolveContactForces(const Matrix6d& m_bb, const Vector6d& r,
                                   const std::vector<ContactPoint>& points,
                                   const ContactSolverOptions& options) {
  WholeBodyProblem p;
  p.mass = m_bb;
  p.bias = r;  // a_des = 0: r = M_b a_des + h_b is all bias
  p.desired = Eigen::VectorXd::Zero(6);
  p.points = points;
  return SolveWholeBody(p, options);
}

}  // namespace dart::control
