#include "dart/feasibility/contact_wrench.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dart::feasibility {
namespace {

// Unit edge directions of the pyramid about `normal`.
std::vector<Eigen::Vector3d> EdgeDirections(const Eigen::Vector3d& normal,
                                            const FrictionPyramid& pyramid) {
  const Eigen::Vector3d n = normal.normalized();
  // Any tangent basis; the fixed choice keeps results deterministic.
  Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::UnitX());
  if (t1.norm() < 1e-6) t1 = n.cross(Eigen::Vector3d::UnitY());
  t1.normalize();
  const Eigen::Vector3d t2 = n.cross(t1);
  std::vector<Eigen::Vector3d> dirs;
  for (int j = 0; j < pyramid.edges; ++j) {
    const double th = 2.0 * std::numbers::pi * j / pyramid.edges;
    dirs.push_back((n + pyramid.mu * (std::cos(th) * t1 + std::sin(th) * t2)).normalized());
  }
  return dirs;
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

}  // namespace

Eigen::MatrixXd PyramidWrenchBasis(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& normal, const Eigen::Vector3d& ref,
                                   const FrictionPyramid& pyramid) {
  const std::vector<Eigen::Vector3d> dirs = EdgeDirections(normal, pyramid);
  const int k = pyramid.edges;
  Eigen::MatrixXd a(6, k * static_cast<int>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d r = points[i] - ref;
    for (int j = 0; j < k; ++j) {
      const int col = k * static_cast<int>(i) + j;
      a.block<3, 1>(0, col) = dirs[static_cast<size_t>(j)];
      a.block<3, 1>(3, col) = r.cross(dirs[static_cast<size_t>(j)]);
    }
  }
  return a;
}

std::vector<Eigen::Vector3d> PyramidPointForces(int num_points, const Eigen::Vector3d& normal,
                                                const FrictionPyramid& pyramid,
                                                const Eigen::VectorXd& coefficients) {
  const std::vector<Eigen::Vector3d> dirs = EdgeDirections(normal, pyramid);
  std::vector<Eigen::Vector3d> forces(static_cast<size_t>(num_points), Eigen::Vector3d::Zero());
  for (int i = 0; i < num_points; ++i) {
    for (int j = 0; j < pyramid.edges; ++j) {
      forces[static_cast<size_t>(i)] +=
          coefficients(pyramid.edges * i + j) * dirs[static_cast<size_t>(j)];
    }
  }
  return forces;
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  // Andrew's monotone chain.
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double SignedDistanceToPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull) {
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return (p - hull[0]).norm();
  if (hull.size() == 2) return SegmentDistance(p, hull[0], hull[1]);
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (Cross(a, b, p) < 0) inside = false;
    nearest = std::min(nearest, SegmentDistance(p, a, b));
  }
  return inside ? -nearest : nearest;
}

std::optional<Eigen::Vector2d> ZeroMomentPoint(const Eigen::Vector3d& force,
                                               const Eigen::Vector3d& moment,
                                               const Eigen::Vector3d& ref, double floor_z,
                                               double min_vertical_force) {
  if (force.z() < min_vertical_force) return std::nullopt;
  // Moment about p = (px, py, floor_z): M + (ref - p) x F; its x and y components vanish.
  const double h = ref.z() - floor_z;
  return Eigen::Vector2d(ref.x() - (moment.y() + h * force.x()) / force.z(),
                         ref.y() + (moment.x() - h * force.y()) / force.z());
}

}  // namespace dart::feasibility
