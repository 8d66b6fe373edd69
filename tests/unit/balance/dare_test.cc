#include "dart/balance/dare.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "dart/balance/preview_controller.h"
#include "dart/core/error.h"

namespace dart::balance {
namespace {

TEST(Dare, ScalarMatchesClosedForm) {
  // x+ = a x + b u: P solves b^2 P^2 - (a^2 - 1) r ... ; closed form of the quadratic.
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  Eigen::MatrixXd am(1, 1), bm(1, 1), qm(1, 1), rm(1, 1);
  am << a;
  bm << b;
  qm << q;
  rm << r;
  // P = a^2 P r / (r + b^2 P) + q  <=>  b^2 P^2 + (r - a^2 r - q b^2) P - q r = 0.
  const double qa = b * b, qb = r - a * a * r - q * b * b, qc = -q * r;
  const double expected = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  for (DareMethod method : {DareMethod::kDoubling, DareMethod::kIteration}) {
    const DareResult result = SolveDare(am, bm, qm, rm, method);
    EXPECT_NEAR(result.p(0, 0), expected, 1e-10 * expected);
    EXPECT_LT(result.residual, 1e-12);
  }
}

TEST(Dare, UnstabilisableSystemFails) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2) * 1.5;
  Eigen::MatrixXd b(2, 1);
  b << 1, 0;  // the second mode is unstable and not reachable
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd r = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROW(SolveDare(a, b, q, r), Error);
}

TEST(Dare, BadSizesFail) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd b = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(SolveDare(a, b, a, Eigen::MatrixXd::Identity(1, 1)), Error);
  Eigen::MatrixXd b2 = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(SolveDare(a, b2, a, -Eigen::MatrixXd::Identity(1, 1)), Error);
}

// The augmented preview system at 50 Hz and at Kajita's 200 Hz: the DARE holds to 1e-9
// relative, both solvers agree, P is symmetric positive semi-definite, the loop is stable.
TEST(Dare, AugmentedPreviewSystem) {
  for (double dt : {0.02, 0.005}) {
    PreviewParams params;
    params.dt = dt;
    const PreviewGains gains = ComputePreviewGains(params);
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(4, 4);
    q(0, 0) = params.qe;
    Eigen::MatrixXd r(1, 1);
    r << params.r;
    const Eigen::MatrixXd a = gains.a_aug;
    const Eigen::MatrixXd b = gains.b_aug;
    const Eigen::MatrixXd p = gains.p;
    EXPECT_LT(DareResidual(a, b, q, r, p), 1e-9) << "dt " << dt;
    EXPECT_LT(gains.dare_residual, 1e-9);
    EXPECT_LT((p - p.transpose()).norm(), 1e-12 * p.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * p.norm());
    EXPECT_LT(gains.spectral_radius, 1.0) << "dt " << dt;
    EXPECT_LT(SpectralRadius(gains.closed_loop), 1.0);

    const DareResult iter = SolveDare(a, b, q, r, DareMethod::kIteration);
    EXPECT_LT((iter.p - p).norm(), 1e-7 * p.norm()) << "dt " << dt;
    std::cout << "dt " << dt << ": doubling " << gains.dare_iterations << " it, residual "
              << gains.dare_residual << "; iteration " << iter.iterations << " it, residual "
              << iter.residual << "; spectral radius " << gains.spectral_radius << "; Gi "
              << gains.gi << " Gx " << gains.gx << "\n";
  }
}

}  // namespace
}  // namespace dart::balance
