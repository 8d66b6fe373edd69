// The 29 actuated joints of the Unitree G1 in canonical order, as the motion library names them.
// The list itself is dart::robot::kJointNames (the one place it is written down).
#pragma once

#include <string_view>

#include "dart/robot/joint_table.h"

namespace dart::motion {

inline constexpr int kG1NumJoints = robot::kNumJoints;
inline constexpr const auto& kG1JointNames = robot::kJointNames;

// Index of a joint name in kG1JointNames, or -1.
inline int G1JointIndex(std::string_view name) {
  for (int i = 0; i < kG1NumJoints; ++i) {
    if (kG1JointNames[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

}  // namespace dart::motion
