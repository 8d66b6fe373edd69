// PlaybackTracker: PD to the reference joints (q* = reference angles, dq* = their central
// differences, no feed-forward) with the joint table's gains, kp times `kp_scale` and kd times
// `kd_scale`. The damping is applied explicitly at every physics step, so kd dt over a joint's
// effective inertia must stay below about 2: the table's kd is at 1.26 on the ankles, which is
// why the two scales are separate (docs/robot.md). The baseline
// every other tracker is measured against; with the real gains it falls within seconds on
// kinematic references (facts.md), which is the point of having better trackers.
#pragma once

#include "dart/motion/clip.h"
#include "dart/tracking/tracker.h"

namespace dart::tracking {

struct PlaybackOptions {
  double kp_scale = 1.0;  // multiplies kp of the joint table
  double kd_scale = 1.0;  // multiplies kd of the joint table
  static PlaybackOptions FromConfig(const Config& section);
};

class PlaybackTracker : public Tracker {
 public:
  explicit PlaybackTracker(PlaybackOptions options = {}) : options_(options) {}
  std::string name() const override { return "playback"; }
  void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) override;
  sim::PdCommand Act(const sim::Scene& scene, int frame) override;

 private:
  PlaybackOptions options_;
  motion::RowMatrix q_ref_;   // T x 29
  motion::RowMatrix dq_ref_;  // T x 29
  sim::JointVector kp_ = sim::JointVector::Zero();
  sim::JointVector kd_ = sim::JointVector::Zero();
};

}  // namespace dart::tracking
