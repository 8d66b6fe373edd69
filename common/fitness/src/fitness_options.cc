#include "dart/fitness/fitness_options.h"

#include <algorithm>

#include "dart/core/error.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"

namespace dart::fitness {
namespace {

constexpr double kMinSigma = 1e-9;

}  // namespace

std::vector<std::string> FitnessOptions::KeyBodies() const {
  if (!key_bodies.empty()) return key_bodies;
  std::vector<std::string> names;
  for (std::string_view n : robot::TrackedBodyNames()) names.emplace_back(n);
  return names;
}

double FitnessOptions::TauF(const std::string& task) const {
  const auto it = tau_f_tasks.find(task);
  return it == tau_f_tasks.end() ? tau_f : it->second;
}

const char* ToString(TimeAggregation v) {
  return v == TimeAggregation::kMeanOfKernels ? "mean_of_kernels" : "kernel_of_mean";
}
const char* ToString(BodyFrame v) { return v == BodyFrame::kRoot ? "root" : "world"; }
const char* ToString(ContactMode v) {
  return v == ContactMode::kAllPerFrame ? "all_per_frame" : "per_contact";
}
const char* ToString(ForwardKinematicsMode v) {
  return v == ForwardKinematicsMode::kMissing ? "missing" : "always";
}

TimeAggregation TimeAggregationFromString(const std::string& s) {
  if (s == "mean_of_kernels") return TimeAggregation::kMeanOfKernels;
  if (s == "kernel_of_mean") return TimeAggregation::kKernelOfMean;
  Fail("time aggregation '{}' is not one of mean_of_kernels, kernel_of_mean", s);
}

ContactMode ContactModeFromString(const std::string& s) {
  if (s == "all_per_frame") return ContactMode::kAllPerFrame;
  if (s == "per_contact") return ContactMode::kPerContact;
  Fail("contact mode '{}' is not one of all_per_frame, per_contact", s);
}

FitnessOptions FitnessOptions::FromConfig(const Config& cfg) {
  FitnessOptions o;
  const Config sigma = cfg.Section("sigma", /*optional=*/true);
  const Range positive = Range::AtLeast(kMinSigma);
  o.sigma_key_body_pos = sigma.GetDouble("key_body_pos", o.sigma_key_body_pos, positive);
  o.sigma_link_vel = sigma.GetDouble("link_vel", o.sigma_link_vel, positive);
  o.sigma_root_pos = sigma.GetDouble("root_pos", o.sigma_root_pos, positive);
  o.sigma_root_ori = sigma.GetDouble("root_ori", o.sigma_root_ori, positive);
  o.sigma_leg_joints = sigma.GetDouble("leg_joints", o.sigma_leg_joints, positive);
  o.sigma_object_pose = sigma.GetDouble("object_pose", o.sigma_object_pose, positive);

  o.tau_f = cfg.GetDouble("tau_f", o.tau_f, Range::Between(0, 1));
  const Config per_task = cfg.Section("tau_f_tasks", /*optional=*/true);
  const std::vector<std::string> names = tasks::TaskNames();
  for (const std::string& task : per_task.Keys()) {
    if (std::find(names.begin(), names.end(), task) == names.end()) {
      const std::string near = NearestName(task, names);
      Fail("{}: key '{}tau_f_tasks.{}': not a task{}", cfg.file(),
           cfg.prefix().empty() ? "" : cfg.prefix() + ".", task,
           near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near));
    }
    o.tau_f_tasks[task] = per_task.GetDouble(task, Range::Between(0, 1));
  }
  o.object_orientation_weight =
      cfg.GetDouble("object_orientation_weight", o.object_orientation_weight, Range::AtLeast(0));
  o.time_aggregation = TimeAggregationFromString(cfg.GetEnum(
      "time_aggregation", {"mean_of_kernels", "kernel_of_mean"}, ToString(o.time_aggregation)));
  o.key_body_frame =
      cfg.GetEnum("key_body_frame", {"root", "world"}, ToString(o.key_body_frame)) == "root"
          ? BodyFrame::kRoot
          : BodyFrame::kWorld;
  o.forward_kinematics = cfg.GetEnum("forward_kinematics", {"missing", "always"},
                                     ToString(o.forward_kinematics)) == "missing"
                             ? ForwardKinematicsMode::kMissing
                             : ForwardKinematicsMode::kAlways;
  if (cfg.Has("key_bodies")) {
    o.key_bodies = cfg.GetStrings("key_bodies");
    if (o.key_bodies.empty()) {
      Fail(
          "{}: key '{}key_bodies': expected a non-empty list of body names (leave the key out "
          "for the 14 tracked bodies)",
          cfg.file(), cfg.prefix().empty() ? "" : cfg.prefix() + ".");
    }
  }
  const Config contact = cfg.Section("contact", /*optional=*/true);
  o.contact_mode = ContactModeFromString(
      contact.GetEnum("mode", {"all_per_frame", "per_contact"}, ToString(o.contact_mode)));
  o.contact_threshold =
      contact.GetDouble("threshold", o.contact_threshold, Range::Between(0.0, 1.0));
  o.contact_slack_frames = static_cast<int>(
      contact.GetInt("slack_frames", o.contact_slack_frames, Range::Between(0, 25)));
  return o;
}

FitnessOptions FitnessOptions::Load(const std::string& path) {
  const Config cfg = Config::Load(path);
  FitnessOptions o = FromConfig(cfg);
  cfg.CheckNoUnknownKeys();
  return o;
}

}  // namespace dart::fitness
