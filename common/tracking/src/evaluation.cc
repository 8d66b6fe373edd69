#include "dart/tracking/evaluation.h"

#include <fmt/format.h>

#include <sstream>

#include "dart/core/error.h"
#include "dart/sim/scene.h"

namespace dart::tracking {
namespace {

std::optional<double> MetadataNumber(const motion::Clip& clip, const std::string& key) {
  const auto it = clip.metadata.find(key);
  if (it == clip.metadata.end()) return std::nullopt;
  try {
    size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument(key);
    return v;
  } catch (const std::exception&) {
    Fail("clip metadata '{}' = '{}': expected a number", key, it->second);
  }
}

std::optional<Eigen::Vector3d> MetadataVector(const motion::Clip& clip, const std::string& key) {
  const auto it = clip.metadata.find(key);
  if (it == clip.metadata.end()) return std::nullopt;
  std::istringstream in(it->second);
  Eigen::Vector3d v;
  if (!(in >> v.x() >> v.y() >> v.z())) {
    Fail("clip metadata '{}' = '{}': expected three numbers \"x y z\" (m)", key, it->second);
  }
  return v;
}

}  // namespace

tasks::BoxSpec ResolveBox(const tasks::Task& task, const motion::Clip& reference,
                          const BoxOverrides& overrides) {
  tasks::BoxSpec box = task.spec().box.value_or(tasks::BoxSpec{});
  if (auto v = MetadataVector(reference, "object_size")) box.size = *v;
  if (auto v = MetadataNumber(reference, "object_mass")) box.mass = *v;
  if (auto v = MetadataNumber(reference, "object_friction")) box.friction = *v;
  if (overrides.size) box.size = *overrides.size;
  if (overrides.mass) box.mass = *overrides.mass;
  if (overrides.friction) box.friction = *overrides.friction;
  if ((box.size.array() <= 0).any() || box.mass <= 0 || box.friction < 0) {
    Fail("box: size {} {} {} m, mass {} kg, friction {}: sizes and mass must be > 0, friction >= 0",
         box.size.x(), box.size.y(), box.size.z(), box.mass, box.friction);
  }
  return box;
}

void StoreBox(const tasks::BoxSpec& box, motion::Clip& clip) {
  clip.metadata["object_size"] = fmt::format("{} {} {}", box.size.x(), box.size.y(), box.size.z());
  clip.metadata["object_mass"] = fmt::format("{}", box.mass);
  clip.metadata["object_friction"] = fmt::format("{}", box.friction);
}

EvalReport EvaluateReference(const tasks::Task& task, Tracker& tracker,
                             const motion::Clip& reference, const fitness::FitnessFunction& fit,
                             const EvalOptions& options) {
  if (task.has_box() && !reference.has_object()) {
    Fail("task '{}' moves a box but the reference has no object pose (object_pos_w/object_quat_w)",
         task.name());
  }
  EvalReport report;
  report.task = task.name();
  report.tracker = tracker.name();

  sim::SceneOptions scene_options;
  scene_options.with_box = task.has_box();
  if (task.has_box()) {
    const tasks::BoxSpec box = ResolveBox(task, reference, options.box);
    scene_options.box_size = box.size;
    scene_options.box_mass = box.mass;
    scene_options.box_friction = box.friction;
    report.box = box;
  }
  sim::Scene scene(scene_options);

  const int start = options.rollout.start_frame;
  int last = reference.frames() - 1;
  if (options.rollout.max_frames > 0) last = std::min(last, start + options.rollout.max_frames - 1);
  std::unique_ptr<Progress> progress;
  if (options.progress) {
    progress = std::make_unique<Progress>(fmt::format("eval {} ({})", task.name(), tracker.name()),
                                          std::max(1, last - start));
  }
  report.rollout = RunRollout(scene, tracker, reference, options.rollout, progress.get());
  if (progress) progress->Done();
  if (report.box) StoreBox(*report.box, report.rollout.rollout);
  report.rollout.rollout.metadata["task"] = task.name();

  // Score against the part of the reference the rollout was asked to track.
  const motion::Clip tracked = motion::SliceFrames(reference, start, last + 1);
  const tasks::ContactSchedule schedule = task.ExpectedContacts(tracked);
  fitness::FitnessInputs inputs;
  inputs.reference = &tracked;
  inputs.rollout = &report.rollout.rollout;
  inputs.contacts.names.clear();
  for (const auto& pair : schedule.pairs) inputs.contacts.names.push_back(pair.Label());
  inputs.contacts.mask = schedule.expected;
  inputs.fell = report.rollout.fell;
  inputs.terminated_early = !report.rollout.completed && !report.rollout.fell;
  inputs.termination_reason = report.rollout.reason;
  report.fitness = fit.Evaluate(inputs);

  try {
    report.achieved_goal = task.AchievedGoal(report.rollout.rollout);
  } catch (const Error& e) {
    report.achieved_goal_error = e.what();
  }
  return report;
}

nlohmann::json EvalReport::ToJson() const {
  nlohmann::json j;
  j["task"] = task;
  j["tracker"] = tracker;
  if (box) {
    j["box"] = {{"size", {box->size.x(), box->size.y(), box->size.z()}},
                {"mass", box->mass},
                {"friction", box->friction}};
  }
  j["rollout"] = {{"start_frame", rollout.start_frame},
                  {"frames", rollout.frames},
                  {"reference_frames", rollout.reference_frames},
                  {"tracked_duration_s", rollout.tracked_duration},
                  {"completed", rollout.completed},
                  {"fell", rollout.fell},
                  {"reason", rollout.reason},
                  {"sim_error", sim::ToString(rollout.sim_status.error)},
                  {"max_saturated_joints", rollout.max_saturated},
                  {"wall_s", rollout.wall_s}};
  j["fitness"] = fitness::ToJson(fitness);
  j["achieved_goal"] =
      std::vector<double>(achieved_goal.data(), achieved_goal.data() + achieved_goal.size());
  if (!achieved_goal_error.empty()) j["achieved_goal_error"] = achieved_goal_error;
  return j;
}

}  // namespace dart::tracking
