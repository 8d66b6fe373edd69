// The coverage figure in the style of the paper's Fig. 4: the task's goal grid with every bin
// within delta_ref of an elite coloured by discovery order (viridis: purple = earliest,
// yellow = latest; inside the target region these are the covered bins), the seed elites as green
// stars, the target region dashed, axes in metres with the task's axis names, a colour bar; one
// panel per generation when there are several (each shows what was covered by the end of that
// generation, on one colour scale).
//
// Both axes have the same scale (a top view keeps its shape). The first goal axis runs
// horizontally and the second vertically, except that an axis named "height" is always drawn
// vertically (the hand-off: distance across, height up).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "dart/report/coverage_history.h"

namespace dart::report {

// Where a panel lies in the picture and how goals map to its pixels.
struct PanelLayout {
  cv::Rect plot;            // the goal grid's area, in pixels of the whole picture
  int horizontal_axis = 0;  // goal axis drawn across
  int vertical_axis = 1;    // goal axis drawn up (-1 for a one-axis task)
  double lo_h = 0, lo_v = 0, px_per_unit = 1;

  // The pixel of a goal (task axes order).
  cv::Point Pixel(const Eigen::VectorXd& goal) const;
};

class CoverageFigure {
 public:
  explicit CoverageFigure(const CoverageHistory& history, std::string title = "");

  const cv::Mat& image() const { return image_; }
  int panels() const { return static_cast<int>(layouts_.size()); }
  const PanelLayout& layout(int panel) const { return layouts_[static_cast<size_t>(panel)]; }
  // The BGR colour of discovery rank `rank` of `elites` (viridis).
  static cv::Vec3b Colour(int64_t rank, int64_t elites);
  // The seeds' green.
  static cv::Scalar SeedColour() { return {60, 170, 40}; }

  // Writes the picture (PNG); throws dart::Error when it cannot.
  void Write(const std::string& path) const;

 private:
  cv::Mat image_;
  std::vector<PanelLayout> layouts_;
};

}  // namespace dart::report
