// A task: its goal space and bins, the box it manipulates, the contacts it expects and the
// achieved-goal metric of a rollout (used for goal relabelling). Every task is a small subclass
// over this shared machinery; task_registry.h lists them all and loads configs/tasks/<name>.yaml.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/tasks/bin_grid.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::tasks {

// The simulated box (configs/tasks/*.yaml `box`).
struct BoxSpec {
  Eigen::Vector3d size{0.32, 0.30, 0.30};  // full extent x y z (m); fits the G1's hands
  double mass = 2.0;                       // kg
  double friction = 0.8;                   // sliding friction coefficient
};

// Where seed goals (the paper's demonstrations) lie: per-axis sub-ranges and, optionally, a
// band of distances of the goal's first two axes from `origin`.
struct SeedRange {
  Eigen::VectorXd min, max;  // per axis
  std::optional<Eigen::Vector2d> origin;
  double distance_min = 0.0, distance_max = 0.0;  // used when origin is set

  bool Contains(const Eigen::VectorXd& goal) const;
};

// The part of the goal space a run is meant to cover (the paper's Fig. 4 draws it dashed):
// per-axis sub-ranges of the goal ranges (configs/tasks/*.yaml `target:`, default: the whole
// goal space). Coverage is counted over the bins whose centres lie in it.
struct TargetRegion {
  Eigen::VectorXd min, max;  // per axis

  bool Contains(const Eigen::VectorXd& goal) const;
};

// Everything a task's YAML file holds, validated.
struct TaskSpec {
  std::string name;
  std::string file;  // the YAML it came from ("" when built in code)
  std::vector<GoalAxis> axes;
  OutOfRange out_of_range = OutOfRange::kReject;
  SeedRange seed;
  TargetRegion target;
  std::optional<BoxSpec> box;  // absent for the `none` task
  std::vector<ContactPair> contacts;
  ContactRule contact_rule;
  // `tracker_options:` of the task's YAML: per tracker name, the YAML text of the options its
  // references are tracked with (overrides of the tracker's defaults; a user's tracker config
  // overrides these in turn). dart::tracking::MakeTracker(name, task, ...) applies them.
  std::map<std::string, std::string> tracker_options;
};

// How a task's goal lies on the floor, for conditioning on what remains of it: the first two
// axes are a planar position in the world (push, kick: where the box ends), a planar
// displacement in the heading frame of the clip's first root pose (pick-and-place), or not a
// planar quantity (hand-off, none).
enum class PlanarGoal { kNone, kWorld, kStartHeading };

class Task {
 public:
  explicit Task(TaskSpec spec);
  virtual ~Task() = default;

  const std::string& name() const { return spec_.name; }
  const TaskSpec& spec() const { return spec_; }
  const BinGrid& bins() const { return bins_; }
  int dims() const { return bins_.dims(); }
  bool has_box() const { return spec_.box.has_value(); }

  // The goal a rollout achieved, one value per goal axis (in spec().axes order). The rollout is
  // a clip of what physics did: root and (for box tasks) object trajectories. Throws
  // dart::Error when the clip lacks what the metric needs.
  virtual Eigen::VectorXd AchievedGoal(const motion::Clip& rollout) const = 0;

  // The frame of the goal's first two axes (PlanarGoal above).
  virtual PlanarGoal planar_goal() const { return PlanarGoal::kNone; }

  // When the task's contacts are expected along a reference (contact_pairs.h).
  ContactSchedule ExpectedContacts(const motion::Clip& reference) const;

  // A goal from text, one value per axis separated by commas (e.g. "1.0,-0.5"): every value a
  // finite number inside its axis range. `what` names the text in the dart::Error (a flag).
  Eigen::VectorXd ParseGoal(const std::string& text, const std::string& what) const;

  // A goal drawn uniformly from the seed range (rejection sampling; throws if the range is
  // empty in practice).
  Eigen::VectorXd SampleSeedGoal(std::mt19937_64& rng) const;

 protected:
  // Helpers for AchievedGoal: a clear error for a clip without an object or without frames.
  void RequireObject(const motion::Clip& clip) const;
  void RequireFrames(const motion::Clip& clip) const;

 private:
  TaskSpec spec_;
  BinGrid bins_;
};

// Heading (rad) of a w x y z orientation: the angle of its x axis projected on the floor.
double Yaw(const Eigen::Quaterniond& q);
// A world vector expressed in the heading frame of the clip's first root pose (z kept).
Eigen::Vector3d InStartYawFrame(const motion::Clip& clip, const Eigen::Vector3d& world_vector);

}  // namespace dart::tasks
