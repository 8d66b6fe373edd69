// Tracker: what turns a kinematic reference into joint commands, one control step (50 Hz) at a
// time. Every tracker (PD playback today; whole-body control and the PPO policy later) has the
// same two calls, so the rollout engine, `dart eval` and the evaluator service never care which
// one runs. The registry below lists every implementation explicitly (style.md).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/motion/clip.h"
#include "dart/sim/pd_control.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task.h"

namespace dart::tracking {

class Tracker {
 public:
  virtual ~Tracker() = default;
  virtual std::string name() const = 0;

  // Starts tracking `reference` from frame `start_frame`. The scene holds the reference's start
  // state (the rollout sets it again from StartReference() afterwards when that is not null).
  // The reference's frame rate equals the scene's control rate (the rollout checks).
  virtual void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) = 0;

  // The command held during the control step that moves the robot from reference frame
  // `frame` - 1 towards `frame` (so its targets are those of `frame`), given the current state:
  // per joint q, dq, tau, kp, kd (the unitree LowCmd fields).
  virtual sim::PdCommand Act(const sim::Scene& scene, int frame) = 0;

  // After Reset: the clip whose start frame the rollout starts the physics from, when the
  // tracker corrected the reference (the wbc tracker's filtered clip: soles flat on the floor);
  // null: the reference as given. Scoring always uses the reference as given.
  virtual const motion::Clip* StartReference() const { return nullptr; }

  // What the tracker saw during the last rollout (e.g. contact-force residuals), for reports;
  // an empty object when it has nothing to say.
  virtual nlohmann::json Diagnostics() const { return nlohmann::json::object(); }
};

// The names of every registered tracker, in registry order.
std::vector<std::string> TrackerNames();

// Builds the tracker `name` from its configuration section (an empty section gives its
// defaults; unknown keys are reported). Throws dart::Error naming the nearest registered name.
std::unique_ptr<Tracker> MakeTracker(const std::string& name, const Config& config);
std::unique_ptr<Tracker> MakeTracker(const std::string& name);
// The tracker `name` as `task`'s references are tracked: the task's `tracker_options` for that
// tracker (configs/tasks/<task>.yaml, e.g. the pushes' measured hand forces) over its defaults,
// then `overrides` (a user's --tracker-config) over those. Throws dart::Error for a task whose
// tracker_options name a tracker that is not registered, or for a bad key of either layer.
std::unique_ptr<Tracker> MakeTracker(const std::string& name, const tasks::Task& task,
                                     const std::optional<Config>& overrides = std::nullopt);
// The options that MakeTracker(name, task, overrides) builds with (for reports and jobs).
Config TaskTrackerConfig(const std::string& name, const tasks::Task& task,
                         const std::optional<Config>& overrides = std::nullopt);

}  // namespace dart::tracking
