#include "dart/report/time_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "plot_util.h"

namespace dart::report {
namespace {

constexpr int kW = 420, kH = 300, kLeft = 70, kTop = 70, kGap = 90, kBottom = 60;

// A line through (x, y) points in a plot of [0, x_max] x [0, 100]; `steps`: a staircase.
void Plot(cv::Mat& img, const cv::Rect& plot, const std::vector<cv::Point2d>& xy, double x_max,
          const std::string& x_label, bool steps, double min_x_step) {
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0), 1);
  const double sx = plot.width / x_max, sy = plot.height / 100.0;
  AxisTicks(img, plot, 0, x_max, sx, /*horizontal=*/true, min_x_step);
  AxisTicks(img, plot, 0, 100, sy, /*horizontal=*/false);
  PutText(img, x_label, {plot.x + plot.width / 2 - 60, plot.y + plot.height + 45}, 0.5);
  PutText(img, "coverage (%)", {plot.x - 60, plot.y - 10}, 0.5);
  for (double pct : {20.0, 50.0, 80.0}) {  // the t20 / t50 / t80 levels
    const int y = plot.y + plot.height - static_cast<int>(std::lround(pct * sy));
    DashedLine(img, {plot.x, y}, {plot.x + plot.width, y}, cv::Scalar(200, 200, 200));
  }
  const cv::Scalar line(140, 60, 40);
  auto px = [&](cv::Point2d p) {
    return cv::Point(plot.x + static_cast<int>(std::lround(p.x * sx)),
                     plot.y + plot.height - static_cast<int>(std::lround(p.y * sy)));
  };
  for (size_t i = 1; i < xy.size(); ++i) {
    if (steps) {
      cv::line(img, px(xy[i - 1]), px({xy[i].x, xy[i - 1].y}), line, 2, cv::LINE_AA);
      cv::line(img, px({xy[i].x, xy[i - 1].y}), px(xy[i]), line, 2, cv::LINE_AA);
    } else {
      cv::line(img, px(xy[i - 1]), px(xy[i]), line, 2, cv::LINE_AA);
    }
  }
  for (const auto& p : xy) cv::circle(img, px(p), 3, line, cv::FILLED, cv::LINE_AA);
}

}  // namespace

cv::Mat DrawCoverageOverTime(const CoverageHistory& h) {
  cv::Mat img(kTop + kH + kBottom, kLeft + 2 * kW + kGap + 30, CV_8UC3, cv::Scalar(255, 255, 255));
  PutText(img,
          fmt::format("{}: target-region coverage over time ({} elites, final {:.2f} %)",
                      h.settings.task, h.elites, 100 * h.counts.Coverage()),
          {kLeft, 24}, 0.6);
  std::vector<cv::Point2d> by_time;
  for (const CoveragePoint& p : h.points) by_time.emplace_back(p.hours, 100 * p.coverage);
  const double hours = by_time.empty() ? 0 : by_time.back().x;
  // At least 0.1 h across, rounded up to a tick.
  const double span = std::max(0.1, hours);
  const double step = NiceStep(span);
  Plot(img, {kLeft, kTop, kW, kH}, by_time, std::ceil(span / step) * step, "wall-clock time (h)",
       "", /*steps=*/true);
  std::vector<cv::Point2d> by_iteration;
  const std::vector<IterationPoint> its = h.PerIteration();
  for (size_t i = 0; i < its.size(); ++i) {
    by_iteration.emplace_back(static_cast<double>(i), 100 * its[i].coverage);
  }
  const double n = std::max(1.0, static_cast<double>(its.size()) - 1);
  const double istep = std::max(1.0, NiceStep(n));  // whole iterations
  Plot(img, {kLeft + kW + kGap, kTop, kW, kH}, by_iteration, std::ceil(n / istep) * istep,
       "iteration (0: seeds)", /*steps=*/false, 1);
  return img;
}

}  // namespace dart::report
