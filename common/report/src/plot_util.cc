#include "plot_util.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace dart::report {

cv::Vec3b Viridis(double t) {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::Mat out;
    cv::applyColorMap(ramp, out, cv::COLORMAP_VIRIDIS);
    return out;
  }();
  const int i = std::clamp(static_cast<int>(std::lround(255.0 * t)), 0, 255);
  return lut.at<cv::Vec3b>(0, i);
}

void PutText(cv::Mat& img, const std::string& text, cv::Point at, double scale) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void DashedLine(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& colour) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  constexpr double kOn = 7, kOff = 5;
  const int dashes = static_cast<int>(std::ceil(len / (kOn + kOff)));
  for (int k = 0; k < dashes; ++k) {
    const double s = k * (kOn + kOff);
    const double e = std::min(len, s + kOn);
    const cv::Point p(static_cast<int>(std::lround(a.x + (b.x - a.x) * s / len)),
                      static_cast<int>(std::lround(a.y + (b.y - a.y) * s / len)));
    const cv::Point q(static_cast<int>(std::lround(a.x + (b.x - a.x) * e / len)),
                      static_cast<int>(std::lround(a.y + (b.y - a.y) * e / len)));
    cv::line(img, p, q, colour, 2, cv::LINE_8);
  }
}

void DashedRect(cv::Mat& img, const cv::Rect& r, const cv::Scalar& colour) {
  const cv::Point tl = r.tl(), br = r.br();
  DashedLine(img, tl, {br.x, tl.y}, colour);
  DashedLine(img, {br.x, tl.y}, br, colour);
  DashedLine(img, br, {tl.x, br.y}, colour);
  DashedLine(img, {tl.x, br.y}, tl, colour);
}

void Star(cv::Mat& img, cv::Point centre, int radius, const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  for (int k = 0; k < 10; ++k) {
    const double r = k % 2 == 0 ? radius : 0.42 * radius;
    const double a = -M_PI / 2 + k * M_PI / 5;
    pts.emplace_back(centre.x + static_cast<int>(std::lround(r * std::cos(a))),
                     centre.y + static_cast<int>(std::lround(r * std::sin(a))));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_8);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(20, 70, 10), 1,
                cv::LINE_AA);
}

double NiceStep(double range, int ticks) {
  const double raw = range / std::max(1, ticks);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

std::string TickLabel(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0;
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

void AxisTicks(cv::Mat& img, const cv::Rect& plot, double lo, double hi, double px_per_unit,
               bool horizontal, double min_step) {
  const double step = std::max(min_step, NiceStep(hi - lo));
  const auto first = static_cast<int64_t>(std::ceil(lo / step - 1e-9));
  const auto last = static_cast<int64_t>(std::floor(hi / step + 1e-9));
  for (int64_t k = first; k <= last; ++k) {
    const double v = static_cast<double>(k) * step;
    const int off = static_cast<int>(std::floor((v - lo) * px_per_unit));
    const std::string label = TickLabel(v, step);
    if (horizontal) {
      const int x = plot.x + off;
      cv::line(img, {x, plot.y + plot.height}, {x, plot.y + plot.height + 5}, cv::Scalar(0, 0, 0));
      PutText(img, label, {x - 4 * static_cast<int>(label.size()), plot.y + plot.height + 20}, 0.4);
    } else {
      const int y = plot.y + plot.height - off;
      cv::line(img, {plot.x - 5, y}, {plot.x, y}, cv::Scalar(0, 0, 0));
      PutText(img, label, {plot.x - 10 - 8 * static_cast<int>(label.size()), y + 4}, 0.4);
    }
  }
}

}  // namespace dart::report
