// What the deploy streams: the joint angles of a clip (any npz clip, or an elite of a run's
// archive) sampled at the loop's rate. Between two frames q is interpolated linearly and dq
// (the frames' central differences, as the playback tracker uses) too, so a 50 fps clip becomes
// a smooth 500 Hz target. Targets are clamped into the joints' soft limits.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dart/deploy/low_cmd.h"
#include "dart/motion/clip.h"
#include "dart/robot/joint_table.h"

namespace dart::deploy {

class JointReference {
 public:
  // Throws dart::Error for a clip without frames or with other than 29 joints; joints beyond
  // [lower + margin, upper - margin] are clamped (clamped_frames() counts the frames).
  JointReference(const motion::Clip& clip, const robot::JointTable& joints, double target_margin);

  double duration() const { return duration_; }  // s, (frames - 1) / fps
  int frames() const { return frames_; }
  int clamped_frames() const { return clamped_frames_; }
  // q and dq at time t (clamped to [0, duration]); no allocation.
  void Sample(double t, MotorArray& q, MotorArray& dq) const;
  void First(MotorArray& q) const;

 private:
  double fps_ = 50.0, duration_ = 0.0;
  int frames_ = 0, clamped_frames_ = 0;
  std::vector<MotorArray> q_, dq_;
};

// Where the clip comes from: a clip file (.npz, .csv) or a run folder (its archive.sqlite) with
// an elite id or a goal (the best elite of the bin nearest the goal: the highest fitness among
// the elites whose achieved goal is nearest).
struct ClipSource {
  std::filesystem::path path;
  std::optional<int64_t> elite;
  std::vector<double> goal;  // empty: none
  std::string task;          // restricts --goal to one task ("" = any)
};

struct LoadedClip {
  motion::Clip clip;
  std::string description;  // "clip x.npz", "elite 12 of runs/a (task kick, fitness 0.61)"
};

// Throws dart::Error naming the file, the elite or the goal when nothing fits. An elite streams
// its reference (what the tracker was asked to follow), or its rollout when it has none.
LoadedClip LoadClipSource(const ClipSource& source);

}  // namespace dart::deploy
