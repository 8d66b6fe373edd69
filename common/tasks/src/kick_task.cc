// Kick: the robot kicks the box with a foot. Goal: where the box comes to rest (world x, y),
// the same parameterisation as push with a different contact mode (foot–box).
#include "final_box_task.h"
#include "task_entries.h"

namespace dart::tasks {

TaskEntry KickTask() {
  return {"kick", "kick the box with a foot to a final floor position (world x, y)", FinalBoxAxes(),
          /*has_box=*/true,
          [](TaskSpec spec, const Config&) { return std::make_unique<FinalBoxTask>(spec); }};
}

}  // namespace dart::tasks
