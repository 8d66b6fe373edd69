#include "dart/tasks/task_registry.h"

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "task_entries.h"
#include "task_spec.h"

namespace dart::tasks {

const std::vector<TaskEntry>& TaskRegistry() {
  // The explicit list: a new task adds one line here and one configs/tasks/<name>.yaml.
  static const std::vector<TaskEntry> kTasks = {
      PushTask(), KickTask(), HandoffTask(), PickPlaceTask(), NoneTask(),
  };
  return kTasks;
}

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
  for (const auto& e : TaskRegistry()) names.push_back(e.name);
  return names;
}

const TaskEntry& FindTask(const std::string& name) {
  for (const auto& e : TaskRegistry()) {
    if (e.name == name) return e;
  }
  const std::string near = NearestName(name, TaskNames());
  Fail("unknown task '{}'{}; the tasks are {}", name,
       near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near),
       fmt::join(TaskNames(), ", "));
}

std::unique_ptr<Task> MakeTask(const Config& config) {
  const TaskEntry& entry = FindTask(config.GetEnum("task", TaskNames()));
  TaskSpec spec = ReadTaskSpec(entry, config);
  std::unique_ptr<Task> task = entry.make(std::move(spec), config);
  config.CheckNoUnknownKeys();
  return task;
}

std::unique_ptr<Task> LoadTaskFile(const std::filesystem::path& path,
                                   const std::vector<std::string>& overrides) {
  Config config = Config::Load(path.string());
  for (const auto& o : overrides) config.ApplyOverride(o);
  return MakeTask(config);
}

std::unique_ptr<Task> LoadTask(const std::string& name, const std::vector<std::string>& overrides) {
  const TaskEntry& entry = FindTask(name);
  return LoadTaskFile(ConfigPath("tasks/" + entry.name + ".yaml"), overrides);
}

}  // namespace dart::tasks
