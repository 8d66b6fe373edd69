#include "dart/render/eval_figure.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dart/core/error.h"

namespace dart::render {
namespace {

constexpr int kW = 760, kH = 800, kMargin = 60, kTop = 60;

std::vector<Eigen::Vector2d> Path(const motion::Clip& clip, bool box) {
  std::vector<Eigen::Vector2d> out;
  for (int t = 0; t < clip.frames(); ++t) {
    out.push_back(box ? Eigen::Vector2d(clip.ObjectPos(t).head<2>())
                      : Eigen::Vector2d(clip.RootPos(t).head<2>()));
  }
  return out;
}

}  // namespace

Eigen::Vector2i FigureFrame::Pixel(const Eigen::Vector2d& world) const {
  return {left + static_cast<int>(std::lround((world.x() - centre_x) / metres_per_px + size / 2.0)),
          top + static_cast<int>(std::lround(size / 2.0 - (world.y() - centre_y) / metres_per_px))};
}

std::optional<Eigen::Vector2d> GoalInWorld(const tasks::Task& task, const Eigen::VectorXd& goal,
                                           const motion::Clip& clip) {
  if (goal.size() < 2) return std::nullopt;
  switch (task.planar_goal()) {
    case tasks::PlanarGoal::kWorld:
      return Eigen::Vector2d(goal.head<2>());
    case tasks::PlanarGoal::kStartHeading: {
      if (!clip.has_object() || clip.frames() == 0) return std::nullopt;
      const Eigen::Vector2d start = clip.ObjectPos(0).head<2>();
      return Eigen::Vector2d(start + Eigen::Rotation2Dd(tasks::Yaw(clip.RootQuat(0))) *
                                         Eigen::Vector2d(goal.head<2>()));
    }
    case tasks::PlanarGoal::kNone:
      break;
  }
  return std::nullopt;
}

FigureFrame WriteEvalFigure(const EvalFigure& f, const tasks::Task& task,
                            const std::filesystem::path& path) {
  if (f.reference == nullptr || f.rollout == nullptr) Fail("eval figure: a clip is missing");
  if (f.reference->frames() == 0 || f.rollout->frames() == 0) {
    Fail("eval figure: the reference or the rollout has no frames");
  }
  const motion::Clip& ref = *f.reference;
  const motion::Clip& roll = *f.rollout;
  const bool box = ref.has_object() && roll.has_object();
  const std::vector<Eigen::Vector2d> ref_pelvis = Path(ref, false), roll_pelvis = Path(roll, false);
  const std::vector<Eigen::Vector2d> ref_box =
      box ? Path(ref, true) : std::vector<Eigen::Vector2d>{};
  const std::vector<Eigen::Vector2d> roll_box =
      box ? Path(roll, true) : std::vector<Eigen::Vector2d>{};
  const std::optional<Eigen::Vector2d> requested =
      f.requested_goal ? GoalInWorld(task, *f.requested_goal, ref) : std::nullopt;
  const std::optional<Eigen::Vector2d> reached =
      f.reached_goal.size() > 0 ? GoalInWorld(task, f.reached_goal, roll) : std::nullopt;

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
  auto extend = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto* path_points : {&ref_pelvis, &roll_pelvis, &ref_box, &roll_box}) {
    for (const Eigen::Vector2d& p : *path_points) extend(p);
  }
  if (requested) extend(*requested);
  if (reached) extend(*reached);
  FigureFrame frame;
  frame.left = kMargin;
  frame.top = kTop;
  frame.size = std::min(kW - 2 * kMargin, kH - kTop - 130);
  frame.centre_x = 0.5 * (lo.x() + hi.x());
  frame.centre_y = 0.5 * (lo.y() + hi.y());
  // One scale for both axes, with a margin (at least 1 m across).
  frame.metres_per_px = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1.0}) * 1.15 / frame.size;

  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), blue(200, 110, 30), orange(20, 130, 240),
      light_blue(235, 200, 160), light_orange(150, 200, 250), red(40, 40, 210);
  auto px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2i q = frame.Pixel(p);
    return cv::Point(q.x(), q.y());
  };
  auto polyline = [&](const std::vector<Eigen::Vector2d>& points, const cv::Scalar& colour,
                      int width) {
    std::vector<cv::Point> pts;
    for (const Eigen::Vector2d& p : points) pts.push_back(px(p));
    if (pts.size() >= 2) cv::polylines(img, pts, false, colour, width, cv::LINE_AA);
  };
  cv::rectangle(img, {frame.left, frame.top}, {frame.left + frame.size, frame.top + frame.size},
                black, 1);
  polyline(ref_pelvis, light_blue, 2);
  polyline(roll_pelvis, light_orange, 2);
  polyline(ref_box, blue, 3);
  polyline(roll_box, orange, 2);
  if (box) {
    const cv::Point s = px(ref_box.front());
    cv::rectangle(img, s - cv::Point(7, 7), s + cv::Point(7, 7), black, 2, cv::LINE_AA);
  }
  if (requested && reached) cv::line(img, px(*requested), px(*reached), orange, 1, cv::LINE_AA);
  if (requested) cv::circle(img, px(*requested), 11, black, 2, cv::LINE_AA);
  if (reached) cv::circle(img, px(*reached), 5, orange, cv::FILLED, cv::LINE_AA);
  if (f.fell) {
    cv::drawMarker(img, px(roll_pelvis.back()), red, cv::MARKER_TILTED_CROSS, 18, 3, cv::LINE_AA);
  }

  auto text = [&](const std::string& s, int y, double scale = 0.45) {
    cv::putText(img, s, {kMargin, y}, cv::FONT_HERSHEY_SIMPLEX, scale, black, 1, cv::LINE_AA);
  };
  text(f.title, 35, 0.55);
  const int below = frame.top + frame.size;
  text(fmt::format("x (m) {:.2f} .. {:.2f}, y (m) {:.2f} .. {:.2f} (up); {:.2f} m per 100 px",
                   frame.centre_x - 0.5 * frame.size * frame.metres_per_px,
                   frame.centre_x + 0.5 * frame.size * frame.metres_per_px,
                   frame.centre_y - 0.5 * frame.size * frame.metres_per_px,
                   frame.centre_y + 0.5 * frame.size * frame.metres_per_px,
                   100 * frame.metres_per_px),
       below + 25);
  text("box path: reference (blue), physics (orange); pelvis: thin; square: the box's start",
       below + 45);
  std::string goals = "ring: requested goal; dot: goal reached in physics";
  if (requested && reached)
    goals += fmt::format(" ({:.3f} m apart)", (*requested - *reached).norm());
  if (!requested && f.requested_goal) goals += " (not a planar goal: not drawn)";
  if (f.fell) goals += "; red cross: where it fell";
  text(goals, below + 65);
  auto goal_text = [](const Eigen::VectorXd& g) {
    std::string s = "(";
    for (int i = 0; i < g.size(); ++i) s += fmt::format("{}{:.3f}", i ? ", " : "", g[i]);
    return s + ")";
  };
  text(fmt::format("goal in the task's axes: requested {}, reached {}",
                   f.requested_goal ? goal_text(*f.requested_goal) : std::string("-"),
                   f.reached_goal.size() > 0 ? goal_text(f.reached_goal) : std::string("-")),
       below + 85);
  if (!cv::imwrite(path.string(), img)) Fail("cannot write the eval picture {}", path.string());
  return frame;
}

}  // namespace dart::render
