#include "dart/render/panel_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "dart/core/error.h"

namespace dart::render {

void WritePanelFigure(const nlohmann::json& report, const tasks::Task& task,
                      const std::filesystem::path& path) {
  constexpr int kW = 760, kH = 760, kMargin = 70, kTop = 60;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(170, 170, 170), green(60, 160, 40), red(40, 40, 210);
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  auto extend = [&](const nlohmann::json& p) {
    lo_x = std::min(lo_x, p[0].get<double>());
    hi_x = std::max(hi_x, p[0].get<double>());
    lo_y = std::min(lo_y, p[1].get<double>());
    hi_y = std::max(hi_y, p[1].get<double>());
  };
  const std::optional<Eigen::Vector2d>& origin = task.spec().seed.origin;
  const nlohmann::json start =
      origin ? nlohmann::json::array({origin->x(), origin->y()}) : nlohmann::json();
  if (origin) extend(start);
  for (const auto& row : report["rows"]) {
    extend(row["goal"]);
    if (row.contains("achieved_goal")) extend(row["achieved_goal"]);
  }
  // One scale for both axes (a top view keeps its shape), with a margin.
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 0.2}) * 1.15;
  const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
  const int size = std::min(kW - 2 * kMargin, kH - kTop - kMargin);
  auto px = [&](const nlohmann::json& p) {
    return cv::Point(kMargin + static_cast<int>((p[0].get<double>() - cx) / span * size + size / 2),
                     kTop + static_cast<int>(size / 2 - (p[1].get<double>() - cy) / span * size));
  };
  cv::rectangle(img, {kMargin, kTop}, {kMargin + size, kTop + size}, black, 1);
  const auto& axes = task.spec().axes;
  const auto& s = report["summary"];
  cv::putText(
      img,
      fmt::format("seeds panel {}: {} of {} tracked to the end, {} within {} m, {} elite",
                  task.name(), s["completed"].get<int>(), s["goals"].get<int>(),
                  s["reached"].get<int>(), s["tolerance"].get<double>(), s["elite"].get<int>()),
      {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img,
              fmt::format("{} ({}) {:.2f} .. {:.2f}", axes[0].name, axes[0].unit, cx - span / 2,
                          cx + span / 2),
              {kMargin, kTop + size + 25}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::putText(img,
              fmt::format("{} ({}) {:.2f} .. {:.2f} (up)", axes[1].name, axes[1].unit,
                          cy - span / 2, cy + span / 2),
              {kMargin, kTop + size + 45}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  if (origin) {  // where the goal distances are measured from (the box's start for push, kick)
    cv::drawMarker(img, px(start), black, cv::MARKER_CROSS, 16, 2, cv::LINE_AA);
  }
  cv::putText(
      img,
      fmt::format("ring: goal (green: to the end, filled: elite; red: fell); dot: reached{}",
                  origin ? "; +: origin" : ""),
      {kMargin, kTop + size + 65}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  for (const auto& row : report["rows"]) {
    const cv::Point g = px(row["goal"]);
    if (row.contains("error")) {
      cv::circle(img, g, 9, grey, 2, cv::LINE_AA);
      continue;
    }
    const bool done = row["completed"].get<bool>();
    const cv::Scalar colour = done ? green : red;
    if (row.contains("achieved_goal")) {
      const cv::Point r = px(row["achieved_goal"]);
      cv::line(img, g, r, colour, 1, cv::LINE_AA);
      cv::circle(img, r, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::circle(img, g, 9, colour, row["elite"].get<bool>() ? cv::FILLED : 2, cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), img)) Fail("cannot write the panel picture {}", path.string());
}

}  // namespace dart::render
