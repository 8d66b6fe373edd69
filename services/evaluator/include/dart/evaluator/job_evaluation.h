// One evaluation job, without DDS: the reference from the job's clip (body poses by forward
// kinematics), the tracker the job names with its option overrides, the rollout in MuJoCo, the
// fitness product and the achieved goal (tracking::EvaluateReference, as `dart eval` runs it),
// into the EvalResult the archive reads (wire::ToMessage). The rollout and the reference travel
// with a result that did not fall and reached the job's tau_f (an elite candidate). Anything
// that stops the evaluation (a clip that does not hold what it claims, an unknown task or
// tracker) becomes the result's error; this never throws.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "dart/fitness/fitness_function.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task.h"
#include "eval.h"

namespace dart::evaluator {

// The policy a job's tracker_version names, as the evaluator service received it on dart/models:
// `checkpoint` overrides the `checkpoint:` of the job's tracker options; a non-empty `error`
// (the version never came) becomes the result's error.
struct TrackerModel {
  std::string checkpoint;
  std::string error;
};

// What one worker thread keeps between jobs: tasks are loaded once.
class JobEvaluator {
 public:
  // `fitness_config` and `robot_model` are paths ("" = the defaults under configs/).
  JobEvaluator(const std::string& fitness_config, const std::string& robot_model);

  dart::msg::EvalResult Evaluate(const dart::msg::EvalJob& job, const std::string& worker_id,
                                 const TrackerModel& model = {});

  const fitness::FitnessFunction& fitness() const { return fitness_; }

 private:
  const tasks::Task& Task(const std::string& name);

  fitness::FitnessFunction fitness_;
  robot::RobotModel robot_;
  std::map<std::string, std::unique_ptr<tasks::Task>> tasks_;
};

}  // namespace dart::evaluator
