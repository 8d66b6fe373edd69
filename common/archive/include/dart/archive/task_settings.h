// What an archive records about each of its tasks, so that a report can be rebuilt from the
// archive alone: the goal grid (axes, ranges, resolution, out-of-range policy), the target
// region, the curriculum options and tau_f in force when the task's first result was written
// (meta key "task:<name>", JSON).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dart/archive/archive.h"
#include "dart/curriculum/curriculum_options.h"
#include "dart/tasks/bin_grid.h"
#include "dart/tasks/task.h"

namespace dart::archive {

struct TaskSettings {
  std::string task;
  std::vector<tasks::GoalAxis> axes;
  tasks::OutOfRange out_of_range = tasks::OutOfRange::kReject;
  tasks::TargetRegion target;
  curriculum::CurriculumOptions curriculum;
  double tau_f = 0.5;

  static TaskSettings FromTask(const tasks::Task& task, const curriculum::CurriculumOptions& c,
                               double tau_f);
  tasks::BinGrid Grid() const { return tasks::BinGrid(task, axes, out_of_range); }
  nlohmann::json ToJson() const;
  // Throws dart::Error naming the missing or mistyped key.
  static TaskSettings FromJson(const nlohmann::json& j);
  // Same goal grid and target (what binning depends on).
  bool SameGrid(const TaskSettings& other) const;
};

std::optional<TaskSettings> LoadTaskSettings(const Archive& archive, const std::string& task);
// Stores the settings unless the archive has them already; throws dart::Error when it has
// settings for the task with another goal grid (a run's bins cannot change under it).
void StoreTaskSettings(Archive& archive, const TaskSettings& settings);

}  // namespace dart::archive
