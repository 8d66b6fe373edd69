// Evaluation of one reference: build the task's scene (its box, overridable), run a tracker on
// the reference, then score the rollout with the fitness product and relabel it with the goal it
// actually reached. This is what `dart eval` runs and what evaluator workers will run per job.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dart/fitness/fitness_function.h"
#include "dart/tasks/task.h"
#include "dart/tracking/rollout.h"

namespace dart::tracking {

// The box of a rollout, in order of precedence: explicit overrides, the reference clip's
// metadata (object_size "x y z", object_mass, object_friction), the task's config.
struct BoxOverrides {
  std::optional<Eigen::Vector3d> size;
  std::optional<double> mass;
  std::optional<double> friction;
};

tasks::BoxSpec ResolveBox(const tasks::Task& task, const motion::Clip& reference,
                          const BoxOverrides& overrides);
// Writes the box into clip metadata (object_size, object_mass, object_friction).
void StoreBox(const tasks::BoxSpec& box, motion::Clip& clip);

struct EvalOptions {
  RolloutOptions rollout;
  BoxOverrides box;
  bool progress = false;  // a progress bar on stderr
};

struct EvalReport {
  std::string task;
  std::string tracker;
  std::optional<tasks::BoxSpec> box;
  RolloutResult rollout;
  fitness::FitnessResult fitness;
  Eigen::VectorXd achieved_goal;  // task axes order; empty when the rollout could not say
  std::string achieved_goal_error;
  nlohmann::json ToJson() const;
};

// Throws dart::Error for a reference that does not fit the task (no object for a box task,
// wrong frame rate, ...). Physics failures are reported, not thrown.
EvalReport EvaluateReference(const tasks::Task& task, Tracker& tracker,
                             const motion::Clip& reference, const fitness::FitnessFunction& fit,
                             const EvalOptions& options = {});

}  // namespace dart::tracking
