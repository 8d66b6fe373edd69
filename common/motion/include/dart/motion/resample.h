// Resampling a clip to another frame rate, and the import pipeline (read, cut, resample, FK)
// behind `dart import`.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <optional>

#include "dart/motion/clip.h"

namespace dart::motion {

// Samples the clip at t = k / fps for k = 0.. while t <= duration() (never extrapolates).
// Positions, joints and velocities are interpolated linearly, quaternions by shortest-path slerp,
// contact flags by nearest frame. Returns the clip unchanged when fps equals clip.fps.
Clip Resample(const Clip& clip, double fps);

struct ImportOptions {
  double fps_in = 0;    // > 0: overrides the file's rate (CSV default 30)
  double fps_out = 50;  // target rate
  // Either a time window [start_s, end_s) or a frame window [first_frame, last_frame) of the
  // input (half-open, like Python slices); unset ends mean the clip's ends.
  std::optional<double> start_s, end_s;
  std::optional<int> first_frame, last_frame;
};

// Reads `path` (.npz or .csv), cuts the window, resamples to fps_out and, when `fk_model` is not
// null, fills body poses and velocities by forward kinematics. A window of input frames [a, b)
// yields the output frames with t < (b - a) / fps_in: 300 frames at 30 fps give 500 at 50 fps,
// interpolated with frame b when the input has it.
Clip ImportClip(const std::filesystem::path& path, const ImportOptions& options,
                const mjModel* fk_model = nullptr);

}  // namespace dart::motion
