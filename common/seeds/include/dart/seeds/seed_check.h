// The checks of a seed clip (`dart seeds check`): kinematic cleanliness (stance feet that do not
// slide, nothing below the floor, joints within their limits, hands on the box while they hold
// it, a box that is never in the air without a hand) and the feasibility score
// (dart::feasibility::ScoreClip: ZMP outside the support, residual wrench).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "dart/feasibility/clip_feasibility.h"
#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task.h"

namespace dart::seeds {

// Thresholds a default seed must stay under (the seeds test asserts them).
struct SeedThresholds {
  double foot_sliding = 0.005;       // m, stance sole drift within a stance segment
  double penetration = 0.005;        // m, sole corners / box below the floor
  int joint_limit_violations = 0;    // frame x joint entries outside the model's range
  double hand_box_distance = 0.03;   // m, hand probe outside the box face while holding
  int box_airborne_unsupported = 0;  // frames
  // Feasibility (dart feasibility, largest over the frames): the default seeds peak at stance
  // changes (push: ZMP 4.8 cm, moment 16 N m; kick: moment 13 N m; docs/seeds.md).
  double zmp_outside = 0.06;         // m, largest ZMP distance outside the support polygon
  double residual_force = 15.0;      // N, largest residual force
  double residual_moment = 20.0;     // N m, largest residual moment
  double infeasible_fraction = 0.1;  // of the frames
};

struct SeedCheck {
  std::string source;
  std::string task;
  int frames = 0;
  double duration = 0.0;
  double foot_sliding = 0.0;  // m, max over stance segments of the sole's horizontal drift
  double penetration = 0.0;   // m, deepest sole corner or box bottom below z = 0
  int joint_limit_violations = 0;
  double worst_joint_violation = 0.0;  // rad
  std::string worst_joint;
  int hold_frames = 0;               // frames with a hand holding (contact columns)
  double hand_box_distance = 0.0;    // m, max hand probe distance outside the box while holding
  double hand_box_depth = 0.0;       // m, max hand probe depth inside the box while holding
  int box_airborne_unsupported = 0;  // box above the floor by > 3 cm, no hand near it
  feasibility::FeasibilitySummary feasibility;
  Eigen::VectorXd achieved_goal;
  // Which thresholds are exceeded ("" when none).
  std::string Failures(const SeedThresholds& limits) const;
  nlohmann::json ToJson(const SeedThresholds& limits) const;
};

// Checks one clip against its task (the box size from the clip's metadata, else the task's).
SeedCheck CheckSeedClip(const motion::Clip& clip, const tasks::Task& task,
                        const robot::RobotModel& robot, const std::string& source,
                        const feasibility::FeasibilityOptions& options = {});

}  // namespace dart::seeds
