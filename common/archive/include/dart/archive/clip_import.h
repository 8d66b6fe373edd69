// Clips into and out of an archive: the records of seed clips (`dart archive add`) and elites
// written back as npz clips (`dart archive export`) that dart eval, dart render and dart
// generator train read.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/motion/clip.h"
#include "dart/tasks/task.h"

namespace dart::archive {

// A job id from the clip's content: "<prefix>:<task>:<16 hex digits>", so that adding the same
// clip twice is the same job (and changes nothing).
std::string ClipJobId(const std::string& prefix, const std::string& task, const motion::Clip& clip);

// The goal a clip was made for, from its metadata "goal" ("(x, y)" as dart seeds and dart
// generate write it); empty when absent or not numbers.
std::vector<double> MetadataGoal(const motion::Clip& clip);

// The record of a clip imported as dynamically feasible (Algorithm 1's DF branch: the clip is
// its own rollout): achieved goal from the clip itself (Task::AchievedGoal), not scored. The
// caller applies the elite rule. Throws dart::Error when the task cannot compute the goal.
ResultRecord ImportedRecord(const tasks::Task& task, const motion::Clip& clip);

struct ExportedElite {
  int64_t elite_id = -1;
  std::filesystem::path rollout, reference;  // reference empty unless asked for
};

// Writes every elite of `filter` as DIR/<task>_e<id>.npz: the rollout with body poses by forward
// kinematics on `model` and metadata task, goal (achieved), requested_goal, fitness, source,
// generation, iteration, job_id, bin, elite_id; with `with_reference` also
// <task>_e<id>_reference.npz. Creates DIR.
std::vector<ExportedElite> ExportElites(const Archive& archive, const EliteFilter& filter,
                                        const std::filesystem::path& dir, bool with_reference,
                                        const mjModel* model);

}  // namespace dart::archive
