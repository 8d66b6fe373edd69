#include "task_spec.h"

#include "dart/core/error.h"
#include "dart/motion/object_metadata.h"

namespace dart::tasks {
namespace {

std::string KeyOf(const Config& section, const std::string& key) {
  return section.prefix().empty() ? key : section.prefix() + "." + key;
}

// {min, max} of a section, with min < max.
std::pair<double, double> ReadInterval(const Config& section, std::optional<double> lo = {},
                                       std::optional<double> hi = {}) {
  const double min = lo ? section.GetDouble("min", *lo) : section.GetDouble("min");
  const double max = hi ? section.GetDouble("max", *hi) : section.GetDouble("max");
  if (!(min < max)) {
    Fail("{}: key '{}': min ({}) must be less than max ({})", section.file(), section.prefix(), min,
         max);
  }
  return {min, max};
}

}  // namespace

TaskSpec ReadTaskSpec(const TaskEntry& entry, const Config& config) {
  TaskSpec spec;
  spec.name = entry.name;
  spec.file = config.file();

  const Config goal = config.Section("goal");
  spec.out_of_range = goal.GetEnum("out_of_range", {"reject", "clamp"}, "reject") == "clamp"
                          ? OutOfRange::kClamp
                          : OutOfRange::kReject;
  const double resolution = goal.GetDouble("resolution", 0.02, Range::AtLeast(1e-6));
  for (const GoalAxis& defaults : entry.axes) {
    GoalAxis axis = defaults;
    const Config section = goal.Section(axis.name);
    std::tie(axis.min, axis.max) = ReadInterval(section);
    axis.resolution = section.GetDouble("resolution", resolution, Range::AtLeast(1e-6));
    spec.axes.push_back(axis);
  }

  // Seed goals: per-axis sub-ranges (default: the whole axis) and an optional distance band.
  const Config seed = config.Section("seed", /*optional=*/true);
  const int dims = static_cast<int>(spec.axes.size());
  for (const GoalAxis& a : spec.axes) seed.Declare({a.name});  // for nearest-key suggestions
  seed.Declare({"goal_distance", "origin"});
  spec.seed.min.resize(dims);
  spec.seed.max.resize(dims);
  for (int i = 0; i < dims; ++i) {
    const GoalAxis& a = spec.axes[i];
    std::pair<double, double> r{a.min, a.max};
    if (seed.Has(a.name)) r = ReadInterval(seed.Section(a.name), a.min, a.max);
    if (r.first < a.min || r.second > a.max) {
      Fail("{}: key '{}': the seed range [{}, {}] leaves the goal range [{}, {}]", config.file(),
           KeyOf(seed, a.name), r.first, r.second, a.min, a.max);
    }
    spec.seed.min[i] = r.first;
    spec.seed.max[i] = r.second;
  }
  if (seed.Has("goal_distance")) {
    if (dims < 2) {
      Fail("{}: key 'seed.goal_distance' needs a goal space of two axes", config.file());
    }
    std::tie(spec.seed.distance_min, spec.seed.distance_max) =
        ReadInterval(seed.Section("goal_distance"));
    if (spec.seed.distance_min < 0) {
      Fail("{}: key 'seed.goal_distance.min' must be >= 0, got {}", config.file(),
           spec.seed.distance_min);
    }
    const std::vector<double> origin = seed.GetDoubles("origin", 2);
    spec.seed.origin = Eigen::Vector2d(origin[0], origin[1]);
  }

  // The target region: per-axis sub-ranges of the goal space (default: the whole of it).
  const Config target = config.Section("target", /*optional=*/true);
  for (const GoalAxis& a : spec.axes) target.Declare({a.name});
  spec.target.min.resize(dims);
  spec.target.max.resize(dims);
  for (int i = 0; i < dims; ++i) {
    const GoalAxis& a = spec.axes[i];
    std::pair<double, double> r{a.min, a.max};
    if (target.Has(a.name)) r = ReadInterval(target.Section(a.name), a.min, a.max);
    if (r.first < a.min || r.second > a.max) {
      Fail("{}: key '{}': the target range [{}, {}] leaves the goal range [{}, {}]", config.file(),
           KeyOf(target, a.name), r.first, r.second, a.min, a.max);
    }
    spec.target.min[i] = r.first;
    spec.target.max[i] = r.second;
  }

  if (entry.has_box) {
    const Config box = config.Section("box", /*optional=*/true);
    BoxSpec b;
    box.Declare({"size"});
    if (box.Has("size")) {
      const std::vector<double> size =
          box.GetDoubles("size", 3, Range::Between(motion::kMinObjectSize, motion::kMaxObjectSize));
      b.size = Eigen::Vector3d(size[0], size[1], size[2]);
    }
    b.mass = box.GetDouble("mass", b.mass,
                           Range::Between(motion::kMinObjectMass, motion::kMaxObjectMass));
    b.friction =
        box.GetDouble("friction", b.friction,
                      Range::Between(motion::kMinObjectFriction, motion::kMaxObjectFriction));
    spec.box = b;

    const Config contacts = config.Section("contacts", /*optional=*/true);
    spec.contact_rule.distance =
        contacts.GetDouble("distance", spec.contact_rule.distance, Range::Between(0.0, 1.0));
    spec.contact_rule.airborne_margin = contacts.GetDouble(
        "airborne_margin", spec.contact_rule.airborne_margin, Range::Between(0.0, 2.0));
    contacts.Declare({"pairs"});
    if (contacts.Has("pairs")) {
      std::vector<std::string> robot_names;
      for (const auto& cb : ContactBodies()) robot_names.push_back(cb.name);
      for (const Config& p : contacts.Sections("pairs")) {
        ContactPair pair;
        pair.robot = p.GetEnum("robot", robot_names);
        pair.object = p.GetEnum("object", {kBoxBody}, kBoxBody);
        pair.phase = p.GetEnum("phase", {"near", "airborne"}, "near") == "airborne"
                         ? ContactPhase::kAirborne
                         : ContactPhase::kNear;
        spec.contacts.push_back(pair);
      }
    }
  }

  // Per-tracker options for this task's references (tracker name -> YAML of option overrides);
  // dart::tracking::MakeTracker(name, task, ...) checks the names and keys.
  const Config trackers = config.Section("tracker_options", /*optional=*/true);
  for (const std::string& tracker : trackers.Keys()) {
    trackers.Section(tracker);  // a mapping, or a clear error now
    spec.tracker_options.emplace(tracker, trackers.SubtreeText(tracker));
  }
  return spec;
}

}  // namespace dart::tasks
