#include "dart/feasibility/nnls.h"

#include <gtest/gtest.h>

#include <random>

namespace dart::feasibility {
namespace {

TEST(Nnls, UnconstrainedOptimumWhenNonNegative) {
  Eigen::MatrixXd a(3, 2);
  a << 1, 0, 0, 1, 1, 1;
  const Eigen::VectorXd x_true = Eigen::Vector2d(2.0, 3.0);
  const NnlsResult r = SolveNnls(a, a * x_true, 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x(0), 2.0, 1e-8);
  EXPECT_NEAR(r.x(1), 3.0, 1e-8);
  EXPECT_LT(r.residual.norm(), 1e-8);
}

TEST(Nnls, ClampsNegativeComponent) {
  // min (x0 - 1)^2 + (x1 + 2)^2, x >= 0: x = (1, 0), residual (0, 2).
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  const NnlsResult r = SolveNnls(a, Eigen::Vector2d(1.0, -2.0), 1e-12);
  EXPECT_NEAR(r.x(0), 1.0, 1e-9);
  EXPECT_EQ(r.x(1), 0.0);
  EXPECT_NEAR(r.residual(1), 2.0, 1e-9);
}

TEST(Nnls, SatisfiesKktOnRandomProblems) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 6, n = 8 + trial % 40;
    Eigen::MatrixXd a(m, n);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      b(i) = 100 * normal(rng);
      for (int j = 0; j < n; ++j) a(i, j) = normal(rng);
    }
    const double eps = 1e-6;
    const NnlsResult r = SolveNnls(a, b, eps);
    ASSERT_TRUE(r.converged) << trial;
    const Eigen::VectorXd grad = a.transpose() * (a * r.x - b) + eps * r.x;
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(r.x(j), 0.0);
      EXPECT_GT(grad(j), -1e-6 * (1 + b.norm())) << trial << " " << j;
      if (r.x(j) > 0) {
        EXPECT_NEAR(grad(j), 0.0, 1e-6 * (1 + b.norm())) << trial << " " << j;
      }
    }
  }
}

TEST(Nnls, NoVariablesLeavesEverythingResidual) {
  const NnlsResult r = SolveNnls(Eigen::MatrixXd(6, 0), Eigen::VectorXd::Ones(6));
  EXPECT_EQ(r.x.size(), 0);
  EXPECT_DOUBLE_EQ(r.residual.norm(), Eigen::VectorXd::Ones(6).norm());
}

}  // namespace
}  // namespace dart::feasibility
