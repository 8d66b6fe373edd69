// The explicit registry of tasks (style.md: one interface, one registry, one test that runs
// them all). A task is loaded from configs/tasks/<name>.yaml:
//
//   auto task = dart::tasks::LoadTask("pick_place");
//   Eigen::VectorXd achieved = task->AchievedGoal(rollout);
//   int64_t bin = task->bins().BinIndex(achieved);
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/tasks/task.h"

namespace dart::tasks {

// What a task is, independent of its YAML: the axes it defines (names, units, meanings; the
// ranges come from the YAML), whether it has a box, and how to build it.
struct TaskEntry {
  std::string name;
  std::string summary;
  std::vector<GoalAxis> axes;  // min/max/resolution here are the defaults
  bool has_box = true;
  // Builds the task from a validated spec; `config` is the task's YAML for task-specific keys.
  std::function<std::unique_ptr<Task>(TaskSpec spec, const Config& config)> make;
};

// Every task, in a fixed order: push, kick, handoff, pick_place, none.
const std::vector<TaskEntry>& TaskRegistry();
std::vector<std::string> TaskNames();
// Throws dart::Error naming the nearest registered task.
const TaskEntry& FindTask(const std::string& name);

// Builds a task from a parsed config (the top of a task YAML, or a section of a pipeline
// config), then checks it for unknown keys. The config's `task` key names the task.
std::unique_ptr<Task> MakeTask(const Config& config);
// Loads a task YAML file; `overrides` are "a.b=value" assignments applied first.
std::unique_ptr<Task> LoadTaskFile(const std::filesystem::path& path,
                                   const std::vector<std::string>& overrides = {});
// Loads configs/tasks/<name>.yaml.
std::unique_ptr<Task> LoadTask(const std::string& name,
                               const std::vector<std::string>& overrides = {});

}  // namespace dart::tasks
