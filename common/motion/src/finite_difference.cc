#include "dart/motion/finite_difference.h"

#include <cmath>

namespace dart::motion {

RowMatrix Differentiate(const RowMatrix& values, double fps) {
  const Eigen::Index t = values.rows();
  RowMatrix out = RowMatrix::Zero(t, values.cols());
  if (t < 2) return out;
  out.row(0) = (values.row(1) - values.row(0)) * fps;
  out.row(t - 1) = (values.row(t - 1) - values.row(t - 2)) * fps;
  for (Eigen::Index i = 1; i + 1 < t; ++i) {
    out.row(i) = (values.row(i + 1) - values.row(i - 1)) * (0.5 * fps);
  }
  return out;
}

namespace {
// World-frame rotation vector taking orientation a to b, divided by dt.
Eigen::Vector3d AngularVelocity(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                double dt) {
  Eigen::Quaterniond d = b * a.conjugate();
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const Eigen::Vector3d v = d.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / dt;  // small-angle limit of axis * angle
  const double angle = 2.0 * std::atan2(s, d.w());
  return v / s * angle / dt;
}
}  // namespace

RowMatrix AngularVelocities(const RowMatrix& quats, double fps) {
  const Eigen::Index t = quats.rows();
  const Eigen::Index k = quats.cols() / 4;
  RowMatrix out = RowMatrix::Zero(t, 3 * k);
  if (t < 2) return out;
  auto q = [&](Eigen::Index i, Eigen::Index j) {
    return QuatFromWxyz(quats.row(i).data() + 4 * j);
  };
  for (Eigen::Index i = 0; i < t; ++i) {
    const Eigen::Index lo = i == 0 ? 0 : i - 1;
    const Eigen::Index hi = i + 1 == t ? t - 1 : i + 1;
    const double dt = static_cast<double>(hi - lo) / fps;
    for (Eigen::Index j = 0; j < k; ++j) {
      out.block<1, 3>(i, 3 * j) = AngularVelocity(q(lo, j), q(hi, j), dt).transpose();
    }
  }
  return out;
}

Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double s) {
  // Eigen's slerp already takes the shorter arc; normalise against accumulated drift.
  return a.slerp(s, b).normalized();
}

}  // namespace dart::motion
