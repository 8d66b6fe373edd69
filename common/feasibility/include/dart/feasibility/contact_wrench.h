// Contact geometry for the feasibility score: unilateral point contacts with linearised friction
// cones (pyramids) mapped to wrenches, the support polygon of the stance corners, and the zero
// moment point of a required wrench.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace dart::feasibility {

// A friction cone linearised by `edges` unit vectors on its surface (inscribed pyramid).
struct FrictionPyramid {
  double mu = 0.8;
  int edges = 8;
};

// 6 x (edges * points) map from non-negative edge coefficients (N) to the world wrench
// [force; moment about `ref`]. Column edges * i + j is edge j at point i.
Eigen::MatrixXd PyramidWrenchBasis(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& normal, const Eigen::Vector3d& ref,
                                   const FrictionPyramid& pyramid);

// The force at each point from the coefficients of PyramidWrenchBasis.
std::vector<Eigen::Vector3d> PyramidPointForces(int num_points, const Eigen::Vector3d& normal,
                                                const FrictionPyramid& pyramid,
                                                const Eigen::VectorXd& coefficients);

// Convex hull (counter-clockwise, no repeated or collinear points) of points in the plane.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

// Signed distance from p to a convex polygon from ConvexHull: > 0 outside, <= 0 inside (minus
// the distance to the nearest edge). A hull of one or two points is a point or a segment
// (distance >= 0). Empty hull: +infinity.
double SignedDistanceToPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull);

// The point on the floor z = floor_z where the horizontal moment of the wrench (force, moment
// about ref) vanishes; nullopt when the vertical force is below min_vertical_force (N).
std::optional<Eigen::Vector2d> ZeroMomentPoint(const Eigen::Vector3d& force,
                                               const Eigen::Vector3d& moment,
                                               const Eigen::Vector3d& ref, double floor_z = 0.0,
                                               double min_vertical_force = 1.0);

}  // namespace dart::feasibility
