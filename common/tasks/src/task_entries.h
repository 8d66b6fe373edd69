// The registry's entries, one per task file (private to the library).
#pragma once

#include "dart/tasks/task_registry.h"

namespace dart::tasks {

TaskEntry PushTask();
TaskEntry KickTask();
TaskEntry HandoffTask();
TaskEntry PickPlaceTask();
TaskEntry NoneTask();

}  // namespace dart::tasks
