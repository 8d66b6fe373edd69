// A cheap, deterministic (no simulation) physical-feasibility score of a kinematic reference
// clip: per frame, the contact schedule from the poses, the external wrench the motion needs
// (inverse dynamics with contacts off), its best split over the stance feet's friction pyramids
// (NNLS), and what is left over: residual wrench, ZMP outside the support polygon, joint torques
// beyond their effort limits, foot sliding and floor penetration. docs/feasibility.md defines
// every number.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dart/feasibility/contact_wrench.h"
#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"

namespace dart::feasibility {

struct FeasibilityOptions {
  // Stance: the lowest sole corner below this height (m) and moving slower than stance_speed
  // horizontally (m/s). Corners of a stance foot below the height are its contact points.
  double stance_height = 0.03;
  double stance_speed = 0.25;
  FrictionPyramid pyramid{0.8, 8};
  // Accelerations (robot and box) are averaged over a centred window of this length (s); 0:
  // raw second differences.
  double acceleration_window = 0.1;
  double regularisation = 1e-6;  // eps of the NNLS, N^-2 scale: ||Ax - w||^2 + eps ||x||^2
  // Hands touch the box when their collision-geom centre is within this of its surface (m).
  double hand_distance = 0.05;
  // The box is held (its load is on the robot) when a hand touches it and its centre is more
  // than this above its frame-0 height (m).
  double airborne_margin = 0.03;
  Eigen::Vector3d box_size{0.32, 0.30, 0.30};  // used when the clip's metadata has no object_size
  double box_mass = 2.0;                       // kg, used when the metadata has no object_mass
  // A frame is infeasible when any of these is exceeded.
  double max_residual_force = 10.0;  // N
  double max_residual_moment = 5.0;  // N m
  double max_zmp_outside = 0.02;     // m
};

struct FrameFeasibility {
  double time = 0.0;
  bool left_stance = false, right_stance = false;
  bool left_hand = false, right_hand = false;  // touching the box
  bool box_held = false;
  int contact_points = 0;
  Eigen::Vector3d required_force = Eigen::Vector3d::Zero();   // N, world, robot (+ held box)
  Eigen::Vector3d required_moment = Eigen::Vector3d::Zero();  // N m, about the CoM
  // N m, the robot's own moment about the pelvis origin (|qfrc_inverse[3:6]|, no box): the
  // number the prototype in facts.md reported.
  double pelvis_moment = 0.0;
  Eigen::Vector3d residual_force = Eigen::Vector3d::Zero();   // N, what the feet cannot supply
  Eigen::Vector3d residual_moment = Eigen::Vector3d::Zero();  // N m, about the CoM
  bool has_zmp = false;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  // Signed distance of the ZMP to the support polygon (> 0 outside); +inf without support or
  // without a ZMP (vertical force below 1 N).
  double zmp_outside = 0.0;
  double torque_excess = 0.0;  // N m, max over joints of |tau| - effort (0 when within)
  int torque_excess_joint = -1;
  double sliding = 0.0;  // m, horizontal move of a stance foot's lowest corner since the last frame
  double penetration = 0.0;  // m, depth of the lowest sole corner below z = 0 (0 when above)
  bool infeasible = false;
  bool solver_converged = true;  // the NNLS met its optimality test within its iteration cap
};

struct FeasibilitySummary {
  int frames = 0;
  double fps = 0.0;
  double robot_weight = 0.0;  // N, m g
  int infeasible_frames = 0;
  int flight_frames = 0;  // no foot in stance
  int single_support_frames = 0;
  int double_support_frames = 0;
  int box_held_frames = 0;
  double mean_residual_force = 0.0, max_residual_force = 0.0;
  double mean_residual_moment = 0.0, max_residual_moment = 0.0;
  int zmp_outside_frames = 0;
  int zmp_outside_single_support_frames = 0;
  int zmp_outside_margin_frames = 0;  // more than options.max_zmp_outside outside
  // Over frames whose ZMP is outside a support polygon (finite distances only).
  double mean_zmp_outside = 0.0, max_zmp_outside = 0.0;
  double mean_required_force = 0.0, max_required_force = 0.0;    // norms, N
  double mean_required_moment = 0.0, max_required_moment = 0.0;  // norms, N m
  double mean_pelvis_moment = 0.0, max_pelvis_moment = 0.0;      // N m
  double max_torque_excess = 0.0;
  std::string max_torque_excess_joint;  // "" when no joint exceeds its effort
  double max_sliding = 0.0;
  double total_sliding = 0.0;
  double max_penetration = 0.0;
  int unconverged_frames = 0;  // NNLS stopped at its iteration cap (expected 0)

  double InfeasibleFraction() const {
    return frames ? static_cast<double>(infeasible_frames) / frames : 0.0;
  }
  double ZmpOutsideFraction() const {
    return frames ? static_cast<double>(zmp_outside_frames) / frames : 0.0;
  }
};

struct FeasibilityReport {
  std::string source;
  FeasibilityOptions options;
  std::vector<FrameFeasibility> frames;
  FeasibilitySummary summary;

  nlohmann::json ToJson(bool per_frame) const;
  std::string ToTable(bool per_frame) const;
};

// Scores `clip` (any fps, >= 2 frames) with `robot` (configs/robots/g1_29dof.xml). The clip's
// metadata object_size / object_mass override the box options. `source` names the clip in
// errors. Throws dart::Error on a clip this cannot score.
FeasibilityReport ScoreClip(const motion::Clip& clip, const robot::RobotModel& robot,
                            const FeasibilityOptions& options, const std::string& source);

}  // namespace dart::feasibility
