#include "dart/seeds/seed_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dart/core/error.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/g1_joints.h"
#include "dart/motion/object_metadata.h"

namespace dart::seeds {
namespace {

const char* const kSole[2] = {"left_foot", "right_foot"};
const char* const kWrist[2] = {"left_wrist_yaw_link", "right_wrist_yaw_link"};
// The hand collision-geom centre in the wrist frame (docs/tasks.md, the contact probe).
const Eigen::Vector3d kHandProbe(0.095, 0.0, 0.002);

// Signed distance of a point to a box (> 0 outside).
double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
                   const Eigen::Quaterniond& q, const Eigen::Vector3d& half) {
  const Eigen::Vector3d local = q.conjugate() * (p - centre);
  const Eigen::Vector3d d = local.cwiseAbs() - half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

int Column(const motion::Clip& clip, const std::string& name) {
  for (size_t i = 0; i < clip.contact_names.size(); ++i) {
    if (clip.contact_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Vector3d BoxSize(const motion::Clip& clip, const tasks::Task& task,
                        const std::string& source) {
  if (const auto size = motion::ReadObjectProperties(clip, source).size) return *size;
  return task.spec().box ? task.spec().box->size : tasks::BoxSpec{}.size;
}

}  // namespace

SeedCheck CheckSeedClip(const motion::Clip& clip, const tasks::Task& task,
                        const robot::RobotModel& robot, const std::string& source,
                        const feasibility::FeasibilityOptions& options) {
  if (clip.frames() < 2) Fail("{}: a seed clip needs at least 2 frames", source);
  if (task.has_box() && !clip.has_object()) {
    Fail("{}: task {} needs the box (object_pos / object_quat) in the clip", source, task.name());
  }
  SeedCheck c;
  c.source = source;
  c.task = task.name();
  c.frames = clip.frames();
  c.duration = clip.duration();
  const kinematics::WholeBodyIk ik(robot);
  const int frames = clip.frames();
  const Eigen::Vector3d half = 0.5 * BoxSize(clip, task, source);

  // Stance: the clip's contact columns, else the sole within 1 cm of the floor.
  const int stance_col[2] = {Column(clip, "left_foot_floor"), Column(clip, "right_foot_floor")};
  const int hold_col[2] = {Column(clip, "left_hand_box"), Column(clip, "right_hand_box")};
  std::vector<Eigen::VectorXd> q(static_cast<size_t>(frames));
  for (int k = 0; k < frames; ++k)
    q[static_cast<size_t>(k)] = kinematics::ClipFrameQpos(robot, clip, k);
  for (int f = 0; f < 2; ++f) {
    bool in = false;
    Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
    for (int k = 0; k < frames; ++k) {
      const Eigen::Vector3d p = ik.SitePosition(q[static_cast<size_t>(k)], kSole[f]);
      const bool stance = stance_col[f] >= 0 ? clip.contacts(k, stance_col[f]) > 0.5 : p.z() < 0.01;
      if (stance && !in) anchor = p.head<2>();
      if (stance) c.foot_sliding = std::max(c.foot_sliding, (p.head<2>() - anchor).norm());
      in = stance;
    }
  }

  // Joint limits.
  const motion::JointLimits limits = motion::G1JointLimits(robot.model());
  for (int k = 0; k < frames; ++k) {
    for (int j = 0; j < 29; ++j) {
      const double v = clip.joint_pos(k, j);
      const double over = std::max(limits.lower[j] - v, v - limits.upper[j]);
      if (over > 1e-6) {
        ++c.joint_limit_violations;
        if (over > c.worst_joint_violation) {
          c.worst_joint_violation = over;
          c.worst_joint = motion::kG1JointNames[static_cast<size_t>(j)];
        }
      }
    }
  }

  // Hands and box.
  if (clip.has_object()) {
    const double rest_z = clip.ObjectPos(0).z();
    for (int k = 0; k < frames; ++k) {
      const Eigen::Vector3d b = clip.ObjectPos(k);
      const Eigen::Quaterniond bq = clip.ObjectQuat(k);
      c.penetration = std::max(c.penetration, half.z() - b.z());  // an upright box's bottom
      bool near = false, held = false;
      for (int h = 0; h < 2; ++h) {
        const Eigen::VectorXd& qk = q[static_cast<size_t>(k)];
        const Eigen::Vector3d probe =
            ik.BodyPosition(qk, kWrist[h]) + ik.BodyOrientation(qk, kWrist[h]) * kHandProbe;
        const double d = BoxDistance(probe, b, bq, half);
        near = near || d < options.hand_distance;
        if (hold_col[h] >= 0 && clip.contacts(k, hold_col[h]) > 0.5) {
          held = true;
          c.hand_box_distance = std::max(c.hand_box_distance, d);
          c.hand_box_depth = std::max(c.hand_box_depth, -d);
        }
      }
      if (held) ++c.hold_frames;
      if (b.z() > rest_z + options.airborne_margin && !near) ++c.box_airborne_unsupported;
    }
  }

  const feasibility::FeasibilityReport report =
      feasibility::ScoreClip(clip, robot, options, source);
  c.feasibility = report.summary;
  c.penetration = std::max(c.penetration, report.summary.max_penetration);
  try {
    c.achieved_goal = task.AchievedGoal(clip);
  } catch (const Error&) {
    c.achieved_goal.resize(0);
  }
  return c;
}

std::string SeedCheck::Failures(const SeedThresholds& l) const {
  std::vector<std::string> f;
  if (foot_sliding > l.foot_sliding) {
    f.push_back(fmt::format("foot sliding {:.4f} m > {}", foot_sliding, l.foot_sliding));
  }
  if (penetration > l.penetration) {
    f.push_back(fmt::format("penetration {:.4f} m > {}", penetration, l.penetration));
  }
  if (joint_limit_violations > l.joint_limit_violations) {
    f.push_back(fmt::format("{} joint-limit violations (worst {} {:.4f} rad)",
                            joint_limit_violations, worst_joint, worst_joint_violation));
  }
  if (hand_box_distance > l.hand_box_distance) {
    f.push_back(
        fmt::format("hand-box distance {:.4f} m > {}", hand_box_distance, l.hand_box_distance));
  }
  if (box_airborne_unsupported > l.box_airborne_unsupported) {
    f.push_back(
        fmt::format("box airborne without support for {} frames", box_airborne_unsupported));
  }
  const double zmp = std::isfinite(feasibility.max_zmp_outside) ? feasibility.max_zmp_outside : 1e9;
  if (zmp > l.zmp_outside) {
    f.push_back(fmt::format("ZMP outside the support by {:.4f} m > {}", zmp, l.zmp_outside));
  }
  if (feasibility.max_residual_force > l.residual_force) {
    f.push_back(fmt::format("residual force {:.2f} N > {}", feasibility.max_residual_force,
                            l.residual_force));
  }
  if (feasibility.max_residual_moment > l.residual_moment) {
    f.push_back(fmt::format("residual moment {:.2f} N m > {}", feasibility.max_residual_moment,
                            l.residual_moment));
  }
  if (feasibility.InfeasibleFraction() > l.infeasible_fraction) {
    f.push_back(fmt::format("{:.1f} % infeasible frames > {} %",
                            100 * feasibility.InfeasibleFraction(), 100 * l.infeasible_fraction));
  }
  std::string out;
  for (const auto& s : f) out += (out.empty() ? "" : "; ") + s;
  return out;
}

nlohmann::json SeedCheck::ToJson(const SeedThresholds& limits) const {
  nlohmann::json j;
  j["source"] = source;
  j["task"] = task;
  j["frames"] = frames;
  j["duration_s"] = duration;
  j["foot_sliding_m"] = foot_sliding;
  j["penetration_m"] = penetration;
  j["joint_limit_violations"] = joint_limit_violations;
  j["worst_joint_violation_rad"] = worst_joint_violation;
  j["worst_joint"] = worst_joint;
  j["hold_frames"] = hold_frames;
  j["hand_box_distance_m"] = hand_box_distance;
  j["hand_box_depth_m"] = hand_box_depth;
  j["box_airborne_unsupported_frames"] = box_airborne_unsupported;
  const auto& s = feasibility;
  j["feasibility"] = {
      {"infeasible_frames", s.infeasible_frames},
      {"zmp_outside_frames", s.zmp_outside_frames},
      {"zmp_outside_margin_frames", s.zmp_outside_margin_frames},
      {"max_zmp_outside_m", std::isfinite(s.max_zmp_outside) ? s.max_zmp_outside : -1.0},
      {"mean_residual_force_n", s.mean_residual_force},
      {"max_residual_force_n", s.max_residual_force},
      {"mean_residual_moment_nm", s.mean_residual_moment},
      {"max_residual_moment_nm", s.max_residual_moment},
      {"flight_frames", s.flight_frames},
      {"max_torque_excess_nm", s.max_torque_excess},
      {"max_torque_excess_joint", s.max_torque_excess_joint},
      {"box_held_frames", s.box_held_frames}};
  std::vector<double> g(achieved_goal.data(), achieved_goal.data() + achieved_goal.size());
  j["achieved_goal"] = g;
  const std::string f = Failures(limits);
  j["ok"] = f.empty();
  j["failures"] = f;
  return j;
}

}  // namespace dart::seeds
