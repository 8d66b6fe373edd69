#include "dart/tracking/playback_tracker.h"

#include <algorithm>

#include "dart/motion/finite_difference.h"

namespace dart::tracking {

PlaybackOptions PlaybackOptions::FromConfig(const Config& section) {
  PlaybackOptions options;
  options.kp_scale = section.GetDouble("kp_scale", options.kp_scale, Range::Between(0, 100));
  options.kd_scale = section.GetDouble("kd_scale", options.kd_scale, Range::Between(0, 1.5));
  section.CheckNoUnknownKeys();
  return options;
}

void PlaybackTracker::Reset(const motion::Clip& reference, int /*start_frame*/,
                            const sim::Scene& scene) {
  q_ref_ = reference.joint_pos;
  dq_ref_ = motion::Differentiate(reference.joint_pos, reference.fps);
  const robot::JointTable& joints = scene.joints();
  for (int j = 0; j < sim::kNumJoints; ++j) {
    kp_[j] = joints[j].kp * options_.kp_scale;
    kd_[j] = joints[j].kd * options_.kd_scale;
  }
}

sim::PdCommand PlaybackTracker::Act(const sim::Scene& /*scene*/, int frame) {
  const int t = std::clamp(frame, 0, static_cast<int>(q_ref_.rows()) - 1);
  sim::PdCommand cmd;
  cmd.q = q_ref_.row(t).transpose();
  cmd.dq = dq_ref_.row(t).transpose();
  cmd.kp = kp_;
  cmd.kd = kd_;
  return cmd;
}

}  // namespace dart::tracking
