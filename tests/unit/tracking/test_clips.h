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

#include "dart/balance/preview_controller.h"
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

// Stepping in place, dynamically feasible by construction: the ZMP reference moves to the sole
// that stays down (double support `ds` s, single support `ss` s, `steps` steps, right foot
// first, `lift` m of foot clearance), ZMP preview control gives the CoM path, whole-body IK the
// joints. Contact columns as IkClip.
inline motion::Clip SteppingClip(int steps, double ds = 0.2, double ss = 0.5, double lift = 0.05) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const kinematics::WholeBodyIk ik(robot);
  const Eigen::VectorXd q0 = robot.DefaultQpos();
  const Eigen::Vector3d com0 = ik.Com(q0);
  const Eigen::Vector3d left0 = ik.SitePosition(q0, "left_foot");
  const Eigen::Vector3d right0 = ik.SitePosition(q0, "right_foot");
  const double lead = 1.0, tail = 1.0;  // s standing before and after
  const double period = ds + ss;
  const int frames = static_cast<int>((lead + steps * period + ds + tail) * 50.0);
  // Per frame: which foot swings (0 none, 1 right, 2 left) and the swing phase.
  std::vector<int> swing(static_cast<size_t>(frames), 0);
  std::vector<double> phase(static_cast<size_t>(frames), 0.0);
  balance::Trajectory2 zmp(frames, 2);
  for (int t = 0; t < frames; ++t) {
    const double s = t / 50.0 - lead;
    Eigen::Vector2d p = com0.head<2>();
    if (s >= 0 && s < steps * period + ds) {
      const int k = static_cast<int>(s / period);
      const double u = s - k * period;
      const bool right_swings = k % 2 == 0;
      const Eigen::Vector2d stance = (right_swings ? left0 : right0).head<2>();
      const Eigen::Vector2d prev =
          k == 0 ? com0.head<2>() : Eigen::Vector2d((right_swings ? right0 : left0).head<2>());
      if (k >= steps) {
        p = prev + (com0.head<2>() - prev) * Ramp(u, 0.0, ds);  // back to the middle
      } else if (u < ds) {
        p = prev + (stance - prev) * Ramp(u, 0.0, ds);
      } else {
        p = stance;
        swing[static_cast<size_t>(t)] = right_swings ? 1 : 2;
        phase[static_cast<size_t>(t)] = (u - ds) / ss;
      }
    }
    zmp.row(t) = p.transpose();
  }
  balance::PreviewParams params;
  params.com_height = com0.z();
  const balance::ComTrajectory com = balance::PreviewController(params).Filter(zmp);
  motion::Clip clip = StandingClip(frames);
  const Eigen::Quaterniond left_q = ik.SiteOrientation(q0, "left_foot");
  const Eigen::Quaterniond right_q = ik.SiteOrientation(q0, "right_foot");
  const kinematics::ClipIkResult solved =
      kinematics::SolveClip(ik, clip, [&](int t, const motion::Clip&, const Eigen::VectorXd&) {
        const auto k = static_cast<size_t>(t);
        const double h = lift * std::sin(std::numbers::pi * phase[k]);
        kinematics::IkProblem p;
        p.targets.push_back(kinematics::Target::SitePosition(
            "left_foot", left0 + Eigen::Vector3d(0, 0, swing[k] == 2 ? h : 0.0), 10.0));
        p.targets.push_back(kinematics::Target::SiteOrientation("left_foot", left_q, 10.0));
        p.targets.push_back(kinematics::Target::SitePosition(
            "right_foot", right0 + Eigen::Vector3d(0, 0, swing[k] == 1 ? h : 0.0), 10.0));
        p.targets.push_back(kinematics::Target::SiteOrientation("right_foot", right_q, 10.0));
        p.targets.push_back(
            kinematics::Target::Com(Eigen::Vector3d(com.pos(t, 0), com.pos(t, 1), com0.z())));
        p.targets.push_back(
            kinematics::Target::BodyOrientation("pelvis", Eigen::Quaterniond::Identity(), 0.1));
        p.posture_reference = q0;
        return p;
      });
  motion::Clip out = solved.clip;
  out.contact_names = {"left_foot_floor", "right_foot_floor"};
  out.contacts = motion::RowMatrix::Ones(frames, 2);
  for (int t = 0; t < frames; ++t) {
    if (swing[static_cast<size_t>(t)] == 1) out.contacts(t, 1) = 0.0;
    if (swing[static_cast<size_t>(t)] == 2) out.contacts(t, 0) = 0.0;
  }
  return out;
}

}  // namespace dart::tracking::testing
