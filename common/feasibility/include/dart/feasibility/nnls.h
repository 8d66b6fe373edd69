// Non-negative least squares with a small Tikhonov term, for distributing a required wrench
// over friction-pyramid edges: min ||A x - b||^2 + eps ||x||^2 subject to x >= 0.
// Lawson-Hanson active set on the normal equations; the eps term keeps every passive-set
// subproblem positive definite and picks the least-norm split among exact ones.
#pragma once

#include <Eigen/Core>

namespace dart::feasibility {

struct NnlsResult {
  Eigen::VectorXd x;         // the minimiser, all entries >= 0
  Eigen::VectorXd residual;  // A x - b
  int iterations = 0;
  bool converged = false;  // false only when max_iterations was reached
};

// A is m x n (any m, n >= 0), b has m rows, eps > 0. Deterministic: same input, same output.
NnlsResult SolveNnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double eps = 1e-6,
                     int max_iterations = 0 /* 0: 3 n + 30 */);

}  // namespace dart::feasibility
