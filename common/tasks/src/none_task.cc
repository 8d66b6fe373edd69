// None: plain motion tracking, no object. Goal: the root's final displacement, x and y in the
// heading frame of the first root pose (so curriculum and relabelling work for locomotion too).
#include "task_entries.h"

namespace dart::tasks {
namespace {

class NoneTaskImpl : public Task {
 public:
  using Task::Task;
  Eigen::VectorXd AchievedGoal(const motion::Clip& rollout) const override {
    RequireFrames(rollout);
    const Eigen::Vector3d moved = rollout.RootPos(rollout.frames() - 1) - rollout.RootPos(0);
    return InStartYawFrame(rollout, moved).head<2>();
  }
};

}  // namespace

TaskEntry NoneTask() {
  return {"none",
          "track a motion without an object; goal: final root displacement in the start heading",
          {{"x", "m", "root displacement forward of the start heading", -5.0, 5.0, 0.02},
           {"y", "m", "root displacement left of the start heading", -5.0, 5.0, 0.02}},
          /*has_box=*/false,
          [](TaskSpec spec, const Config&) { return std::make_unique<NoneTaskImpl>(spec); }};
}

}  // namespace dart::tasks
