// A contact clean-up of a kinematic clip (generated clips hover and sink: docs/generator.md "A
// generator on a CPU"): every frame's root is moved vertically so that the lower of the two
// soles (the robot's `left_foot` / `right_foot` sites) is on the floor, which removes flight
// frames and foot penetration of a walking or standing clip (one foot always down). The box
// follows the shift while it is lifted (blended in over `lift_margin` above its start height, so
// a box resting on the floor stays put) and is then kept at or above the floor. Stance feet are
// not pinned here: the wbc tracker's dynamics filter holds stance soles in place (docs/filter.md),
// which it can once the soles are down.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "dart/motion/clip.h"

namespace dart::motion {

struct GroundOptions {
  double floor = 0.0;         // m, floor height
  double lift_margin = 0.03;  // m above the box's start height over which it takes the shift
};

struct GroundReport {
  double max_raise = 0.0;  // m, the largest upward root shift (a sole below the floor)
  double max_lower = 0.0;  // m, the largest downward shift (both soles above it)
  double mean_abs_shift = 0.0;
  double max_box_raise = 0.0;  // m, the box lifted out of the floor
};

struct GroundResult {
  Clip clip;
  GroundReport report;
};

// Throws dart::Error when the model lacks the sole sites, a free joint or a G1 joint. Body
// states are dropped (recompute them with ComputeForwardKinematics); everything else is kept.
// The box's size comes from the clip's object_size metadata, else `default_box_height`.
GroundResult GroundClip(const mjModel* model, const Clip& clip, const GroundOptions& options = {},
                        double default_box_height = 0.30);

}  // namespace dart::motion
