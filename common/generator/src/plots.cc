// The generator's pictures (OpenCV): the training loss curve and the cross-attention heatmap.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dart/core/error.h"
#include "dart/generator/generator.h"

namespace dart::generator {

void WriteLossCurvePng(const TrainReport& report, const std::filesystem::path& path,
                       const std::string& title) {
  constexpr int kW = 800, kH = 500, kLeft = 80, kRight = 20, kTop = 40, kBottom = 50;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200), blue(180, 90, 20);
  cv::rectangle(img, {kLeft, kTop}, {kW - kRight, kH - kBottom}, black, 1);
  cv::putText(img, title, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  std::vector<double> logs;
  for (double l : report.losses) logs.push_back(std::log10(std::max(l, 1e-12)));
  if (!logs.empty()) {
    double lo = std::floor(*std::min_element(logs.begin(), logs.end()));
    double hi = std::ceil(*std::max_element(logs.begin(), logs.end()));
    if (hi <= lo) hi = lo + 1;
    const double s0 = report.loss_steps.front();
    const double s1 = std::max(s0 + 1, static_cast<double>(report.loss_steps.back()));
    auto px = [&](double step, double lg) {
      const double fx = (step - s0) / (s1 - s0), fy = (lg - lo) / (hi - lo);
      return cv::Point(kLeft + static_cast<int>(fx * (kW - kLeft - kRight)),
                       kH - kBottom - static_cast<int>(fy * (kH - kTop - kBottom)));
    };
    for (double d = lo; d <= hi + 1e-9; d += 1) {
      cv::line(img, px(s0, d), px(s1, d), grey, 1);
      cv::putText(img, fmt::format("1e{:.0f}", d), px(s0, d) + cv::Point(-70, 5),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    }
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < logs.size(); ++i) pts.push_back(px(report.loss_steps[i], logs[i]));
    cv::polylines(img, pts, false, blue, 2, cv::LINE_AA);
    cv::putText(img, fmt::format("step {:.0f}", s0), {kLeft, kH - 20}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, black, 1, cv::LINE_AA);
    cv::putText(img, fmt::format("step {:.0f}", s1), {kW - kRight - 90, kH - 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    cv::putText(img, fmt::format("loss {:.4g} -> {:.4g}", report.first_loss, report.last_loss),
                {kLeft + 250, kH - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), img)) Fail("cannot write loss curve PNG {}", path.string());
}

void WriteAttentionPng(const Eigen::MatrixXd& attention, const std::vector<std::string>& rows,
                       const std::vector<std::string>& cols, const std::filesystem::path& path,
                       const std::string& title) {
  if (attention.rows() != static_cast<Eigen::Index>(rows.size()) ||
      attention.cols() != static_cast<Eigen::Index>(cols.size()) || attention.size() == 0) {
    Fail("attention heatmap: {}x{} values for {} row and {} column names", attention.rows(),
         attention.cols(), rows.size(), cols.size());
  }
  constexpr int kCell = 90, kLeft = 130, kTop = 60, kBottom = 40;
  const int w = kLeft + kCell * static_cast<int>(cols.size()) + 20;
  const int h = kTop + kCell * static_cast<int>(rows.size()) + kBottom;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0);
  cv::putText(img, title, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  const double lo = attention.minCoeff(), span = std::max(attention.maxCoeff() - lo, 1e-12);
  for (int r = 0; r < attention.rows(); ++r) {
    cv::putText(img, rows[r], {8, kTop + r * kCell + kCell / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black, 1, cv::LINE_AA);
    for (int c = 0; c < attention.cols(); ++c) {
      const double v = (attention(r, c) - lo) / span;  // min..max -> white..dark red
      const cv::Scalar colour(255 * (1 - v), 255 * (1 - v) * 0.8, 255 * (1 - 0.3 * v));
      const cv::Point p0(kLeft + c * kCell, kTop + r * kCell);
      cv::rectangle(img, p0, p0 + cv::Point(kCell - 2, kCell - 2), colour, cv::FILLED);
      cv::putText(img, fmt::format("{:.2f}", attention(r, c)), p0 + cv::Point(22, kCell / 2 + 5),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, v > 0.6 ? cv::Scalar(255, 255, 255) : black, 1,
                  cv::LINE_AA);
    }
  }
  for (int c = 0; c < attention.cols(); ++c) {
    cv::putText(img, cols[c], {kLeft + c * kCell + 2, kTop - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                black, 1, cv::LINE_AA);
  }
  cv::putText(img,
              fmt::format("rows: local queries, columns: global keys; colour {:.3f}..{:.3f}", lo,
                          lo + span),
              {10, h - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
  if (!cv::imwrite(path.string(), img)) Fail("cannot write attention PNG {}", path.string());
}

}  // namespace dart::generator
