#include "dart/balance/dare.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "dart/core/error.h"

namespace dart::balance {
namespace {

Eigen::MatrixXd RiccatiMap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                           const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd bp = b.transpose() * p;
  const Eigen::MatrixXd s = r + bp * b;
  const Eigen::MatrixXd k = s.ldlt().solve(bp * a);  // (R + B'PB)^-1 B'PA
  Eigen::MatrixXd next = a.transpose() * p * a - (bp * a).transpose() * k + q;
  return (next + next.transpose()) / 2;  // keep it symmetric against round-off
}

void CheckSizes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                const Eigen::MatrixXd& r) {
  const auto n = a.rows();
  if (a.cols() != n || n == 0) Fail("DARE: A must be square and non-empty, got {}x{}", n, a.cols());
  if (b.rows() != n || b.cols() == 0)
    Fail("DARE: B must be {}xm, got {}x{}", n, b.rows(), b.cols());
  if (q.rows() != n || q.cols() != n)
    Fail("DARE: Q must be {}x{}, got {}x{}", n, n, q.rows(), q.cols());
  if (r.rows() != b.cols() || r.cols() != b.cols()) {
    Fail("DARE: R must be {}x{}, got {}x{}", b.cols(), b.cols(), r.rows(), r.cols());
  }
  if (!a.allFinite() || !b.allFinite() || !q.allFinite() || !r.allFinite()) {
    Fail("DARE: A, B, Q and R must be finite");
  }
  if ((q - q.transpose()).norm() > 1e-12 * (1 + q.norm())) Fail("DARE: Q must be symmetric");
  if ((r - r.transpose()).norm() > 1e-12 * (1 + r.norm())) Fail("DARE: R must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> r_llt(r);
  if (r_llt.info() != Eigen::Success) Fail("DARE: R must be positive definite");
}

}  // namespace

double DareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                    const Eigen::MatrixXd& r, const Eigen::MatrixXd& p) {
  const double scale = p.norm();
  return (RiccatiMap(a, b, q, r, p) - p).norm() / (scale > 0 ? scale : 1.0);
}

double SpectralRadius(const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols() || m.rows() == 0) Fail("spectral radius: matrix must be square");
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

DareResult SolveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, DareMethod method, double tolerance,
                     int max_iterations) {
  CheckSizes(a, b, q, r);
  const auto n = a.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  DareResult result;
  bool converged = false;
  if (method == DareMethod::kDoubling) {
    // Structured doubling (Chu, Fan, Lin 2005): H_k converges quadratically to P.
    if (max_iterations <= 0) max_iterations = 100;
    Eigen::MatrixXd ak = a;
    Eigen::MatrixXd gk = b * r.ldlt().solve(b.transpose());
    Eigen::MatrixXd hk = q;
    for (int it = 1; it <= max_iterations; ++it) {
      const Eigen::PartialPivLU<Eigen::MatrixXd> w(identity + gk * hk);
      const Eigen::MatrixXd w_a = w.solve(ak);  // W^-1 A_k
      const Eigen::MatrixXd w_g = w.solve(gk);  // W^-1 G_k
      Eigen::MatrixXd h_next = hk + ak.transpose() * hk * w_a;
      Eigen::MatrixXd g_next = gk + ak * w_g * ak.transpose();
      h_next = (h_next + h_next.transpose()) / 2;
      g_next = (g_next + g_next.transpose()) / 2;
      ak = ak * w_a;
      const double change = (h_next - hk).norm();
      hk = std::move(h_next);
      gk = std::move(g_next);
      result.iterations = it;
      if (!hk.allFinite()) break;
      if (change <= tolerance * std::max(1.0, hk.norm())) {
        converged = true;
        break;
      }
    }
    result.p = hk;
  } else {
    if (max_iterations <= 0) max_iterations = 1000000;
    Eigen::MatrixXd p = q;
    for (int it = 1; it <= max_iterations; ++it) {
      Eigen::MatrixXd next = RiccatiMap(a, b, q, r, p);
      const double change = (next - p).norm();
      p = std::move(next);
      result.iterations = it;
      if (!p.allFinite()) break;
      if (change <= tolerance * std::max(1.0, p.norm())) {
        converged = true;
        break;
      }
    }
    result.p = p;
  }
  if (!converged) {
    Fail("DARE: no convergence after {} iterations (is (A, B) stabilisable and (A, Q) detectable?)",
         result.iterations);
  }
  result.residual = DareResidual(a, b, q, r, result.p);
  // A diverging solution can still look converged in floating point: require a finite P that
  // satisfies the equation and a stable closed loop A - B K.
  if (!result.p.allFinite() || !std::isfinite(result.residual) || result.residual > 1e-6) {
    Fail("DARE: no stabilising solution (residual {}; is (A, B) stabilisable?)", result.residual);
  }
  const Eigen::MatrixXd bp = b.transpose() * result.p;
  const Eigen::MatrixXd gain = (r + bp * b).ldlt().solve(bp * a);
  const double radius = SpectralRadius(a - b * gain);
  if (!(radius < 1.0)) {
    Fail("DARE: the closed loop is not stable (spectral radius {}); is (A, Q) detectable?", radius);
  }
  return result;
}

}  // namespace dart::balance
