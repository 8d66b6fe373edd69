// Helpers for the task tests: synthetic rollout clips, the shared demo's path and a check that
// a call fails with one dart::Error holding given fragments.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/error.h"
#include "dart/motion/clip.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::tasks::testing {

using test_support::DemoNpz;
inline std::filesystem::path TaskYaml(const std::string& name) {
  return std::filesystem::path(DART_SOURCE_DIR) / "configs/tasks" / (name + ".yaml");
}

// A T-frame clip whose root moves linearly from root0 to root1 with a constant heading `yaw`
// and whose box (when with_box) moves linearly from box0 to box1.
inline motion::Clip LinearClip(int frames, const Eigen::Vector3d& root0,
                               const Eigen::Vector3d& root1, double yaw, bool with_box,
                               const Eigen::Vector3d& box0 = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& box1 = Eigen::Vector3d::Zero()) {
  motion::Clip c;
  c.fps = 50;
  c.root_pos.resize(frames, 3);
  c.root_quat.resize(frames, 4);
  c.joint_pos = motion::RowMatrix::Zero(frames, 29);
  if (with_box) {
    c.object_pos.resize(frames, 3);
    c.object_quat.resize(frames, 4);
  }
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  for (int t = 0; t < frames; ++t) {
    const double s = frames > 1 ? static_cast<double>(t) / (frames - 1) : 0.0;
    c.root_pos.row(t) = ((1 - s) * root0 + s * root1).transpose();
    c.root_quat.row(t) << q.w(), q.x(), q.y(), q.z();
    if (with_box) {
      c.object_pos.row(t) = ((1 - s) * box0 + s * box1).transpose();
      c.object_quat.row(t) << 1, 0, 0, 0;
    }
  }
  return c;
}

using ::dart::test_support::ExpectError;

}  // namespace dart::tasks::testing
