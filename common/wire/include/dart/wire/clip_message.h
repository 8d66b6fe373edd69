// motion::Clip <-> dart::msg::MotionClip (idl/dart/motion.idl), the one conversion every service
// uses for references and rollouts on the wire.
//
// Sent: fps, root position and orientation, joint angles, the object's pose, contact flags with
// their names, metadata (as a JSON object of strings). Not sent: body poses and velocities, which
// receivers recompute (motion::ComputeForwardKinematics). Values travel as float32, so a clip
// whose values are float32 comes back unchanged (up to the normalisation of its quaternions).
#pragma once

#include <string>

#include "dart/motion/clip.h"
#include "motion.h"

namespace dart::wire {

dart::msg::MotionClip ToMessage(const motion::Clip& clip);

// Checks that every array has the size its header claims (before allocating), then the clip
// itself (motion::ValidateClip: frame rate, limits, finiteness, unit quaternions, the object's
// metadata). Throws dart::Error naming `source` (e.g. "job run/g0/i1/c3 clip").
motion::Clip FromMessage(const dart::msg::MotionClip& message, const std::string& source);

}  // namespace dart::wire
