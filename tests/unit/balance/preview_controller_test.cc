#include "dart/balance/preview_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "dart/balance/support_polygon.h"
#include "dart/balance/zmp.h"
#include "dart/core/error.h"

namespace dart::balance {
namespace {

// A ZMP reference of `seconds` at params.dt, all rows = (x, y).
Trajectory2 Constant(const PreviewParams& params, double seconds, double x, double y) {
  const auto n = static_cast<Eigen::Index>(std::lround(seconds / params.dt));
  Trajectory2 ref(n, 2);
  ref.col(0).setConstant(x);
  ref.col(1).setConstant(y);
  return ref;
}

// 1 s standing at y = 0, 8 steps alternating y = +-0.1 m (0.5 s each, x advancing 0.1 m per
// step), then 2 s standing between the feet.
Trajectory2 Footsteps(const PreviewParams& params) {
  const auto per_step = static_cast<Eigen::Index>(std::lround(0.5 / params.dt));
  const auto stand = static_cast<Eigen::Index>(std::lround(1.0 / params.dt));
  const Eigen::Index total = stand + 8 * per_step + 2 * stand;
  Trajectory2 ref = Trajectory2::Zero(total, 2);
  for (int s = 0; s < 8; ++s) {
    ref.block(stand + s * per_step, 0, per_step, 1).setConstant(0.1 * s);
    ref.block(stand + s * per_step, 1, per_step, 1).setConstant(s % 2 == 0 ? 0.1 : -0.1);
  }
  ref.block(stand + 8 * per_step, 0, 2 * stand, 1).setConstant(0.7);
  return ref;
}

TEST(PreviewController, GainsHaveExpectedShape) {
  const PreviewController controller;
  EXPECT_EQ(controller.preview_steps(), 80);  // 1.6 s at 50 Hz
  const PreviewGains& g = controller.gains();
  EXPECT_LT(g.spectral_radius, 1.0);
  EXPECT_GT(g.gi, 0);
  // Gp(1) = -Gi, and the preview gains decay to (nearly) nothing over the window.
  EXPECT_DOUBLE_EQ(g.gp(0), -g.gi);
  EXPECT_LT(std::abs(g.gp(g.gp.size() - 1)), 1e-2 * std::abs(g.gp(0)));
}

TEST(PreviewController, StepResponseConvergesAndAnticipates) {
  const PreviewController controller;
  const PreviewParams& params = controller.params();
  Trajectory2 ref = Constant(params, 6.0, 0.0, 0.0);
  const Eigen::Index step = static_cast<Eigen::Index>(std::lround(2.0 / params.dt));
  ref.block(step, 0, ref.rows() - step, 2).setConstant(0.1);
  const ComTrajectory out = controller.Filter(ref);
  ASSERT_EQ(out.pos.rows(), ref.rows());

  const Eigen::Index settled = step + static_cast<Eigen::Index>(std::lround(2.0 / params.dt));
  double max_error = 0;
  for (Eigen::Index k = settled; k < ref.rows(); ++k) {
    max_error = std::max(max_error, (out.zmp.row(k) - ref.row(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_error, 1e-3);
  EXPECT_NEAR(out.pos(ref.rows() - 1, 0), 0.1, 1e-3);
  EXPECT_NEAR(out.pos(ref.rows() - 1, 1), 0.1, 1e-3);
  // Preview: the CoM is already moving towards the step before it (0.3 s and at the step).
  const Eigen::Index before = step - static_cast<Eigen::Index>(std::lround(0.3 / params.dt));
  EXPECT_GT(out.pos(before, 0), 1e-3);
  EXPECT_GT(out.pos(step, 0), 0.02);
  EXPECT_GT(out.vel(step, 0), 0.0);
  // Far before the step (> 1.6 s preview) nothing happens.
  EXPECT_NEAR(out.pos(5, 0), 0.0, 1e-12);
  std::cout << "step: max |ZMP error| 2 s after the step " << max_error * 1e3
            << " mm; CoM 0.3 s before the step " << out.pos(before, 0) * 1e3 << " mm, at the step "
            << out.pos(step, 0) * 1e3 << " mm\n";
}

TEST(PreviewController, FootstepsTrackWithin2cmAndCoMSwingsLess) {
  const PreviewController controller;
  const Trajectory2 ref = Footsteps(controller.params());
  const ComTrajectory out = controller.Filter(ref);
  const double max_error = (out.zmp - ref).cwiseAbs().maxCoeff();
  EXPECT_LT(max_error, 0.02);
  const double zmp_swing = out.zmp.col(1).maxCoeff() - out.zmp.col(1).minCoeff();
  const double com_swing = out.pos.col(1).maxCoeff() - out.pos.col(1).minCoeff();
  EXPECT_LT(com_swing, zmp_swing);
  EXPECT_GT(com_swing, 0.01);  // it does swing
  // The walk ends standing: CoM at the last reference, at rest.
  const Eigen::Index last = ref.rows() - 1;
  EXPECT_NEAR(out.pos(last, 0), 0.7, 2e-3);
  EXPECT_NEAR(out.pos(last, 1), 0.0, 2e-3);
  EXPECT_NEAR(out.vel(last, 0), 0.0, 1e-2);
  const double rms = std::sqrt((out.zmp - ref).squaredNorm() / static_cast<double>(2 * ref.rows()));
  std::cout << "footsteps: max |ZMP - ref| " << max_error * 1e3 << " mm, rms " << rms * 1e3
            << " mm; y swing CoM " << com_swing << " m, ZMP " << zmp_swing << " m\n";
}

TEST(PreviewController, EndOfTrajectoryHoldsLastReference) {
  // A reference that ends right at a step: the last rows are extended by holding, so the CoM
  // starts towards the last value (the preview sees it held), with no out-of-range access.
  const PreviewController controller;
  Trajectory2 ref = Constant(controller.params(), 1.0, 0.0, 0.0);
  ref.bottomRows(5).setConstant(0.05);
  const ComTrajectory out = controller.Filter(ref);
  EXPECT_EQ(out.zmp.rows(), ref.rows());
  EXPECT_TRUE(out.pos.allFinite());
  EXPECT_GT(out.pos(ref.rows() - 1, 0), 0.0);
  // A single-row reference works too.
  const ComTrajectory one = controller.Filter(Constant(controller.params(), 0.02, 0.3, -0.2));
  EXPECT_EQ(one.pos.rows(), 1);
  EXPECT_DOUBLE_EQ(one.pos(0, 0), 0.3);
}

TEST(PreviewController, InitialStateIsRespected) {
  const PreviewController controller;
  const Trajectory2 ref = Constant(controller.params(), 4.0, 0.0, 0.0);
  AxisStates initial = AxisStates::Zero();
  initial(0, 0) = 0.05;  // x off the reference, y moving
  initial(1, 1) = 0.1;
  const ComTrajectory out = controller.Filter(ref, initial);
  EXPECT_DOUBLE_EQ(out.pos(0, 0), 0.05);
  EXPECT_DOUBLE_EQ(out.vel(0, 1), 0.1);
  const Eigen::Index last = ref.rows() - 1;
  EXPECT_NEAR(out.pos(last, 0), 0.0, 1e-3);
  EXPECT_NEAR(out.pos(last, 1), 0.0, 1e-3);
}

TEST(PreviewController, FiniteDifferenceZmpMatchesOutput) {
  const PreviewController controller;
  const PreviewParams& p = controller.params();
  const Trajectory2 ref = Footsteps(p);
  const ComTrajectory out = controller.Filter(ref);
  const Trajectory2 fd = ZmpOfComPath(out.pos, p.dt, p.com_height, p.gravity);
  // With jerk held over each interval the path is piecewise cubic, so the central difference
  // of x is exactly xddot[k] + (u[k] - u[k-1]) dt / 6: check that identity, and bound the raw gap.
  const double h = p.com_height / p.gravity;
  double corrected = 0, raw = 0, jerk_change = 0;
  for (Eigen::Index k = 1; k + 1 < ref.rows(); ++k) {
    const Eigen::RowVector2d correction = -h * (out.jerk.row(k) - out.jerk.row(k - 1)) * p.dt / 6;
    corrected =
        std::max(corrected, (fd.row(k) - out.zmp.row(k) - correction).cwiseAbs().maxCoeff());
    raw = std::max(raw, (fd.row(k) - out.zmp.row(k)).cwiseAbs().maxCoeff());
    jerk_change =
        std::max(jerk_change, (out.jerk.row(k) - out.jerk.row(k - 1)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(corrected, 1e-9);
  EXPECT_LE(raw, h * jerk_change * p.dt / 6 + 1e-9);
  // A path with constant jerk (a cubic) has no gap at all, ends included.
  Trajectory2 cubic(50, 2);
  for (Eigen::Index k = 0; k < 50; ++k) {
    const double t = static_cast<double>(k) * p.dt;
    cubic(k, 0) = 0.1 + 0.2 * t + 0.3 * t * t + 0.4 * t * t * t;
    cubic(k, 1) = -0.5 * t * t * t;
  }
  const Trajectory2 cubic_fd = ZmpOfComPath(cubic, p.dt, p.com_height, p.gravity);
  for (Eigen::Index k = 0; k < 50; ++k) {
    const double t = static_cast<double>(k) * p.dt;
    EXPECT_NEAR(cubic_fd(k, 0), cubic(k, 0) - h * (0.6 + 2.4 * t), 1e-9);
    EXPECT_NEAR(cubic_fd(k, 1), cubic(k, 1) - h * (-3.0 * t), 1e-9);
  }
  std::cout << "FD ZMP vs output: corrected identity " << corrected << " m, raw gap " << raw
            << " m (max jerk change " << jerk_change << " m/s^3)\n";
}

TEST(PreviewController, TimeVaryingHeight) {
  const PreviewController controller;
  const PreviewParams& p = controller.params();
  const Trajectory2 ref = Footsteps(p);
  AxisStates initial = AxisStates::Zero();
  // Constant heights give exactly the constant-height result.
  const Eigen::VectorXd same = Eigen::VectorXd::Constant(ref.rows(), p.com_height);
  const ComTrajectory a = controller.Filter(ref, initial, same);
  const ComTrajectory b = controller.Filter(ref, initial);
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.zmp, b.zmp);
  // A squat from 0.68 m to 0.55 m and back, over the walk: still within 2 cm, and the ZMP output
  // is the cart-table ZMP at the current height.
  Eigen::VectorXd heights(ref.rows());
  for (Eigen::Index k = 0; k < ref.rows(); ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(ref.rows() - 1);
    heights(k) = 0.68 - 0.13 * std::sin(std::numbers::pi * s);
  }
  const ComTrajectory c = controller.Filter(ref, initial, heights);
  const double max_error = (c.zmp - ref).cwiseAbs().maxCoeff();
  EXPECT_LT(max_error, 0.02);
  for (Eigen::Index k = 0; k < ref.rows(); k += 37) {
    EXPECT_NEAR(c.zmp(k, 1), c.pos(k, 1) - heights(k) / p.gravity * c.acc(k, 1), 1e-12);
  }
  std::cout << "squat walk: max |ZMP - ref| " << max_error * 1e3 << " mm\n";
  EXPECT_THROW(controller.Filter(ref, initial, Eigen::VectorXd::Constant(3, 0.6)), Error);
  heights(7) = -1;
  EXPECT_THROW(controller.Filter(ref, initial, heights), Error);
}

// The intended use: a reference ZMP (here a straight line between the feet, infeasible in single
// support) projected into the stance foot shrunk by 2 cm, then filtered: the ZMP of the output
// stays inside the stance foot at every sample.
TEST(PreviewController, ProjectedReferenceStaysInSupport) {
  const PreviewController controller;
  const PreviewParams& p = controller.params();
  const auto per_step = static_cast<Eigen::Index>(std::lround(0.5 / p.dt));
  const int steps = 8;
  std::vector<Polygon> feet;
  for (int s = 0; s < steps; ++s) {
    const double cx = 0.1 * s, cy = s % 2 == 0 ? 0.1 : -0.1;
    feet.push_back(ConvexHull({{cx - 0.1, cy - 0.05},
                               {cx + 0.1, cy - 0.05},
                               {cx + 0.1, cy + 0.05},
                               {cx - 0.1, cy + 0.05}}));
  }
  const Eigen::Index total = steps * per_step;
  Trajectory2 ref(total, 2);
  std::vector<const Polygon*> support(static_cast<size_t>(total));
  for (Eigen::Index k = 0; k < total; ++k) {
    const Polygon& foot = feet[static_cast<size_t>(k / per_step)];
    const double t = static_cast<double>(k) * p.dt;
    const Point2 raw(0.2 * t, 0.0);  // walking at 0.2 m/s, ZMP between the feet
    ref.row(k) = Project(foot, raw, 0.02).transpose();
    support[static_cast<size_t>(k)] = &foot;
  }
  AxisStates initial = AxisStates::Zero();
  initial(0, 0) = ref(0, 0);
  initial(0, 1) = 0.0;  // the CoM starts between the feet
  const ComTrajectory out = controller.Filter(ref, initial);
  double worst = -1;
  // The first 0.5 s is the start-up from the midline: count from the second step on.
  for (Eigen::Index k = per_step; k < total; ++k) {
    worst = std::max(worst, SignedDistance(*support[static_cast<size_t>(k)], out.zmp.row(k)));
  }
  EXPECT_LT(worst, 0.0);
  std::cout << "projected reference: worst signed distance of the ZMP to the stance foot "
            << worst * 1e3 << " mm\n";
}

TEST(PreviewController, Deterministic) {
  const PreviewController a;
  const PreviewController b;
  const Trajectory2 ref = Footsteps(a.params());
  const ComTrajectory x = a.Filter(ref);
  const ComTrajectory y = b.Filter(ref);
  EXPECT_EQ(x.pos, y.pos);
  EXPECT_EQ(x.zmp, y.zmp);
  EXPECT_EQ(x.jerk, y.jerk);
  EXPECT_EQ(a.gains().gp, b.gains().gp);
}

TEST(PreviewController, BadInputFails) {
  PreviewParams params;
  params.dt = 0;
  EXPECT_THROW(PreviewController{params}, Error);
  params = {};
  params.com_height = -1;
  EXPECT_THROW(PreviewController{params}, Error);
  params = {};
  params.r = 0;
  EXPECT_THROW(PreviewController{params}, Error);
  params = {};
  params.preview_time = 0.001;
  EXPECT_THROW(PreviewController{params}, Error);
  const PreviewController controller;
  EXPECT_THROW(controller.Filter(Trajectory2(0, 2)), Error);
  Trajectory2 ref = Trajectory2::Zero(10, 2);
  ref(4, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    controller.Filter(ref);
    FAIL() << "expected dart::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("row 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dart::balance
