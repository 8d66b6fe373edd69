#include "dart/tasks/task.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <string_view>

#include "dart/core/error.h"

namespace dart::tasks {

bool SeedRange::Contains(const Eigen::VectorXd& goal) const {
  if (goal.size() != min.size()) {
    return false;
  }
  for (int i = 0; i < goal.size(); ++i) {
    if (!(goal[i] >= min[i] && goal[i] <= max[i])) {
      return false;
    }
  }
  if (origin && goal.size() >= 2) {
    const double d = (goal.head<2>() - *origin).norm();
    if (d < distance_min || d > distance_max) {
      return false;
    }
  }
  return true;
}

bool TargetRegion::Contains(const Eigen::VectorXd& goal) const {
  if (goal.size() != min.size()) return false;
  for (int i = 0; i < goal.size(); ++i) {
    if (!(goal[i] >= min[i] && goal[i] <= max[i])) return false;
  }
  return true;
}

Task::Task(TaskSpec spec)
    : spec_(std::move(spec)), bins_(spec_.name, spec_.axes, spec_.out_of_range) {}

ContactSchedule Task::ExpectedContacts(const motion::Clip& reference) const {
  if (spec_.contacts.empty()) {
    ContactSchedule none;
    none.expected = motion::RowMatrix::Zero(reference.frames(), 0);
    return none;
  }
  return ExpectContacts(reference, spec_.contacts, spec_.box ? spec_.box->size : BoxSpec{}.size,
                        spec_.contact_rule);
}

Eigen::VectorXd Task::ParseGoal(const std::string& text, const std::string& what) const {
  std::vector<std::string> names;
  for (const GoalAxis& a : spec_.axes) {
    names.push_back(a.name);
  }
  const std::string axes = fmt::format("{}", fmt::join(names, ","));
  std::vector<double> values;
  std::string_view rest(text);
  while (true) {
    const size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    while (!item.empty() && item.front() == ' ') {
      item.remove_prefix(1);
    }
    while (!item.empty() && item.back() == ' ') {
      item.remove_suffix(1);
    }
    double v = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() ||
        !std::isfinite(v)) {
      Fail("{} '{}': '{}' is not a finite number (task {} takes {} values: {})", what, text, item,
           name(), dims(), axes);
    }
    values.push_back(v);
    if (comma == std::string_view::npos) {
      break;
    }
    rest.remove_prefix(comma + 1);
  }
  if (static_cast<int>(values.size()) != dims()) {
    Fail("{} '{}': task {} takes {} values ({}), got {}", what, text, name(), dims(), axes,
         values.size());
  }
  for (int i = 0; i < dims(); ++i) {
    const GoalAxis& a = spec_.axes[static_cast<size_t>(i)];
    if (values[static_cast<size_t>(i)] < a.min || values[static_cast<size_t>(i)] > a.max) {
      Fail("{} '{}': {} = {} is outside task {}'s range [{}, {}] {}", what, text, a.name,
           values[static_cast<size_t>(i)], name(), a.min, a.max, a.unit);
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), dims());
}

Eigen::VectorXd Task::SampleSeedGoal(std::mt19937_64& rng) const {
  const SeedRange& s = spec_.seed;
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Eigen::VectorXd g(dims());
    for (int i = 0; i < dims(); ++i) {
      g[i] = std::uniform_real_distribution<double>(s.min[i], s.max[i])(rng);
    }
    if (s.Contains(g)) {
      return g;
    }
  }
  Fail(
      "task {}: no seed goal found in 10000 draws; the seed ranges and distance band of {} "
      "barely overlap",
      name(), spec_.file.empty() ? std::string("the task") : spec_.file);
}

void Task::RequireFrames(const motion::Clip& clip) const {
  if (clip.frames() == 0 || clip.root_pos.rows() != clip.frames()) {
    Fail("task {}: the rollout clip has no frames", name());
  }
}

void Task::RequireObject(const motion::Clip& clip) const {
  RequireFrames(clip);
  if (!clip.has_object() || clip.object_pos.rows() != clip.frames()) {
    Fail(
        "task {}: the rollout clip has no object (box) trajectory, which the achieved goal "
        "needs",
        name());
  }
}

double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

Eigen::Vector3d InStartYawFrame(const motion::Clip& clip, const Eigen::Vector3d& world_vector) {
  const double yaw = Yaw(clip.RootQuat(0));
  return Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * world_vector;
}

}  // namespace dart::tasks
