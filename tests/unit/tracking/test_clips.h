// Reference clips shared by the tracking tests: the shared demo and a still standing pose.
#pragma once

#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/shared_data.h"

namespace dart::tracking::testing {

inline motion::Clip DemoClip() { return motion::ReadClip(test_support::DemoNpz()); }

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

#include <algorithm>
#include <array>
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

// Stepping, dynamically feasible by construction: the ZMP reference moves to the sole that
// stays down (double support `ds` s, single support `ss` s, `steps` steps, right foot first,
// `lift` m of foot clearance; each step puts the swing sole `stride` m ahead of the stance sole,
// the first one half that: 0 steps in place), ZMP preview control gives the CoM path, whole-body
// IK the joints. Contact columns as IkClip.
inline motion::Clip SteppingClip(int steps, double ds = 0.2, double ss = 0.5, double lift = 0.05,
                                 double stride = 0.0) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const kinematics::WholeBodyIk ik(robot);
  const Eigen::VectorXd q0 = robot.DefaultQpos();
  const Eigen::Vector3d com0 = ik.Com(q0);
  const Eigen::Vector3d left0 = ik.SitePosition(q0, "left_foot");
  const Eigen::Vector3d right0 = ik.SitePosition(q0, "right_foot");
  const double lead = 1.0, tail = 1.0;  // s standing before and after
  const double period = ds + ss;
  const int frames = static_cast<int>((lead + steps * period + ds + tail) * 50.0);
  // Sole x after step k (k = 0..steps-1 moves the right sole on even k, the left on odd k):
  // foot_x[f][k] is sole f's x once k steps are done (f: 0 left, 1 right).
  std::array<std::vector<double>, 2> foot_x;
  foot_x[0].assign(static_cast<size_t>(steps) + 1, left0.x());
  foot_x[1].assign(static_cast<size_t>(steps) + 1, right0.x());
  for (int k = 0; k < steps; ++k) {
    const int moving = k % 2 == 0 ? 1 : 0;
    foot_x[0][static_cast<size_t>(k) + 1] = foot_x[0][static_cast<size_t>(k)];
    foot_x[1][static_cast<size_t>(k) + 1] = foot_x[1][static_cast<size_t>(k)];
    const double other = foot_x[1 - moving][static_cast<size_t>(k)];
    foot_x[static_cast<size_t>(moving)][static_cast<size_t>(k) + 1] =
        k == steps - 1 ? other : other + (k == 0 ? 0.5 : 1.0) * stride;
  }
  auto sole = [&](int f, int k) {  // sole f's position once k steps are done
    Eigen::Vector3d p = f == 0 ? left0 : right0;
    p.x() = foot_x[static_cast<size_t>(f)][static_cast<size_t>(std::clamp(k, 0, steps))];
    return p;
  };
  // Per frame: which foot swings (0 none, 1 right, 2 left), the swing phase, the steps done.
  std::vector<int> swing(static_cast<size_t>(frames), 0);
  std::vector<double> phase(static_cast<size_t>(frames), 0.0);
  std::vector<int> done(static_cast<size_t>(frames), 0);
  balance::Trajectory2 zmp(frames, 2);
  for (int t = 0; t < frames; ++t) {
    const double s = t / 50.0 - lead;
    Eigen::Vector2d p = com0.head<2>();
    if (s >= steps * period + ds) {
      p = 0.5 * (sole(0, steps) + sole(1, steps)).head<2>();
      done[static_cast<size_t>(t)] = steps;
    } else if (s >= 0) {
      const int k = static_cast<int>(s / period);
      const double u = s - k * period;
      done[static_cast<size_t>(t)] = k;
      const bool right_swings = k % 2 == 0;
      const Eigen::Vector2d stance = sole(right_swings ? 0 : 1, k).head<2>();
      const Eigen::Vector2d prev =
          k == 0 ? com0.head<2>() : Eigen::Vector2d(sole(right_swings ? 1 : 0, k).head<2>());
      if (k >= steps) {
        const Eigen::Vector2d mid = 0.5 * (sole(0, steps) + sole(1, steps)).head<2>();
        p = prev + (mid - prev) * Ramp(u, 0.0, ds);  // back to the middle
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
        const int n = done[k];
        // A swinging sole moves from its place before step n to its place after it.
        auto place = [&](int f) -> Eigen::Vector3d {
          const bool swinging = (f == 0 && swing[k] == 2) || (f == 1 && swing[k] == 1);
          if (!swinging) return sole(f, n);
          const double a = Ramp(phase[k], 0.0, 1.0);
          return sole(f, n) + a * (sole(f, n + 1) - sole(f, n)) + Eigen::Vector3d(0, 0, h);
        };
        kinematics::IkProblem p;
        p.targets.push_back(kinematics::Target::SitePosition("left_foot", place(0), 10.0));
        p.targets.push_back(kinematics::Target::SiteOrientation("left_foot", left_q, 10.0));
        p.targets.push_back(kinematics::Target::SitePosition("right_foot", place(1), 10.0));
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
