// Synthetic clips for the tests: TestClip for clips on the wire, CarryClip for a pick-and-place
// rollout of the loop's services (the archive, the trainer).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "dart/motion/clip.h"

namespace dart::test_support {

// Values that float32 holds exactly (multiples of 2^-10), unit quaternions, optionally an object
// and four contact columns.
inline motion::Clip TestClip(int frames, bool object, bool contacts) {
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, 29);
  for (int t = 0; t < frames; ++t) {
    clip.root_pos.row(t) << t / 1024.0, -t / 512.0, 0.75;
    clip.root_quat.row(t) << 1, 0, 0, 0;
    if (t % 2 == 1) clip.root_quat.row(t) << 0, 0, 0, 1;  // yaw 180 degrees
    for (int j = 0; j < 29; ++j) clip.joint_pos(t, j) = ((t * 29 + j) % 200 - 100) / 256.0;
  }
  if (object) {
    clip.object_pos.resize(frames, 3);
    clip.object_quat.resize(frames, 4);
    for (int t = 0; t < frames; ++t) {
      clip.object_pos.row(t) << 0.5 + t / 2048.0, 0.25, 0.125;
      clip.object_quat.row(t) << 0, 1, 0, 0;
    }
    clip.metadata["object_size"] = "0.32 0.3 0.3";
  }
  if (contacts) {
    clip.contact_names = {"left_foot", "right_foot", "left_hand", "right_hand"};
    clip.contacts.resize(frames, 4);
    for (int t = 0; t < frames; ++t) {
      for (int c = 0; c < 4; ++c) clip.contacts(t, c) = (t + c) % 3 == 0 ? 1 : 0;
    }
  }
  clip.metadata["task"] = "pick_place";
  clip.metadata["goal"] = "(1.5, -0.25)";
  return clip;
}

inline void ExpectSameClip(const motion::Clip& a, const motion::Clip& b) {
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.root_pos, b.root_pos);
  EXPECT_EQ(a.root_quat, b.root_quat);
  EXPECT_EQ(a.joint_pos, b.joint_pos);
  EXPECT_EQ(a.object_pos, b.object_pos);
  EXPECT_EQ(a.object_quat, b.object_quat);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.contact_names, b.contact_names);
  EXPECT_EQ(a.metadata, b.metadata);
}

// A pick-and-place rollout whose box is carried by (dx, dy) in the start heading frame (lifted
// on the way), the root walking along; `arm_motion`: the joints move (else they stay at 0).
inline motion::Clip CarryClip(double dx, double dy, int frames, bool arm_motion = false) {
  motion::Clip c;
  c.fps = 50;
  c.root_pos = motion::RowMatrix::Zero(frames, 3);
  c.root_quat = motion::RowMatrix::Zero(frames, 4);
  c.joint_pos = motion::RowMatrix::Zero(frames, 29);
  c.object_pos = motion::RowMatrix::Zero(frames, 3);
  c.object_quat = motion::RowMatrix::Zero(frames, 4);
  for (int t = 0; t < frames; ++t) {
    const double s = static_cast<double>(t) / (frames - 1);
    c.root_pos.row(t) << s * dx, s * dy, 0.78;
    c.root_quat(t, 0) = 1;
    for (int j = 0; j < 29 && arm_motion; ++j) c.joint_pos(t, j) = 0.2 * std::sin(0.1 * t + j);
    c.object_pos.row(t) << 0.5 + s * dx, s * dy, 0.2 + 0.3 * std::sin(M_PI * s);
    c.object_quat(t, 0) = 1;
  }
  c.metadata["task"] = "pick_place";
  return c;
}

}  // namespace dart::test_support
