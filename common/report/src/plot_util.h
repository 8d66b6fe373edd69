// Drawing helpers of the report's figures (private to the library): viridis, text, a dashed
// rectangle, a filled star, axes with ticks at round numbers.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace dart::report {

// Viridis at t in [0, 1] (0 purple, 1 yellow), BGR; OpenCV's table.
cv::Vec3b Viridis(double t);
void PutText(cv::Mat& img, const std::string& text, cv::Point at, double scale);
void DashedRect(cv::Mat& img, const cv::Rect& r, const cv::Scalar& colour);
void DashedLine(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& colour);
// A five-pointed star, filled, with a dark outline.
void Star(cv::Mat& img, cv::Point centre, int radius, const cv::Scalar& colour);
// A round tick step giving about `ticks` ticks over `range` (1, 2 or 5 times a power of ten).
double NiceStep(double range, int ticks = 5);
// Ticks and labels along the bottom (horizontal) or left (vertical) edge of `plot`, for values
// lo..hi drawn at `px_per_unit` pixels per unit from the plot's left / bottom edge.
// `min_step` bounds the step from below (1 for whole iterations).
void AxisTicks(cv::Mat& img, const cv::Rect& plot, double lo, double hi, double px_per_unit,
               bool horizontal, double min_step = 0);
// A number as a short label ("0.5", "-3", "120").
std::string TickLabel(double v, double step);

}  // namespace dart::report
