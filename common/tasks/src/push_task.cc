// Push: the robot pushes the box across the floor with both hands, no grasp. Goal: where the
// box comes to rest (world x, y). Contacts: hands–box whenever the reference brings a hand to
// the box.
#include "final_box_task.h"
#include "task_entries.h"

namespace dart::tasks {

TaskEntry PushTask() {
  return {"push", "push the box with the hands to a final floor position (world x, y)",
          FinalBoxAxes(), /*has_box=*/true,
          [](TaskSpec spec, const Config&) { return std::make_unique<FinalBoxTask>(spec); }};
}

}  // namespace dart::tasks
