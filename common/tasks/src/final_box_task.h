// Shared by push and kick: the goal is where the box comes to rest, x and y in the world frame
// (private to the library).
#pragma once

#include "dart/tasks/task.h"

namespace dart::tasks {

class FinalBoxTask : public Task {
 public:
  using Task::Task;
  // [final box x, final box y] in world.
  Eigen::VectorXd AchievedGoal(const motion::Clip& rollout) const override {
    RequireObject(rollout);
    return rollout.ObjectPos(rollout.frames() - 1).head<2>();
  }
  PlanarGoal planar_goal() const override { return PlanarGoal::kWorld; }
};

inline std::vector<GoalAxis> FinalBoxAxes() {
  return {{"x", "m", "final box x in world", -0.5, 2.5, 0.02},
          {"y", "m", "final box y in world", -1.8, 1.2, 0.02}};
}

}  // namespace dart::tasks
