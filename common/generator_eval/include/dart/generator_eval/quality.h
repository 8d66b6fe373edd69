// Kinematic quality of a clip, measured the same way for the seeds and for generated clips: the
// `dart seeds check` measures (dart/seeds/seed_check.h) on a copy of the clip whose contact
// columns are replaced by one rule for both (stance: the sole within 1 cm of the floor; holding:
// the box more than 3 cm above its start height), so that a generated clip, which has no contact
// columns, and a seed, which has authored ones, are compared like with like.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task.h"

namespace dart::generator_eval {

struct ClipQuality {
  double duration_s = 0.0;
  // Largest horizontal drift of a sole within one stance segment (m; seed check) and the total
  // horizontal sliding of stance corners over the clip (m; dart feasibility).
  double foot_drift = 0.0;
  double sliding_total = 0.0;
  double penetration = 0.0;  // m, deepest sole corner or box bottom below the floor
  // Counts per clip (doubles so that means over clips stay exact).
  double flight_frames = 0;           // frames with no foot in stance
  double joint_limit_violations = 0;  // frame x joint entries outside the model's range
  // While the box is airborne: the largest distance of a hand probe outside the box (m), and the
  // frames where no hand is within 5 cm of it.
  double hand_box_distance = 0.0;
  double airborne_frames = 0;
  double box_airborne_unsupported = 0;
  // dart feasibility, largest over the frames.
  double zmp_outside = 0.0;  // m (0 when never outside)
  double residual_force = 0.0;
  double residual_moment = 0.0;
  double torque_excess = 0.0;
  double infeasible_fraction = 0.0;

  nlohmann::json ToJson() const;
};

// Needs the robot's joints and, for a box task, the object pose. Throws dart::Error for a clip of
// fewer than 2 frames or without the box of a box task.
ClipQuality MeasureQuality(const motion::Clip& clip, const tasks::Task& task,
                           const robot::RobotModel& robot);

// Means over clips, field by field.
ClipQuality MeanQuality(const std::vector<ClipQuality>& clips);

}  // namespace dart::generator_eval
