// Left-right mirroring of a clip: the reflection of the world in the x-z plane (y -> -y). The G1
// is symmetric about its sagittal plane, so the mirrored clip is a motion of the same robot: the
// root and the object are reflected (positions y -> -y, orientations R -> S R S with
// S = diag(1, -1, 1): quaternion (w, x, y, z) -> (w, -x, y, -z)), the left and right joints swap
// and every roll and yaw joint (legs, waist, arms) changes sign, pitch joints, knees and elbows
// keep theirs. A goal in a start-heading frame (pick_place's displacement) mirrors to (x, -y).
#pragma once

#include <array>

#include "dart/motion/clip.h"

namespace dart::motion {

// For each joint of kG1JointNames: the index of its mirror image and the sign it takes.
struct JointMirror {
  int index = 0;
  double sign = 1.0;
};
const std::array<JointMirror, 29>& G1JointMirror();

// The mirrored clip: root, joints, object; contact columns renamed left <-> right; body states
// dropped (recompute them with ComputeForwardKinematics); metadata kept but `goal` (which no
// longer holds), and `mirrored` toggled between "1" and absent. Mirroring twice gives the clip
// back (up to the dropped body states and goal).
Clip MirrorClip(const Clip& clip);

}  // namespace dart::motion
