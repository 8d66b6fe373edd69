#include "dart/tasks/task.h"

#include <Eigen/Geometry>
#include <cmath>

#include "dart/core/error.h"

namespace dart::tasks {

bool SeedRange::Contains(const Eigen::VectorXd& goal) const {
  if (goal.size() != min.size()) return false;
  for (int i = 0; i < goal.size(); ++i) {
    if (!(goal[i] >= min[i] && goal[i] <= max[i])) return false;
  }
  if (origin && goal.size() >= 2) {
    const double d = (goal.head<2>() - *origin).norm();
    if (d < distance_min || d > distance_max) return false;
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

Eigen::VectorXd Task::SampleSeedGoal(std::mt19937_64& rng) const {
  const SeedRange& s = spec_.seed;
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Eigen::VectorXd g(dims());
    for (int i = 0; i < dims(); ++i) {
      g[i] = std::uniform_real_distribution<double>(s.min[i], s.max[i])(rng);
    }
    if (s.Contains(g)) return g;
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
