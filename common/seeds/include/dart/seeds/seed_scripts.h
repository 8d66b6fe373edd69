// The explicit registry of seed scripts (as the task and tracker registries): one entry per task
// that has a keyframe script, each in its own file (common/seeds/src/scripts/). A new script adds
// one file and one line in the registry; the options reader (goals.<task>, tasks.<task>), `dart
// seeds make|panel` and the pipeline's authored seeds find it there.
//
//   const dart::seeds::SeedScript& s = dart::seeds::FindSeedScript("kick");
//   s.goal_form;  // how configs/seeds writes its default goals
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dart/motion/clip.h"

namespace dart::seeds {

struct ScriptContext;  // the private script interface (src/script.h)
struct Authored;
struct ComPath;
struct SeedOptions;

// How a task's default goals are written (configs/seeds `goals.<task>`: two lists of one length).
enum class GoalForm {
  kPolar,           // distance (m) and angle_deg from the task's seed origin (0 = the x axis)
  kHeightDistance,  // height and distance: the hand-off's own goal axes
};
// The two keys of goals.<task> for a form: {"distance", "angle_deg"} or {"height", "distance"}.
std::pair<const char*, const char*> GoalKeys(GoalForm form);

// A re-solve loop for scripts whose achieved goal depends on the solved motion (the hand-off's
// presenting distance moves with the pelvis): after each solve, Next either accepts the clip or
// changes the context for the next solve.
class GoalCorrection {
 public:
  virtual ~GoalCorrection() = default;
  // True when `clip` (solve number `iteration`, from 0) is close enough to `goal`; otherwise
  // updates `context` for the next solve and returns false.
  virtual bool Next(const motion::Clip& clip, const Eigen::VectorXd& goal,
                    const SeedOptions& options, int iteration, ScriptContext& context) = 0;
};

struct SeedScript {
  std::string task;     // the task it authors (dart/tasks/task_registry.h)
  std::string summary;  // one line: the phases
  GoalForm goal_form = GoalForm::kPolar;
  std::vector<Eigen::Vector2d> default_goals;  // built in, in goal_form; configs/seeds overrides
  // Fills the gait, the channels and the duration; `com` is the gait's CoM path, filled by the
  // caller before the box path is queried.
  void (*author)(const ScriptContext& context, Authored& authored, const ComPath& com) = nullptr;
  // The goal correction of a script that needs one (up to options.goal_iterations solves), or
  // nullptr: one solve.
  std::unique_ptr<GoalCorrection> (*correction)() = nullptr;
};

// Every seed script, in a fixed order: push, kick, handoff, pick_place.
const std::vector<SeedScript>& SeedScriptRegistry();
// The tasks with seed scripts, in the registry's order.
const std::vector<std::string>& SeedTaskNames();
// Throws dart::Error naming the tasks that have scripts (and the nearest one).
const SeedScript& FindSeedScript(const std::string& task);

}  // namespace dart::seeds
