// Evaluation of one reference: build the task's scene (its box, overridable), run a tracker on
// the reference, then score the rollout with the fitness product and relabel it with the goal it
// actually reached. This is what `dart eval` runs and what evaluator workers will run per job.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dart/fitness/fitness_function.h"
#include "dart/motion/object_metadata.h"
#include "dart/tasks/task.h"
#include "dart/tracking/rollout.h"

namespace dart::tracking {

// The box of a rollout, in order of precedence: explicit overrides, the reference clip's
// metadata (object_size "x y z", object_mass, object_friction), the task's config.
// Each value is range-checked (dart/motion/object_metadata.h) when the box is resolved.
using BoxOverrides = motion::ObjectProperties;

tasks::BoxSpec ResolveBox(const tasks::Task& task, const motion::Clip& reference,
                          const BoxOverrides& overrides);
// The scene of a rollout with `box` (none: no box), and of a rollout of `reference` for `task`
// (its box by ResolveBox when the task has one).
sim::SceneOptions BoxSceneOptions(const std::optional<tasks::BoxSpec>& box);
sim::SceneOptions TaskSceneOptions(const tasks::Task& task, const motion::Clip& reference,
                                   const BoxOverrides& overrides = {});
// Writes the box into clip metadata (object_size, object_mass, object_friction).
void StoreBox(const tasks::BoxSpec& box, motion::Clip& clip);

struct EvalOptions {
  RolloutOptions rollout;
  BoxOverrides box;
  bool progress = false;  // a progress bar on stderr
};

// How far the rollout was from the reference it tracked, frame by frame (rollout frame i against
// reference frame start + i): pelvis position (m), joint angles (rad, |error| averaged over joints
// and frames / the largest), hand collision-geom centres (m, both hands) and the box centre (m).
struct TrackingErrors {
  int frames = 0;
  double pelvis_mean = 0, pelvis_max = 0;
  double joint_mean = 0, joint_max = 0;
  double hand_mean = 0, hand_max = 0;
  bool has_box = false;
  double box_mean = 0, box_max = 0;
  Eigen::Vector3d box_final = Eigen::Vector3d::Zero();            // rollout, last frame
  Eigen::Vector3d box_reference_final = Eigen::Vector3d::Zero();  // reference, same frame
  double box_final_error = 0;                                     // m
  double box_max_lift = 0;  // m, highest box centre above its start height in the rollout
  nlohmann::json ToJson() const;
};

// Errors of `rollout` (from RunRollout, starting at `start_frame`) against `reference`, with the
// scene's model for the hands. Throws dart::Error for clips of the wrong shape.
TrackingErrors ComputeTrackingErrors(const sim::Scene& scene, const motion::Clip& reference,
                                     const motion::Clip& rollout, int start_frame);

struct EvalReport {
  std::string task;
  std::string tracker;
  std::optional<tasks::BoxSpec> box;
  RolloutResult rollout;
  fitness::FitnessResult fitness;
  Eigen::VectorXd achieved_goal;  // task axes order; empty when the rollout could not say
  std::string achieved_goal_error;
  nlohmann::json tracker_diagnostics;  // Tracker::Diagnostics() after the rollout
  TrackingErrors errors;
  nlohmann::json ToJson() const;
};

// Throws dart::Error for a reference that does not fit the task (no object for a box task,
// wrong frame rate, ...). Physics failures are reported, not thrown.
EvalReport EvaluateReference(const tasks::Task& task, Tracker& tracker,
                             const motion::Clip& reference, const fitness::FitnessFunction& fit,
                             const EvalOptions& options = {});

}  // namespace dart::tracking
