// Hand-made contact cases for the wrench split: what the feet can and cannot supply.
#include "dart/feasibility/contact_wrench.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "dart/feasibility/nnls.h"

namespace dart::feasibility {
namespace {

constexpr double kWeight = 327.0;  // N, the G1's m g

// The four sole corners of a 0.18 x 0.07 m foot centred at (x, y) on the floor.
std::vector<Eigen::Vector3d> Foot(double x, double y) {
  std::vector<Eigen::Vector3d> c;
  for (double dx : {-0.09, 0.09}) {
    for (double dy : {-0.035, 0.035}) c.emplace_back(x + dx, y + dy, 0.0);
  }
  return c;
}

struct Split {
  NnlsResult result;
  std::vector<Eigen::Vector3d> forces;
};

Split Distribute(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& ref,
                 const Eigen::VectorXd& wrench, const FrictionPyramid& pyramid) {
  const Eigen::MatrixXd a = PyramidWrenchBasis(points, Eigen::Vector3d::UnitZ(), ref, pyramid);
  Split s{SolveNnls(a, wrench, 1e-6), {}};
  s.forces = PyramidPointForces(static_cast<int>(points.size()), Eigen::Vector3d::UnitZ(), pyramid,
                                s.result.x);
  return s;
}

Eigen::VectorXd Wrench(const Eigen::Vector3d& f, const Eigen::Vector3d& m) {
  Eigen::VectorXd w(6);
  w << f, m;
  return w;
}

TEST(ContactWrench, StaticDoubleStanceSharesTheLoadEqually) {
  std::vector<Eigen::Vector3d> points = Foot(0, 0.1);
  for (const auto& p : Foot(0, -0.1)) points.push_back(p);
  const Split s = Distribute(points, {0, 0, 0.7}, Wrench({0, 0, kWeight}, {0, 0, 0}), {});
  EXPECT_LT(s.result.residual.norm(), 1e-3);
  double left = 0, right = 0;
  for (int i = 0; i < 4; ++i) left += s.forces[static_cast<size_t>(i)].z();
  for (int i = 4; i < 8; ++i) right += s.forces[static_cast<size_t>(i)].z();
  EXPECT_NEAR(left, kWeight / 2, 0.01 * kWeight);
  EXPECT_NEAR(right, kWeight / 2, 0.01 * kWeight);
  for (const auto& f : s.forces) EXPECT_GE(f.z(), -1e-9);
}

TEST(ContactWrench, SingleSupportWithComOverTheFootIsFeasible) {
  const Split s =
      Distribute(Foot(0.2, 0.1), {0.25, 0.11, 0.7}, Wrench({0, 0, kWeight}, {0, 0, 0}), {});
  EXPECT_LT(s.result.residual.norm(), 1e-3);
}

TEST(ContactWrench, ComOutsideTheFootLeavesAMoment) {
  // CoM 11.5 cm beyond the foot's outer edge (y 0.065..0.135).
  const Eigen::Vector3d ref(0, 0.25, 0.7);
  const Eigen::VectorXd w = Wrench({0, 0, kWeight}, {0, 0, 0});
  const Split s = Distribute(Foot(0, 0.1), ref, w, {});
  EXPECT_GT(s.result.residual.tail<3>().norm(), 5.0);
  const auto zmp = ZeroMomentPoint(w.head<3>(), w.tail<3>(), ref);
  ASSERT_TRUE(zmp.has_value());
  std::vector<Eigen::Vector2d> planar;
  for (const auto& p : Foot(0, 0.1)) planar.emplace_back(p.x(), p.y());
  EXPECT_NEAR(SignedDistanceToPolygon(*zmp, ConvexHull(planar)), 0.115, 1e-9);
}

TEST(ContactWrench, FrictionLimitsTheHorizontalForce) {
  // 200 N forward on 327 N down, through the foot centre on the floor: needs mu >= 0.61.
  const Eigen::VectorXd w = Wrench({200, 0, kWeight}, {0, 0, 0});
  const Split slippery = Distribute(Foot(0, 0), {0, 0, 0}, w, {0.2, 8});
  EXPECT_GT(slippery.result.residual.head<3>().norm(), 50.0);
  const Split grippy = Distribute(Foot(0, 0), {0, 0, 0}, w, {0.8, 8});
  EXPECT_LT(grippy.result.residual.norm(), 1e-3);
  for (const auto& f : grippy.forces) EXPECT_LE(std::hypot(f.x(), f.y()), 0.8 * f.z() + 1e-9);
}

TEST(ContactWrench, PullingUpIsNotSupplied) {
  const Split s = Distribute(Foot(0, 0), {0, 0, 0.7}, Wrench({0, 0, -50}, {0, 0, 0}), {});
  EXPECT_NEAR(s.result.residual.norm(), 50.0, 1e-3);
  EXPECT_EQ(s.result.x.norm(), 0.0);
}

TEST(ContactWrench, ConvexHullAndSignedDistance) {
  const std::vector<Eigen::Vector2d> hull =
      ConvexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {1, 0}, {0.5, 0}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(SignedDistanceToPolygon({0.5, 0.4}, hull), -0.4, 1e-12);
  EXPECT_NEAR(SignedDistanceToPolygon({2, 0.5}, hull), 1.0, 1e-12);
  EXPECT_NEAR(SignedDistanceToPolygon({2, 2}, hull), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(SignedDistanceToPolygon({0.5, 1}, ConvexHull({{0, 0}, {1, 0}})), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(SignedDistanceToPolygon({0, 0}, {})));
}

TEST(ContactWrench, ZeroMomentPointOfAForceLine) {
  // A force through p: the ZMP is where its line of action meets the floor.
  const Eigen::Vector3d f(10, -5, 100), p(0.3, 0.2, 0.5), ref(-0.1, 0.4, 0.8);
  const auto zmp = ZeroMomentPoint(f, (p - ref).cross(f), ref);
  ASSERT_TRUE(zmp.has_value());
  const Eigen::Vector3d hit = p - (p.z() / f.z()) * f;
  EXPECT_NEAR(zmp->x(), hit.x(), 1e-12);
  EXPECT_NEAR(zmp->y(), hit.y(), 1e-12);
  EXPECT_FALSE(ZeroMomentPoint({0, 0, 0.5}, {0, 0, 0}, ref).has_value());
}

}  // namespace
}  // namespace dart::feasibility
