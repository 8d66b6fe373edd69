// Hand-off: the robot presents the box to a person at a target height and distance. Goal at
// the hand-off moment: [box centre height above the floor, horizontal distance from the root
// (pelvis) to the box centre]. The moment (YAML `handoff.moment`) is the rollout's last frame
// (`end`, the default: the clip ends while the box is presented) or the last frame where the
// rollout's contact flags show a hand on the box (`release`; needs columns such as
// "left_hand_box", and falls back to the last frame when no hand ever touches the box).
#include <algorithm>

#include "dart/core/error.h"
#include "task_entries.h"

namespace dart::tasks {
namespace {

class HandoffTaskImpl : public Task {
 public:
  HandoffTaskImpl(TaskSpec spec, bool at_release)
      : Task(std::move(spec)), at_release_(at_release) {}

  Eigen::VectorXd AchievedGoal(const motion::Clip& rollout) const override {
    RequireObject(rollout);
    const int t = at_release_ ? ReleaseFrame(rollout) : rollout.frames() - 1;
    const Eigen::Vector3d box = rollout.ObjectPos(t);
    const Eigen::Vector3d root = rollout.RootPos(t);
    return Eigen::Vector2d(box.z(), (box - root).head<2>().norm());
  }

 private:
  int ReleaseFrame(const motion::Clip& rollout) const {
    std::vector<int> cols;
    for (const ContactPair& pair : spec().contacts) {
      const auto& names = rollout.contact_names;
      const auto it = std::find(names.begin(), names.end(), pair.Label());
      if (it != names.end()) cols.push_back(static_cast<int>(it - names.begin()));
    }
    if (cols.empty()) {
      Fail(
          "task {}: handoff.moment is 'release' but the rollout has no hand-box contact "
          "columns (e.g. left_hand_box)",
          name());
    }
    for (int t = rollout.frames() - 1; t >= 0; --t) {
      for (int c : cols) {
        if (rollout.contacts(t, c) > 0.5) return t;
      }
    }
    return rollout.frames() - 1;
  }

  bool at_release_;
};

}  // namespace

TaskEntry HandoffTask() {
  return {"handoff",
          "present the box at a height and a horizontal distance from the robot",
          {{"height", "m", "box centre height at the hand-off moment", 0.7, 1.3, 0.02},
           {"distance", "m", "horizontal root-to-box distance at the hand-off moment", 0.25, 0.55,
            0.02}},
          /*has_box=*/true,
          [](TaskSpec spec, const Config& config) {
            const Config handoff = config.Section("handoff", /*optional=*/true);
            const bool release = handoff.GetEnum("moment", {"end", "release"}, "end") == "release";
            return std::make_unique<HandoffTaskImpl>(std::move(spec), release);
          }};
}

}  // namespace dart::tasks
