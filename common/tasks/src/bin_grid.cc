#include "dart/tasks/bin_grid.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"

namespace dart::tasks {

BinGrid::BinGrid(std::string task, std::vector<GoalAxis> axes, OutOfRange policy)
    : task_(std::move(task)), axes_(std::move(axes)), policy_(policy) {
  if (axes_.empty()) Fail("task {}: the goal space needs at least one axis", task_);
  for (const auto& a : axes_) {
    if (!std::isfinite(a.min) || !std::isfinite(a.max) || !(a.min < a.max)) {
      Fail("task {}: goal axis '{}': min ({}) must be less than max ({})", task_, a.name, a.min,
           a.max);
    }
    if (!std::isfinite(a.resolution) || !(a.resolution > 0)) {
      Fail("task {}: goal axis '{}': resolution must be > 0, got {}", task_, a.name, a.resolution);
    }
    // A small tolerance so that a range that is a whole number of bins is not given one more
    // from rounding (3.0 / 0.02 = 150.00000000000003).
    const double n = (a.max - a.min) / a.resolution;
    const double bins = std::max(1.0, std::ceil(n - 1e-9));
    if (bins > 1e7) {
      Fail("task {}: goal axis '{}': {} bins of {} over [{}, {}] is too many", task_, a.name, bins,
           a.resolution, a.min, a.max);
    }
    bins_.push_back(static_cast<int>(bins));
  }
}

int64_t BinGrid::NumBins() const {
  int64_t n = 1;
  for (int b : bins_) n *= b;
  return n;
}

void BinGrid::CheckDims(const Eigen::VectorXd& goal) const {
  if (goal.size() != dims()) {
    Fail("task {}: a goal has {} values, the goal space has {} axes", task_, goal.size(), dims());
  }
  for (int i = 0; i < dims(); ++i) {
    if (!std::isfinite(goal[i])) {
      Fail("task {}: goal axis '{}' is not a finite number ({})", task_, axes_[i].name, goal[i]);
    }
  }
}

bool BinGrid::Contains(const Eigen::VectorXd& goal) const {
  if (goal.size() != dims()) return false;
  for (int i = 0; i < dims(); ++i) {
    if (!(goal[i] >= axes_[i].min && goal[i] <= axes_[i].max)) return false;
  }
  return true;
}

Eigen::VectorXd BinGrid::Clamp(const Eigen::VectorXd& goal) const {
  CheckDims(goal);
  Eigen::VectorXd out = goal;
  for (int i = 0; i < dims(); ++i) out[i] = std::clamp(goal[i], axes_[i].min, axes_[i].max);
  return out;
}

std::vector<int> BinGrid::Cell(const Eigen::VectorXd& goal) const {
  CheckDims(goal);
  std::vector<int> cell(static_cast<size_t>(dims()));
  for (int i = 0; i < dims(); ++i) {
    const GoalAxis& a = axes_[i];
    if ((goal[i] < a.min || goal[i] > a.max) && policy_ == OutOfRange::kReject) {
      Fail("task {}: goal {} = {} {} is outside the goal range [{}, {}]", task_, a.name, goal[i],
           a.unit, a.min, a.max);
    }
    const double v = std::clamp(goal[i], a.min, a.max);
    const int b = static_cast<int>(std::floor((v - a.min) / a.resolution));
    cell[static_cast<size_t>(i)] = std::clamp(b, 0, bins_[static_cast<size_t>(i)] - 1);
  }
  return cell;
}

int64_t BinGrid::BinIndex(const Eigen::VectorXd& goal) const {
  const std::vector<int> cell = Cell(goal);
  int64_t index = 0;
  for (int i = 0; i < dims(); ++i) index = index * bins_[i] + cell[i];
  return index;
}

std::vector<int> BinGrid::Unflatten(int64_t index) const {
  if (index < 0 || index >= NumBins()) {
    Fail("task {}: bin index {} is outside [0, {})", task_, index, NumBins());
  }
  std::vector<int> cell(static_cast<size_t>(dims()));
  for (int i = dims() - 1; i >= 0; --i) {
    cell[static_cast<size_t>(i)] = static_cast<int>(index % bins_[i]);
    index /= bins_[i];
  }
  return cell;
}

Eigen::VectorXd BinGrid::Centre(const std::vector<int>& cell) const {
  if (static_cast<int>(cell.size()) != dims()) {
    Fail("task {}: a bin has {} indices, the goal space has {} axes", task_, cell.size(), dims());
  }
  Eigen::VectorXd c(dims());
  for (int i = 0; i < dims(); ++i) {
    const GoalAxis& a = axes_[i];
    if (cell[i] < 0 || cell[i] >= bins_[i]) {
      Fail("task {}: bin index {} on axis '{}' is outside [0, {})", task_, cell[i], a.name,
           bins_[i]);
    }
    // The middle of the bin as cut at max (only the last bin can be short).
    const double lo = a.min + cell[i] * a.resolution;
    const double hi = std::min(a.max, lo + a.resolution);
    c[i] = 0.5 * (lo + hi);
  }
  return c;
}

Eigen::VectorXd BinGrid::Normalise(const Eigen::VectorXd& goal) const {
  CheckDims(goal);
  Eigen::VectorXd n(dims());
  for (int i = 0; i < dims(); ++i) {
    n[i] = (goal[i] - axes_[i].min) / (axes_[i].max - axes_[i].min);
  }
  return n;
}

}  // namespace dart::tasks
