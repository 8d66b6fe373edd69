// The contact-force solver on hand-made rigid-body cases: a 33 kg body whose base frame sits at
// its centre of mass, upright, with world-frame angular dofs, standing on sole-corner points.
#include "dart/control/contact_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "dart/core/error.h"

namespace dart::control {
namespace {

constexpr double kMass = 33.0;
constexpr double kG = 9.81;

Matrix6d Inertia() {
  Matrix6d m = Matrix6d::Zero();
  m.diagonal() << kMass, kMass, kMass, 2.0, 2.0, 1.0;
  return m;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// A point of a rigid body with origin `com`: its velocity is v + w x (p - com), so J = [I, -[r]x].
ContactPoint Point(const Eigen::Vector3d& p, const Eigen::Vector3d& com) {
  ContactPoint c;
  c.position = p;
  c.jacobian.resize(3, 6);
  c.jacobian.leftCols<3>().setIdentity();
  c.jacobian.rightCols<3>() = -Skew(p - com);
  return c;
}

// The 4 corners of a 0.18 x 0.07 m sole centred at (x, y) on the floor.
void AddSole(double x, double y, const Eigen::Vector3d& com, std::vector<ContactPoint>& points) {
  for (double sx : {-0.09, 0.09}) {
    for (double sy : {-0.035, 0.035}) points.push_back(Point({x + sx, y + sy, 0.0}, com));
  }
}

// Standing still: r is gravity at the CoM.
Vector6d Gravity() { return (Vector6d() << 0, 0, kMass * kG, 0, 0, 0).finished(); }

Eigen::Vector2d CentreOfPressure(const std::vector<ContactPoint>& points,
                                 const ContactSolution& s) {
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();
  double fz = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    cop += s.forces[i].z() * points[i].position.head<2>();
    fz += s.forces[i].z();
  }
  return cop / fz;
}

void ExpectInsideCones(const std::vector<ContactPoint>& points, const ContactSolution& s,
                       double mu) {
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& f = s.forces[i];
    EXPECT_GE(f.z(), -1e-9) << "point " << i;
    EXPECT_LE(f.head<2>().norm(), mu * f.z() + 1e-9) << "point " << i;
  }
  EXPECT_TRUE((s.lambda.array() >= 0).all());
}

TEST(ContactSolver, PyramidEdgesAreUnitAndInsideTheCone) {
  const auto edges = PyramidEdges(Eigen::Vector3d::UnitZ(), 0.5, 4);
  ASSERT_EQ(edges.size(), 4u);
  for (const auto& e : edges) {
    EXPECT_NEAR(e.norm(), 1.0, 1e-12);
    EXPECT_LE(e.head<2>().norm() / e.z(), 0.5 + 1e-12);
    EXPECT_GT(e.head<2>().norm() / e.z(), 0.3);
  }
}

TEST(ContactSolver, StaticDoubleStanceCarriesTheWeightEvenly) {
  const Eigen::Vector3d com(0, 0, 0.7);
  std::vector<ContactPoint> points;
  AddSole(0.0, 0.1, com, points);
  AddSole(0.0, -0.1, com, points);
  ContactSolverOptions opt;
  const ContactSolution s = SolveContactForces(Inertia(), Gravity(), points, opt);
  // The regulariser costs a little exactness: within 0.5 N of the 324 N weight.
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.ResidualForce(), 0.5);
  EXPECT_LT(s.ResidualMoment(), 0.05);
  EXPECT_NEAR(s.total_force.z(), kMass * kG, 0.5);
  EXPECT_LT(s.total_force.head<2>().norm(), 1e-3);
  double left = 0, right = 0;
  for (int i = 0; i < 4; ++i) left += s.forces[static_cast<size_t>(i)].z();
  for (int i = 4; i < 8; ++i) right += s.forces[static_cast<size_t>(i)].z();
  EXPECT_NEAR(left, right, 1e-3 * kMass * kG);
  EXPECT_LT(s.base_delta.norm(), 0.02);
  ExpectInsideCones(points, s, opt.mu);
}

TEST(ContactSolver, SingleSupportPutsTheCopUnderTheCom) {
  const Eigen::Vector3d com(0.03, 0.1, 0.7);  // above the left sole, 3 cm ahead of its centre
  std::vector<ContactPoint> points;
  AddSole(0.0, 0.1, com, points);
  const ContactSolution s = SolveContactForces(Inertia(), Gravity(), points, {});
  EXPECT_LT(s.ResidualForce(), 0.5);
  EXPECT_LT(s.ResidualMoment(), 0.05);
  const Eigen::Vector2d cop = CentreOfPressure(points, s);
  EXPECT_NEAR(cop.x(), 0.03, 1e-3);
  EXPECT_NEAR(cop.y(), 0.1, 1e-3);
  ExpectInsideCones(points, s, 0.7);
}

TEST(ContactSolver, ComBeyondTheSoleLeavesAReportedResidualAndCopOnTheEdge) {
  const Eigen::Vector3d com(0.25, 0.1, 0.7);  // 16 cm beyond the toe
  std::vector<ContactPoint> points;
  AddSole(0.0, 0.1, com, points);
  ContactSolverOptions opt;
  opt.weights << 1, 1, 100, 1, 1, 1;  // keep the weight up, let the moment go
  const ContactSolution s = SolveContactForces(Inertia(), Gravity(), points, opt);
  EXPECT_TRUE(s.converged);
  // Gravity about the toe (x = 0.09) is m g 0.16 = 51.8 N m: the sole can only cancel it with a
  // backward floor force, which the base then lacks. Either way something is left over.
  EXPECT_GT(s.ResidualForce() + s.ResidualMoment(), 30.0);
  EXPECT_NEAR(s.total_force.z(), kMass * kG, 0.1 * kMass * kG);
  const Eigen::Vector2d cop = CentreOfPressure(points, s);
  EXPECT_LE(cop.x(), 0.09 + 1e-9);  // at the toe edge, never beyond
  EXPECT_GT(cop.x(), 0.08);
  ExpectInsideCones(points, s, opt.mu);
  // The base acceleration change is what the residual implies.
  EXPECT_LT((Inertia() * s.base_delta - s.residual).norm(), 1e-3 * s.residual.norm() + 1e-6);
}

TEST(ContactSolver, HorizontalForceBeyondFrictionIsCappedAtTheCone) {
  const Eigen::Vector3d com(0, 0, 0.7);
  std::vector<ContactPoint> points;
  AddSole(0.0, 0.1, com, points);
  AddSole(0.0, -0.1, com, points);
  ContactSolverOptions opt;
  opt.mu = 0.5;
  opt.weights << 1, 1, 100, 0.001, 0.001, 0.001;
  Vector6d r = Gravity();
  r.x() = kMass * 9.0;  // wants 9 m/s^2 forward: beyond mu g
  const ContactSolution s = SolveContactForces(Inertia(), r, points, opt);
  ExpectInsideCones(points, s, opt.mu);
  EXPECT_LE(s.total_force.x(), 0.5 * s.total_force.z() + 1e-6);
  EXPECT_GT(s.total_force.x(), 0.5 * 0.7 * s.total_force.z());  // uses most of the cone
  EXPECT_GT(s.ResidualForce(), kMass * (9.0 - 0.5 * kG) * 0.9);
}

TEST(ContactSolver, NoContactsMeansFreeFall) {
  const ContactSolution s = SolveContactForces(Inertia(), Gravity(), {}, {});
  EXPECT_EQ(s.lambda.size(), 0);
  EXPECT_NEAR(s.base_delta.z(), -kG, 1e-5);  // rho finite: the dynamics are all but hard
  EXPECT_NEAR(s.ResidualForce(), kMass * kG, 1e-9);
}

TEST(ContactSolver, MinimumNormalForceIsHonoured) {
  const Eigen::Vector3d com(0, 0.1, 0.7);  // over the left sole: the right one carries nothing
  std::vector<ContactPoint> points;
  AddSole(0.0, 0.1, com, points);
  AddSole(0.0, -0.1, com, points);
  ContactSolverOptions opt;
  opt.min_normal = 5.0;
  const ContactSolution s = SolveContactForces(Inertia(), Gravity(), points, opt);
  for (const auto& f : s.forces) EXPECT_GE(f.z(), 5.0 - 1e-9);
}

TEST(ContactSolver, BadInputIsRejected) {
  ContactSolverOptions opt;
  opt.edges = 2;
  EXPECT_THROW(SolveContactForces(Inertia(), Gravity(), {}, opt), Error);
  ContactPoint bad;
  bad.jacobian.resize(2, 6);
  EXPECT_THROW(SolveContactForces(Inertia(), Gravity(), {bad}, {}), Error);
  EXPECT_THROW(SolveContactForces(Matrix6d::Zero(), Gravity(), {}, {}), Error);
}

}  // namespace
}  // namespace dart::control
