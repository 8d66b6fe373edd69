// Discrete algebraic Riccati equation P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q, solved over Eigen.
#pragma once

#include <Eigen/Core>

namespace dart::balance {

enum class DareMethod {
  kDoubling,   // structured doubling algorithm: quadratic convergence (default)
  kIteration,  // plain Riccati recursion P <- Ric(P) from P = Q: linear convergence
};

struct DareResult {
  Eigen::MatrixXd p;    // the stabilising solution (symmetric, positive semi-definite)
  int iterations = 0;   // iterations until the update fell below the tolerance
  double residual = 0;  // ||Ric(P) - P||_F / ||P||_F
};

// Throws dart::Error on mismatched sizes, a non-symmetric Q/R, or no convergence within
// max_iterations (e.g. (A, B) not stabilisable).
DareResult SolveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, DareMethod method = DareMethod::kDoubling,
                     double tolerance = 1e-13, int max_iterations = 0);

// ||A'PA - A'PB (R + B'PB)^-1 B'PA + Q - P||_F / ||P||_F.
double DareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                    const Eigen::MatrixXd& r, const Eigen::MatrixXd& p);

// Largest |eigenvalue| of a square matrix.
double SpectralRadius(const Eigen::MatrixXd& m);

}  // namespace dart::balance
