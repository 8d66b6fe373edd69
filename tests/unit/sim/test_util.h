// Shared helpers of the sim tests: the shared demo clip and PD holds.
#pragma once

#include <string>

#include "dart/motion/clip_io.h"
#include "dart/sim/pd_control.h"
#include "dart/sim/scene.h"
#include "dart/test_support/shared_data.h"

namespace dart::sim::testing {

inline std::string DemoPath() { return test_support::DemoNpz().string(); }

inline std::string RobotFile() {
  return std::string(DART_SOURCE_DIR) + "/configs/robots/g1_29dof_robot.xml";
}

inline SceneOptions Options(bool with_box) {
  SceneOptions o;
  o.robot_file = RobotFile();
  o.with_box = with_box;
  return o;
}

// The default pose held with the table's gains, legs and waist (joints 0..14) scaled by `scale`.
inline PdCommand HoldDefaultScaled(const robot::JointTable& joints, double kp_scale,
                                   double kd_scale) {
  PdCommand cmd = PdCommand::HoldDefault(joints);
  for (int i = 0; i < 15; ++i) {
    cmd.kp[i] *= kp_scale;
    cmd.kd[i] *= kd_scale;
  }
  return cmd;
}

}  // namespace dart::sim::testing
