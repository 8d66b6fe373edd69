// What `dart inspect` reports about a clip: root and object paths, joint ranges and joint-limit
// violations against a model's limits.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/motion/forward_kinematics.h"

namespace dart::motion {

struct PathStats {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double path_length_xy = 0;   // summed horizontal distance between consecutive frames, m
  double displacement_xy = 0;  // straight horizontal distance start to end, m
  double min_z = 0, max_z = 0;
};

struct JointStats {
  std::string name;
  double min = 0, max = 0;      // over the clip, rad
  double lower = 0, upper = 0;  // model limits (+-inf if none or no model)
  int violation_frames = 0;     // frames outside [lower, upper]
  double worst_excess = 0;      // largest distance outside the range, rad
};

struct ContactStats {
  std::string name;
  double fraction = 0;  // of frames in contact
};

struct ClipStats {
  int frames = 0;
  double fps = 0;
  double duration = 0;
  PathStats root;
  std::vector<JointStats> joints;  // kG1JointNames order
  std::optional<PathStats> object;
  std::vector<ContactStats> contacts;
};

PathStats ComputePathStats(const RowMatrix& positions);

// `limits` may be null: then no violations are counted.
ClipStats ComputeClipStats(const Clip& clip, const JointLimits* limits);

}  // namespace dart::motion
