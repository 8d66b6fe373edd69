// Temporal low-pass filter of a clip: a Gaussian of `sigma_frames` frames (edges clamped) over
// the root position, root orientation (quaternions averaged componentwise on one hemisphere and
// renormalised), joints and object pose. Used on generated clips, whose frame-to-frame jitter
// the trackers cannot follow (docs/generator.md "A generator on a CPU").
#pragma once

#include "dart/motion/clip.h"

namespace dart::motion {

// The smoothed clip: contacts and metadata kept, body states dropped (recompute them with
// ComputeForwardKinematics). sigma_frames <= 0 returns the clip unchanged.
Clip SmoothClip(const Clip& clip, double sigma_frames);

}  // namespace dart::motion
