// Whole-body IK over a clip: every frame is re-solved against targets built from the reference
// frame (e.g. feet kept at their stance poses while the pelvis follows a new path), warm-started
// from the previous frame's solution, with the reference frame as the posture regulariser. The
// result is a new clip: root and joints replaced, the object and contacts untouched, body states
// recomputed by forward kinematics when the reference had them.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/clip.h"

namespace dart::kinematics {

// The qpos (size nq) of a clip frame: root position, root quaternion (w x y z), 29 joints.
Eigen::VectorXd ClipFrameQpos(const robot::RobotModel& robot, const motion::Clip& clip, int t);
// Writes a qpos into frame t of a clip (root and joints).
void SetClipFrame(const robot::RobotModel& robot, const Eigen::VectorXd& qpos, motion::Clip& clip,
                  int t);

// Builds the IK problem of frame t; `reference_qpos` is the reference clip's qpos at t. The
// posture reference left empty means the reference frame.
using FrameProblemFn = std::function<IkProblem(int t, const motion::Clip& reference,
                                               const Eigen::VectorXd& reference_qpos)>;

struct ClipIkResult {
  motion::Clip clip;
  std::vector<IkResult> frames;  // per frame
  int failed_frames = 0;         // frames that did not converge
  double max_residual = 0.0;     // over all frames and targets
  // "frame 12: left_foot position 0.0031 m (tolerance 0.0001), ..." for each failed frame (at
  // most `limit` lines).
  std::string FailureReport(int limit = 10) const;
};

// Solves every frame. Does not throw for non-converging frames (see failed_frames); throws
// dart::Error for an empty clip or a target naming an unknown body or site.
ClipIkResult SolveClip(const WholeBodyIk& ik, const motion::Clip& reference,
                       const FrameProblemFn& problem);

}  // namespace dart::kinematics
