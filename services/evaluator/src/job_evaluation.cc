#include "dart/evaluator/job_evaluation.h"

#include <fmt/format.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "dart/archive/elite_rule.h"
#include "dart/archive/records.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/result_message.h"

namespace dart::evaluator {
namespace {

fitness::FitnessOptions FitnessOptionsFrom(const std::string& path) {
  return fitness::FitnessOptions::Load(path.empty() ? ConfigPath("fitness/default.yaml").string()
                                                    : path);
}

robot::RobotModel RobotFrom(const std::string& path) {
  return path.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(path);
}

}  // namespace

JobEvaluator::JobEvaluator(const std::string& fitness_config, const std::string& robot_model)
    : fitness_(FitnessOptionsFrom(fitness_config)), robot_(RobotFrom(robot_model)) {}

const tasks::Task& JobEvaluator::Task(const std::string& name) {
  auto it = tasks_.find(name);
  if (it == tasks_.end()) it = tasks_.emplace(name, tasks::LoadTask(name)).first;
  return *it->second;
}

dart::msg::EvalResult JobEvaluator::Evaluate(const dart::msg::EvalJob& job,
                                             const std::string& worker_id,
                                             const TrackerModel& model) {
  const auto start = std::chrono::steady_clock::now();
  archive::ResultRecord r;
  r.job_id = job.job_id();
  r.attempt = static_cast<int>(job.attempt());
  r.worker = worker_id;
  r.task = job.task();
  r.tracker = job.tracker();
  r.requested_goal = job.goal();
  r.zone = wire::ZoneFromMessage(job.zone());
  r.generation = static_cast<int>(job.generation());
  r.iteration = static_cast<int>(job.iteration());
  r.generator_version = job.generator_version();
  r.tracker_version = job.tracker_version();
  const archive::EliteSource source = wire::SourceFromMessage(job.source());
  motion::Clip reference, rollout;
  bool candidate = false;
  const std::string what = "job " + r.job_id;
  try {
    if (!model.error.empty()) Fail("{}", model.error);
    const tasks::Task& task = Task(r.task);
    if (job.clip().num_frames() == 0 && !job.clip().metadata_json().empty()) {
      // A candidate the generator could not make carries the reason instead of frames.
      const auto meta = nlohmann::json::parse(job.clip().metadata_json(), nullptr, false);
      if (meta.is_object() && meta.contains("error") && meta["error"].is_string()) {
        Fail("{}", meta["error"].get<std::string>());
      }
    }
    reference = wire::FromMessage(job.clip(), what + " clip");
    motion::ComputeForwardKinematics(robot_.model(), reference);
    r.clip_s = reference.duration();
    std::optional<Config> overrides;
    if (!job.tracker_config().empty()) {
      overrides = Config::Parse(job.tracker_config(), what + " tracker_config");
    }
    if (!model.checkpoint.empty()) {  // the policy version the job names, as received
      if (!overrides) overrides = Config::Parse("{}", what + " tracker_config");
      overrides->SetString("checkpoint", model.checkpoint);
    }
    const auto tracker = tracking::MakeTracker(r.tracker, task, overrides);
    const tracking::EvalReport report =
        tracking::EvaluateReference(task, *tracker, reference, fitness_);
    archive::SetFitness(report.fitness, r);
    r.fell = report.rollout.fell;
    r.fall_reason = report.rollout.fell ? report.rollout.reason : "";
    r.tracked_s = report.rollout.tracked_duration;
    r.achieved_goal.assign(report.achieved_goal.data(),
                           report.achieved_goal.data() + report.achieved_goal.size());
    if (!report.achieved_goal_error.empty()) r.error = report.achieved_goal_error;
    rollout = report.rollout.rollout;
    candidate = r.error.empty() && !r.fell && r.gate > 0 && r.fitness >= job.tau_f() &&
                !r.achieved_goal.empty();
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return wire::ToMessage(r, source, candidate ? &rollout : nullptr,
                         candidate ? &reference : nullptr);
}

}  // namespace dart::evaluator
