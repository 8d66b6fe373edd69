// Pick-and-place: the robot grasps the box, carries it and puts it down. Goal: the box's
// displacement (final minus start position), x and y in the heading frame of the rollout's
// first root pose (x forward, y left), so the goal does not depend on where the robot starts.
#include "task_entries.h"

namespace dart::tasks {
namespace {

class PickPlaceTaskImpl : public Task {
 public:
  using Task::Task;
  Eigen::VectorXd AchievedGoal(const motion::Clip& rollout) const override {
    RequireObject(rollout);
    const Eigen::Vector3d moved = rollout.ObjectPos(rollout.frames() - 1) - rollout.ObjectPos(0);
    return InStartYawFrame(rollout, moved).head<2>();
  }
  PlanarGoal planar_goal() const override { return PlanarGoal::kStartHeading; }
};

}  // namespace

TaskEntry PickPlaceTask() {
  return {"pick_place",
          "carry the box to a displacement (x, y) in the start root's heading frame",
          {{"x", "m", "box displacement forward of the start heading", -3.0, 5.0, 0.02},
           {"y", "m", "box displacement left of the start heading", -4.4, 1.6, 0.02}},
          /*has_box=*/true,
          [](TaskSpec spec, const Config&) { return std::make_unique<PickPlaceTaskImpl>(spec); }};
}

}  // namespace dart::tasks
