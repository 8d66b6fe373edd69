// The rollout engine: runs a Tracker on a reference in the scene, one control step per reference
// frame, and records what the robot and the box actually did as a rollout Clip (same frame rate,
// with per-frame contact flags). It stops at the end of the reference, on a fall (judged against
// the reference, sim/fall_detector.h) or on a simulation error (NaN, explosion), which it reports
// and never throws. Scoring (fitness, achieved goal) happens on the result.
#pragma once

#include <string>
#include <vector>

#include "dart/core/progress.h"
#include "dart/motion/clip.h"
#include "dart/sim/fall_detector.h"
#include "dart/sim/scene.h"
#include "dart/tracking/tracker.h"

namespace dart::tracking {

// Contact flag columns of a rollout clip (Clip::contact_names), 1 = at least one contact point.
inline const std::vector<std::string>& RolloutContactNames() {
  static const std::vector<std::string> names = {
      "left_hand_box",   "right_hand_box",   "left_foot_box", "right_foot_box",
      "left_foot_floor", "right_foot_floor", "non_foot_floor"};
  return names;
}

struct RolloutOptions {
  int start_frame = 0;
  int max_frames = 0;  // > 0: stop after this many reference frames
  sim::FallThresholds fall;
  bool stop_on_fall = true;
};

struct RolloutResult {
  motion::Clip rollout;  // frames start_frame .. start_frame + frames - 1 of the reference
  int start_frame = 0;
  int frames = 0;               // recorded frames (the start state included)
  int reference_frames = 0;     // frames the rollout was asked to track
  double tracked_duration = 0;  // s, (frames - 1) / fps
  bool completed = false;       // reached the last frame without fall or error
  bool fell = false;
  std::string reason;         // why it ended early ("" when completed)
  sim::SimStatus sim_status;  // the simulation error, if that is what ended it
  int max_saturated = 0;      // most joints at their torque limit in any physics step
  double wall_s = 0;          // wall-clock time of the rollout
};

// Throws dart::Error when the reference does not fit the scene (frame rate other than the
// control rate, no frames, a start frame out of range); everything that happens in physics is
// reported in the result.
RolloutResult RunRollout(sim::Scene& scene, Tracker& tracker, const motion::Clip& reference,
                         const RolloutOptions& options = {}, Progress* progress = nullptr);

}  // namespace dart::tracking
