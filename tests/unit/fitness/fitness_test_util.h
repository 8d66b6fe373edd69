// Shared by the fitness tests: the demo clip with body states from our G1 model, the model,
// and a check that a call throws one dart::Error holding given fragments.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/error.h"
#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::fitness::testing {

inline const robot::RobotModel& Robot() {
  static const robot::RobotModel model = robot::RobotModel::Load(
      (std::filesystem::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof.xml").string());
  return model;
}

// The shared pick-and-place demo (325 frames at 50 fps, with the box), bodies by our FK.
inline const motion::Clip& Demo() {
  static const motion::Clip clip = [] {
    motion::Clip c = motion::ReadClip(test_support::DemoNpz());
    motion::ComputeForwardKinematics(Robot().model(), c);
    return c;
  }();
  return clip;
}

using ::dart::test_support::ExpectError;

}  // namespace dart::fitness::testing
