// Reference clips shared by the tracking tests: the shared demo and a still standing pose.
#pragma once

#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"

namespace dart::tracking::testing {

inline motion::Clip DemoClip() {
  return motion::ReadClip(DART_SHARED_DIR "/data/demos/omomo_sub3_largebox_003_g1.npz");
}

// A reference that stands still in the model's default pose for `frames` frames at 50 fps.
inline motion::Clip StandingClip(int frames) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const Eigen::VectorXd qpos = robot.DefaultQpos();
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, 29);
  for (int t = 0; t < frames; ++t) {
    clip.root_pos.row(t) = qpos.segment<3>(0).transpose();
    clip.root_quat.row(t) = qpos.segment<4>(3).transpose();
    clip.joint_pos.row(t) = qpos.segment<29>(7).transpose();
  }
  return clip;
}

}  // namespace dart::tracking::testing
