// dart eval --picture: the top view of a rollout against its reference (dart/render/eval_figure.h).
#include "dart/render/eval_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"

namespace dart::render {
namespace {

// A clip whose pelvis and box move on straight lines (yaw: the pelvis heading).
motion::Clip Line(const Eigen::Vector2d& box_from, const Eigen::Vector2d& box_to, double yaw = 0) {
  const int n = 50;
  motion::Clip c;
  c.root_pos.resize(n, 3);
  c.root_quat.resize(n, 4);
  c.joint_pos = motion::RowMatrix::Zero(n, 29);
  c.object_pos.resize(n, 3);
  c.object_quat.resize(n, 4);
  for (int t = 0; t < n; ++t) {
    const double s = t / (n - 1.0);
    const Eigen::Vector2d b = box_from + s * (box_to - box_from);
    c.object_pos.row(t) << b.x(), b.y(), 0.15;
    c.object_quat.row(t) << 1, 0, 0, 0;
    c.root_pos.row(t) << b.x() - 0.4, b.y(), 0.75;
    c.root_quat.row(t) << std::cos(yaw / 2), 0, 0, std::sin(yaw / 2);
  }
  return c;
}

cv::Vec3b At(const cv::Mat& img, const Eigen::Vector2i& p) {
  return img.at<cv::Vec3b>(p.y(), p.x());
}

TEST(EvalFigure, DrawsBothBoxPathsTheRequestedAndTheReachedGoal) {
  const auto push = tasks::LoadTask("push");
  const motion::Clip ref = Line({0.5, 0.0}, {1.5, 0.0});
  const motion::Clip roll = Line({0.5, 0.0}, {1.2, 0.4});
  EvalFigure f;
  f.reference = &ref;
  f.rollout = &roll;
  f.requested_goal = Eigen::Vector2d(1.5, 0.0);
  f.reached_goal = Eigen::Vector2d(1.2, 0.4);
  f.fell = true;
  f.title = "test";
  const auto path = test_support::MakeTempDir("eval_figure") / "f.png";
  const FigureFrame frame = WriteEvalFigure(f, *push, path);
  const cv::Mat img = cv::imread(path.string());
  ASSERT_FALSE(img.empty());
  // The reference's box path (blue: B > R), the rollout's (orange: R > B), the goal ring (black,
  // radius 11 px) and the reached dot (orange).
  const cv::Vec3b ref_mid = At(img, frame.Pixel({1.0, 0.0}));
  EXPECT_GT(ref_mid[0], ref_mid[2] + 60) << ref_mid;
  const cv::Vec3b roll_mid = At(img, frame.Pixel({0.85, 0.2}));
  EXPECT_GT(roll_mid[2], roll_mid[0] + 60) << roll_mid;
  const Eigen::Vector2i ring = frame.Pixel({1.5, 0.0}) + Eigen::Vector2i(11, 0);
  EXPECT_LT(At(img, ring)[0] + At(img, ring)[1] + At(img, ring)[2], 150) << At(img, ring);
  const cv::Vec3b dot = At(img, frame.Pixel({1.2, 0.4}));
  EXPECT_GT(dot[2], dot[0] + 60) << dot;
  // Away from everything: white.
  EXPECT_EQ(At(img, frame.Pixel({1.0, -0.6})), cv::Vec3b(255, 255, 255));
  // The fall: a red cross where the rollout's pelvis ends.
  const cv::Vec3b fall = At(img, frame.Pixel({0.8, 0.4}));
  EXPECT_GT(fall[2], fall[1] + 100) << fall;
}

TEST(EvalFigure, PickAndPlaceGoalsTurnWithTheStartHeadingAndHandoffsAreNotPlanar) {
  const auto pick = tasks::LoadTask("pick_place");
  const motion::Clip facing_left = Line({0.3, 0.2}, {0.3, 1.2}, std::numbers::pi / 2);
  const std::optional<Eigen::Vector2d> w =
      GoalInWorld(*pick, Eigen::Vector2d(1.0, 0.0), facing_left);
  ASSERT_TRUE(w.has_value());
  EXPECT_TRUE(w->isApprox(Eigen::Vector2d(0.3, 1.2), 1e-9)) << w->transpose();
  const auto push = tasks::LoadTask("push");
  EXPECT_TRUE(
      GoalInWorld(*push, Eigen::Vector2d(2, 1), facing_left)->isApprox(Eigen::Vector2d(2, 1)));
  const auto handoff = tasks::LoadTask("handoff");
  EXPECT_FALSE(GoalInWorld(*handoff, Eigen::Vector2d(1.0, 0.4), facing_left).has_value());
  EvalFigure f;
  const auto dir = test_support::MakeTempDir("eval_figure_errors");
  test_support::ExpectError([&] { WriteEvalFigure(f, *pick, dir / "x.png"); }, {"missing"});
}

}  // namespace
}  // namespace dart::render
