#include "dart/kinematics/clip_ik.h"

#include <fmt/format.h>

#include <algorithm>

#include "dart/core/error.h"
#include "dart/motion/forward_kinematics.h"

namespace dart::kinematics {

Eigen::VectorXd ClipFrameQpos(const robot::RobotModel& robot, const motion::Clip& clip, int t) {
  const mjModel* m = robot.model();
  Eigen::VectorXd q = robot.DefaultQpos();
  const int base = robot.BaseQposAdr();
  for (int k = 0; k < 3; ++k) q[base + k] = clip.root_pos(t, k);
  for (int k = 0; k < 4; ++k) q[base + 3 + k] = clip.root_quat(t, k);
  for (const robot::JointInfo& j : robot.joints()) q[j.qpos_adr] = clip.joint_pos(t, j.index);
  mj_normalizeQuat(m, q.data());
  return q;
}

void SetClipFrame(const robot::RobotModel& robot, const Eigen::VectorXd& qpos, motion::Clip& clip,
                  int t) {
  const int base = robot.BaseQposAdr();
  for (int k = 0; k < 3; ++k) clip.root_pos(t, k) = qpos[base + k];
  for (int k = 0; k < 4; ++k) clip.root_quat(t, k) = qpos[base + 3 + k];
  for (const robot::JointInfo& j : robot.joints()) clip.joint_pos(t, j.index) = qpos[j.qpos_adr];
}

std::string ClipIkResult::FailureReport(int limit) const {
  std::string out;
  int shown = 0;
  for (size_t t = 0; t < frames.size(); ++t) {
    if (frames[t].converged) continue;
    if (shown++ == limit) {
      out += fmt::format("... and {} more frames\n", failed_frames - limit);
      break;
    }
    out += fmt::format("frame {}: {}\n", t, FormatResiduals(frames[t]));
  }
  return out;
}

ClipIkResult SolveClip(const WholeBodyIk& ik, const motion::Clip& reference,
                       const FrameProblemFn& problem) {
  const robot::RobotModel& robot = ik.robot();
  if (reference.frames() == 0) Fail("IK over a clip: the clip has no frames");
  ClipIkResult out;
  out.clip = reference;
  Eigen::VectorXd warm;
  for (int t = 0; t < reference.frames(); ++t) {
    const Eigen::VectorXd ref_q = ClipFrameQpos(robot, reference, t);
    IkProblem p = problem(t, reference, ref_q);
    if (p.posture_reference.size() == 0) p.posture_reference = ref_q;
    IkResult r = ik.Solve(p, t == 0 ? ref_q : warm);
    warm = r.qpos;
    SetClipFrame(robot, r.qpos, out.clip, t);
    if (!r.converged) ++out.failed_frames;
    out.max_residual = std::max(out.max_residual, r.MaxResidual());
    out.frames.push_back(std::move(r));
  }
  if (reference.has_bodies()) {
    motion::ComputeForwardKinematics(robot.model(), out.clip);
  } else {
    out.clip.body_names.clear();
  }
  return out;
}

}  // namespace dart::kinematics
