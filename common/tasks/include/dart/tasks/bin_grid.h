// The goal space of a task and its uniform bin grid (paper, "Frontier Target Sampling": the task
// space is discretised into bins of resolution 0.02 m). Bin i of an axis covers
// [min + i·res, min + (i+1)·res), the last bin is cut at max (and holds max itself), so a goal
// maps to a bin whose centre lies within half a resolution of it on every axis.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace dart::tasks {

// One goal axis: what it measures and the range the curriculum covers.
struct GoalAxis {
  std::string name;     // e.g. "x", "height"
  std::string unit;     // e.g. "m"
  std::string meaning;  // one line for docs and `dart tasks show`
  double min = 0.0;
  double max = 1.0;
  double resolution = 0.02;
};

// What to do with a goal outside the axis ranges.
enum class OutOfRange { kClamp, kReject };

class BinGrid {
 public:
  // `task` names the grid in errors. Throws dart::Error for min >= max or resolution <= 0.
  BinGrid(std::string task, std::vector<GoalAxis> axes, OutOfRange policy = OutOfRange::kReject);

  int dims() const { return static_cast<int>(axes_.size()); }
  const std::vector<GoalAxis>& axes() const { return axes_; }
  OutOfRange policy() const { return policy_; }

  int BinsOnAxis(int axis) const { return bins_[static_cast<size_t>(axis)]; }
  const std::vector<int>& BinsPerAxis() const { return bins_; }
  int64_t NumBins() const;

  bool Contains(const Eigen::VectorXd& goal) const;
  Eigen::VectorXd Clamp(const Eigen::VectorXd& goal) const;
  // Per-axis bin indices of a goal. Out of range: clamped to the edge bins (kClamp) or a
  // dart::Error naming the task, the axis, the value and the range (kReject).
  std::vector<int> Cell(const Eigen::VectorXd& goal) const;
  // Row-major flat index of Cell(goal) (the last axis varies fastest).
  int64_t BinIndex(const Eigen::VectorXd& goal) const;
  std::vector<int> Unflatten(int64_t index) const;
  Eigen::VectorXd Centre(const std::vector<int>& cell) const;
  Eigen::VectorXd Centre(int64_t index) const { return Centre(Unflatten(index)); }
  // Each axis mapped to [0, 1] over its range (the curriculum's normalised distances).
  Eigen::VectorXd Normalise(const Eigen::VectorXd& goal) const;

 private:
  void CheckDims(const Eigen::VectorXd& goal) const;

  std::string task_;
  std::vector<GoalAxis> axes_;
  OutOfRange policy_;
  std::vector<int> bins_;
};

}  // namespace dart::tasks
