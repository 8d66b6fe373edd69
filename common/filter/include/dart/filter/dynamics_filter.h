// The dynamics filter (reference correction; Yamane & Nakamura 2003, Kajita et al. 2003): makes
// a kinematic reference (retargeted mocap) dynamically consistent while keeping its intent.
//   1. Feet: per foot, stance segments (hysteresis, minimum durations, strongly tilted frames
//      excluded); in stance the sole is flat on the floor as far as the ankle joints reach, with
//      xy and yaw held; in swing the correction fades from the previous stance to the next and
//      the pose blends into the stance targets with zero velocity, the foot never below the floor.
//   2. ZMP target: the multibody ZMP (feasibility::ScoreClip) projected into the cleaned
//      support polygon shrunk by a margin (per-frame correction clipped); frames without stance
//      are not corrected.
//   3. CoM: the ZMP error through ZMP preview control on the cart-table model gives a CoM offset
//      (bounded); whole-body IK per frame (feet, CoM xy, hands, posture towards the previous
//      solution; warm-started) realises it, the solutions are smoothed and re-solved; the clip
//      is re-scored and the loop iterated, the best pass kept (fewest IK failures first).
//   4. Hands: while the reference holds the box, the hand is targeted on the nearest box face,
//      pressed `squeeze` inside it.
//   5. The contact schedule (left_foot_floor, right_foot_floor, left_hand_box, right_hand_box)
//      and metadata "filtered" = "1" are written into the output clip.
// docs/filter.md describes every stage and option.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/feasibility/clip_feasibility.h"
#include "dart/filter/filter_options.h"
#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task.h"

namespace dart::filter {

// One preview + IK pass.
struct PassStats {
  int zmp_outside_frames = 0;  // of the clip this pass produced
  int zmp_outside_single_support_frames = 0;
  double mean_zmp_outside = 0.0;
  double max_com_shift = 0.0;  // m, largest xy CoM offset applied in the pass
  int ik_failed_frames = 0;
};

struct FilterReport {
  feasibility::FeasibilitySummary before, after;
  int left_stance_segments = 0, right_stance_segments = 0;
  int left_stance_frames = 0, right_stance_frames = 0;
  int left_hold_frames = 0, right_hold_frames = 0;
  double max_foot_correction = 0.0;  // m, sole target vs reference sole (position)
  double max_foot_rotation = 0.0;    // rad
  double max_com_shift = 0.0;        // m, xy, output CoM vs reference CoM
  double max_hand_correction = 0.0;  // m, hand target vs reference hand
  int ik_failed_frames = 0;          // in the pass kept
  double ik_max_residual = 0.0;      // m or rad, largest over all targets, in the pass kept
  std::string ik_failures;           // the first failed frames' residuals
  int iterations_run = 0;
  int best_iteration = 0;  // 0: the feet-and-hands-only pass
  std::vector<PassStats> passes;
  // rad/s^2: the largest second difference of any joint angle times fps^2, of the reference
  // and of the output (a jump between IK solutions shows here first).
  double max_joint_acceleration_before = 0.0, max_joint_acceleration_after = 0.0;
  std::string max_joint_acceleration_joint;  // of the output
  int max_joint_acceleration_frame = 0;      // of the output
  double com_height = 0.0;                   // m, of the preview model
  double wall_s = 0.0;

  nlohmann::json ToJson() const;
};

struct FilterResult {
  motion::Clip clip;
  FilterReport report;
};

// The contact columns the filter writes, in this order.
inline const std::vector<std::string>& FilterContactNames() {
  static const std::vector<std::string> names = {"left_foot_floor", "right_foot_floor",
                                                 "left_hand_box", "right_hand_box"};
  return names;
}

// Filters `reference` (>= 2 frames; any fps: the preview period is 1 / fps). `box`, when given,
// is the physical box the hands are put on (otherwise the clip's metadata object_size, otherwise
// options.scoring.box_size); hands are only moved when the clip has an object path. Throws
// dart::Error on a clip the filter cannot process.
FilterResult FilterReference(const motion::Clip& reference, const robot::RobotModel& robot,
                             const FilterOptions& options,
                             const std::optional<tasks::BoxSpec>& box = std::nullopt);

}  // namespace dart::filter
