#include "dart/feasibility/nnls.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <limits>
#include <vector>

namespace dart::feasibility {
namespace {

// Solves the normal equations restricted to the passive set P: G_PP z = c_P.
Eigen::VectorXd SolvePassive(const Eigen::MatrixXd& g, const Eigen::VectorXd& c,
                             const std::vector<bool>& passive) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(passive.size()); ++i) {
    if (passive[static_cast<size_t>(i)]) idx.push_back(i);
  }
  const int k = static_cast<int>(idx.size());
  Eigen::MatrixXd gp(k, k);
  Eigen::VectorXd cp(k);
  for (int r = 0; r < k; ++r) {
    cp(r) = c(idx[static_cast<size_t>(r)]);
    for (int s = 0; s < k; ++s)
      gp(r, s) = g(idx[static_cast<size_t>(r)], idx[static_cast<size_t>(s)]);
  }
  const Eigen::VectorXd zp = gp.llt().solve(cp);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(g.rows());
  for (int r = 0; r < k; ++r) z(idx[static_cast<size_t>(r)]) = zp(r);
  return z;
}

}  // namespace

NnlsResult SolveNnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double eps,
                     int max_iterations) {
  const int n = static_cast<int>(a.cols());
  NnlsResult out;
  out.x = Eigen::VectorXd::Zero(n);
  if (max_iterations <= 0) max_iterations = 3 * n + 30;
  if (n == 0) {
    out.residual = -b;
    out.converged = true;
    return out;
  }
  const Eigen::MatrixXd g = a.transpose() * a + eps * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd c = a.transpose() * b;
  // Tolerance on the gradient relative to the problem's scale.
  const double tol = 1e-12 * (1.0 + c.cwiseAbs().maxCoeff()) * (1.0 + g.diagonal().maxCoeff());
  std::vector<bool> passive(static_cast<size_t>(n), false);
  Eigen::VectorXd& x = out.x;
  out.converged = false;
  while (out.iterations < max_iterations) {
    // Dual: the negative gradient of 0.5 x'Gx - c'x.
    const Eigen::VectorXd w = c - g * x;
    int best = -1;
    double best_w = tol;
    for (int i = 0; i < n; ++i) {
      if (!passive[static_cast<size_t>(i)] && w(i) > best_w) {
        best_w = w(i);
        best = i;
      }
    }
    if (best < 0) {
      out.converged = true;
      break;
    }
    passive[static_cast<size_t>(best)] = true;
    bool stalled = false;
    // Inner loop: keep the passive solution feasible by stepping back to the boundary.
    for (bool first = true;; first = false) {
      ++out.iterations;
      const Eigen::VectorXd z = SolvePassive(g, c, passive);
      if (first && z(best) <= 0.0) {
        // Rounding: the most promising variable cannot enter; x is optimal to working precision.
        passive[static_cast<size_t>(best)] = false;
        stalled = true;
        break;
      }
      bool feasible = true;
      for (int i = 0; i < n; ++i) {
        if (passive[static_cast<size_t>(i)] && z(i) <= 0.0) feasible = false;
      }
      if (feasible) {
        x = z;
        break;
      }
      double alpha = std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        if (passive[static_cast<size_t>(i)] && z(i) <= 0.0) {
          alpha = std::min(alpha, x(i) / (x(i) - z(i)));
        }
      }
      x += alpha * (z - x);
      for (int i = 0; i < n; ++i) {
        if (passive[static_cast<size_t>(i)] && x(i) <= 1e-14 * (1.0 + x.cwiseAbs().maxCoeff())) {
          passive[static_cast<size_t>(i)] = false;
          x(i) = 0.0;
        }
      }
      if (out.iterations >= max_iterations) break;
    }
    if (stalled) {
      out.converged = true;
      break;
    }
  }
  out.residual = a * x - b;
  return out;
}

}  // namespace dart::feasibility
