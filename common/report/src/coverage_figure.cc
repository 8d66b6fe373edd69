#include "dart/report/coverage_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dart/core/error.h"
#include "plot_util.h"

namespace dart::report {
namespace {

constexpr int kPlotMax = 460;  // the longer side of a panel's grid, pixels
constexpr int kLeft = 75, kTop = 88, kBottom = 95, kGap = 55, kBarArea = 120, kMinWidth = 640;

}  // namespace

cv::Point PanelLayout::Pixel(const Eigen::VectorXd& goal) const {
  const double x = plot.x + (goal[horizontal_axis] - lo_h) * px_per_unit;
  const double y = plot.y + plot.height - (goal[vertical_axis] - lo_v) * px_per_unit;
  return {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
}

cv::Vec3b CoverageFigure::Colour(int64_t rank, int64_t elites) {
  const double t =
      elites > 1 ? static_cast<double>(rank - 1) / static_cast<double>(elites - 1) : 0.0;
  return Viridis(t);
}

CoverageFigure::CoverageFigure(const CoverageHistory& history, std::string title) {
  const archive::TaskSettings& s = history.settings;
  if (s.axes.size() != 2) {
    Fail("coverage figure: task {} has {} goal axes; the figure draws two", s.task, s.axes.size());
  }
  const tasks::BinGrid grid = s.Grid();
  int h = 0, v = 1;
  if (s.axes[0].name == "height" && s.axes[1].name != "height") std::swap(h, v);
  const tasks::GoalAxis& ah = s.axes[static_cast<size_t>(h)];
  const tasks::GoalAxis& av = s.axes[static_cast<size_t>(v)];
  const double range_h = ah.max - ah.min, range_v = av.max - av.min;
  const double scale = std::min(kPlotMax / range_h, kPlotMax / range_v);
  const int pw = static_cast<int>(std::lround(range_h * scale));
  const int ph = static_cast<int>(std::lround(range_v * scale));
  const std::vector<int> gens =
      history.generations.empty() ? std::vector<int>{0} : history.generations;
  const int n = static_cast<int>(gens.size());
  const int panels_right = kLeft + n * pw + (n - 1) * kGap;
  const int width = std::max(kMinWidth, panels_right + kBarArea);
  const int height = kTop + ph + kBottom;
  image_ = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));

  const cv::Scalar ink(0, 0, 0), grid_fill(242, 242, 242), target_ink(50, 50, 50);
  if (title.empty()) {
    title = fmt::format("{}: coverage by discovery order", s.task);
  }
  PutText(image_, title, {kLeft, 28}, 0.6);
  // The legend, under the panels: a star for the seeds, a dash for the target region.
  const int legend_y = height - 18;
  Star(image_, {kLeft + 8, legend_y - 5}, 8, SeedColour());
  PutText(image_, "seed", {kLeft + 22, legend_y}, 0.45);
  DashedLine(image_, {kLeft + 80, legend_y - 5}, {kLeft + 115, legend_y - 5}, target_ink);
  PutText(image_, "target region", {kLeft + 122, legend_y}, 0.45);

  for (int k = 0; k < n; ++k) {
    PanelLayout L;
    L.plot = cv::Rect(kLeft + k * (pw + kGap), kTop, pw, ph);
    L.horizontal_axis = h;
    L.vertical_axis = v;
    L.lo_h = ah.min;
    L.lo_v = av.min;
    L.px_per_unit = scale;
    cv::rectangle(image_, L.plot, grid_fill, cv::FILLED);

    // Covered bins, coloured by the rank of the elite that covered them first.
    for (int64_t b = 0; b < grid.NumBins(); ++b) {
      const int64_t rank = history.first_rank[static_cast<size_t>(b)];
      if (rank == 0 ||
          history.first_generation[static_cast<size_t>(b)] > gens[static_cast<size_t>(k)]) {
        continue;
      }
      const std::vector<int> cell = grid.Unflatten(b);
      Eigen::VectorXd lo(2), hi(2);
      for (int a = 0; a < 2; ++a) {
        const tasks::GoalAxis& axis = s.axes[static_cast<size_t>(a)];
        lo[a] = axis.min + cell[static_cast<size_t>(a)] * axis.resolution;
        hi[a] = std::min(axis.max, lo[a] + axis.resolution);
      }
      const cv::Point p0 = L.Pixel(lo), p1 = L.Pixel(hi);
      const int x0 = std::min(p0.x, p1.x), x1 = std::max(std::max(p0.x, p1.x), x0 + 1);
      const int y0 = std::min(p0.y, p1.y), y1 = std::max(std::max(p0.y, p1.y), y0 + 1);
      const cv::Vec3b c = Colour(rank, history.elites);
      cv::rectangle(image_, cv::Rect(x0, y0, x1 - x0, y1 - y0) & L.plot,
                    cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    }

    // The target region, dashed.
    Eigen::VectorXd t0 = s.target.min, t1 = s.target.max;
    const cv::Point q0 = L.Pixel(t0), q1 = L.Pixel(t1);
    DashedRect(image_,
               cv::Rect(cv::Point(std::min(q0.x, q1.x), std::min(q0.y, q1.y)),
                        cv::Point(std::max(q0.x, q1.x), std::max(q0.y, q1.y))),
               target_ink);
    cv::rectangle(image_, L.plot, ink, 1);

    for (const Eigen::VectorXd& seed : history.seeds) {
      Star(image_, L.Pixel(seed), 10, SeedColour());
    }

    // Axes in metres with the task's axis names.
    AxisTicks(image_, L.plot, ah.min, ah.max, scale, /*horizontal=*/true);
    AxisTicks(image_, L.plot, av.min, av.max, scale, /*horizontal=*/false);
    PutText(image_, fmt::format("{} ({})", ah.name, ah.unit),
            {L.plot.x + L.plot.width / 2 - 30, L.plot.y + L.plot.height + 45}, 0.5);
    PutText(image_, fmt::format("{} ({})", av.name, av.unit), {L.plot.x - 60, L.plot.y - 10}, 0.5);
    const int g = gens[static_cast<size_t>(k)];
    const int64_t covered = [&] {
      int64_t c = 0;
      for (int64_t b = 0; b < grid.NumBins(); ++b) {
        const auto i = static_cast<size_t>(b);
        c += history.in_target[i] && history.first_rank[i] > 0 && history.first_generation[i] <= g;
      }
      return c;
    }();
    const double pct =
        history.counts.target_bins > 0
            ? 100.0 * static_cast<double>(covered) / static_cast<double>(history.counts.target_bins)
            : 0.0;
    PutText(image_, fmt::format("generation {}{}: {:.2f} %", g, g == 0 ? " (seeds)" : "", pct),
            {L.plot.x, L.plot.y - 34}, 0.5);
    layouts_.push_back(L);
  }

  // The colour bar: earliest (bottom, purple) to latest (top, yellow).
  const cv::Rect bar(panels_right + 25, kTop, 18, ph);
  for (int r = 0; r < bar.height; ++r) {
    const double t = bar.height > 1 ? 1.0 - static_cast<double>(r) / (bar.height - 1) : 0.0;
    const cv::Vec3b c = Viridis(t);
    cv::line(image_, {bar.x, bar.y + r}, {bar.x + bar.width - 1, bar.y + r},
             cv::Scalar(c[0], c[1], c[2]));
  }
  cv::rectangle(image_, bar, ink, 1);
  PutText(image_, fmt::format("{}", std::max<int64_t>(history.elites, 1)),
          {bar.x + bar.width + 5, bar.y + 10}, 0.45);
  PutText(image_, "1", {bar.x + bar.width + 5, bar.y + bar.height}, 0.45);
  PutText(image_, "discovery", {bar.x - 20, bar.y + bar.height + 25}, 0.45);
  PutText(image_, "order (elite)", {bar.x - 30, bar.y + bar.height + 42}, 0.45);
}

void CoverageFigure::Write(const std::string& path) const {
  if (!cv::imwrite(path, image_)) Fail("cannot write the coverage figure {}", path);
}

}  // namespace dart::report
