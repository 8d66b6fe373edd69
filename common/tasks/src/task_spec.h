// Reading a TaskSpec from a task's YAML (private to the library).
#pragma once

#include "dart/core/config.h"
#include "dart/tasks/task_registry.h"

namespace dart::tasks {

// Reads goal, seed, box and contacts for `entry` from `config`; every range is checked
// (min < max, resolution > 0). Does not check for unknown keys (the task's own keys come after).
TaskSpec ReadTaskSpec(const TaskEntry& entry, const Config& config);

}  // namespace dart::tasks
