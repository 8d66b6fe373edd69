// Reference clips shared by the tracking tests: the shared demo and a still standing pose.
#pragma once

#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"

namespace dart::tracking::testing {

inline motion::Clip DemoClip() {
  return motion::ReadClip(DART_SHARED_DIR "/data/demos/omomo_sub3_largebox_003_g1.npz");
}

// A reference that stands still in the model's default pose for `frames` frames at 50 fps.
inline motion::Clip StandingClip(int frames) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const Eigen::VectorXd qpos = robot.DefaultQpos();
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, 29);
  for (int t = 0; t < frames; ++t) {
    clip.root_pos.row(t) = qpos.segment<3>(0).transpose();
    clip.root_quat.row(t) = qpos.segment<4>(3).transpose();
    clip.joint_pos.row(t) = qpos.segment<29>(7).transpose();
  }
  return clip;
}

}  // namespace dart::tracking::testing

#include <cmath>
#include <numbers>

#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"

namespace dart::tracking::testing {

// Smooth 0 -> 1 ramp (cosine) over [a, b] seconds.
inline double Ramp(double t, double a, double b) {
  if (t <= a) return 0.0;
  if (t >= b) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - a) / (b - a));
}

// A physically feasible reference made by whole-body IK from the default pose, 50 fps: soles
// held flat where they are (the right one lifted by `right_lift(t)` m), the CoM x-y moved by
// `com_shift(t)` and lowered by `pelvis_drop(t)` m, pelvis upright. Contact columns
// left/right_foot_floor say which sole is on the floor (right: lift below 1 mm).
template <typename ComShift, typename PelvisDrop, typename RightLift>
motion::Clip IkClip(int frames, ComShift com_shift, PelvisDrop pelvis_drop, RightLift right_lift) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const kinematics::WholeBodyIk ik(robot);
  const Eigen::VectorXd q0 = robot.DefaultQpos();
  motion::Clip clip = StandingClip(frames);
  const Eigen::Vector3d com0 = ik.Com(q0);
  const Eigen::Vector3d right0 = ik.SitePosition(q0, "right_foot");
  const Eigen::Quaterniond right_q0 = ik.SiteOrientation(q0, "right_foot");
  const auto left_hold = ik.HoldSitePose(q0, "left_foot", 10.0);
  const kinematics::ClipIkResult solved =
      kinematics::SolveClip(ik, clip, [&](int t, const motion::Clip&, const Eigen::VectorXd&) {
        const double s = t / clip.fps;
        kinematics::IkProblem p;
        p.targets = left_hold;
        p.targets.push_back(kinematics::Target::SitePosition(
            "right_foot", right0 + Eigen::Vector3d(0, 0, right_lift(s)), 10.0));
        p.targets.push_back(kinematics::Target::SiteOrientation("right_foot", right_q0, 10.0));
        const Eigen::Vector2d c = com0.head<2>() + com_shift(s);
        p.targets.push_back(
            kinematics::Target::Com(Eigen::Vector3d(c.x(), c.y(), com0.z() - pelvis_drop(s))));
        p.targets.push_back(
            kinematics::Target::BodyOrientation("pelvis", Eigen::Quaterniond::Identity(), 0.1));
        p.posture_reference = q0;
        return p;
      });
  motion::Clip out = solved.clip;
  out.contact_names = {"left_foot_floor", "right_foot_floor"};
  out.contacts = motion::RowMatrix::Ones(frames, 2);
  for (int t = 0; t < frames; ++t) {
    if (right_lift(t / clip.fps) > 1e-3) out.contacts(t, 1) = 0.0;
  }
  return out;
}

}  // namespace dart::tracking::testing
