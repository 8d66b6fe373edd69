// The paper's Table II metrics of one generated clip, computed on the kinematic clip itself
// (no tracking): goal error, success, straightness and length of the object path, and the
// hand–object distance while the box is airborne. `dart generator ablate` runs the protocol.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/tasks/task.h"

namespace dart::generator {

struct ClipMetrics {
  double goal_error = 0.0;    // |achieved goal - goal| (task units; m for pick_place)
  bool success = false;       // goal_error <= success radius
  double straightness = 0.0;  // object: |end - start| / path length, horizontal (1 = straight)
  double path_length = 0.0;   // object path length (m, 3D)
  // Mean distance (m) of the two hand probes (tasks::ContactBodies) to the object centre over
  // the frames where the object is airborne (above its start height by `airborne_margin`);
  // NaN when it never is.
  double hand_object = 0.0;
  int airborne_frames = 0;
  // The contact schedule (the task's robot-box pairs, tasks::Task::ExpectedContacts): frames where
  // some pair is expected, and frames where the box gains horizontal speed (by more than
  // kUntouchedAcceleration, above kUntouchedSpeed) while no pair is expected within two frames:
  // a box set or kept in motion by nothing (a push or a kick whose box moves before the touch).
  int contact_frames = 0;
  int untouched_frames = 0;
};
inline constexpr double kUntouchedSpeed = 0.05;        // m/s
inline constexpr double kUntouchedAcceleration = 1.0;  // m/s^2

// Needs the clip's object and body poses (ForwardKinematics) for the hand term.
ClipMetrics ScoreGeneratedClip(const tasks::Task& task, const Eigen::VectorXd& goal,
                               const motion::Clip& clip, double success_radius = 0.2,
                               double airborne_margin = 0.03);

// Means over clips (hand_object over the clips where it is defined); success as a fraction.
struct MetricsSummary {
  int clips = 0;
  double goal_error = 0.0, success = 0.0, straightness = 0.0, path_length = 0.0, hand_object = 0.0;
  double contact_frames = 0.0, untouched_frames = 0.0;  // per clip
};
MetricsSummary Summarise(const std::vector<ClipMetrics>& metrics);

}  // namespace dart::generator
