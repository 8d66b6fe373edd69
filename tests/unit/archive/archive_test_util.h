// Synthetic clips and records for the archive tests.
#pragma once

#include <cmath>
#include <string>

#include "dart/archive/records.h"
#include "dart/motion/clip.h"

namespace dart::archive::testing {

// A smooth T-frame clip: root moving forward, joints on sines, a box carried from box0 by
// `moved` (x, y), seven contact columns as the rollout engine writes them.
inline motion::Clip SmoothClip(int frames, double phase = 0.0, double moved_x = 1.0,
                               double moved_y = 0.0, bool with_box = true) {
  motion::Clip c;
  c.fps = 50;
  c.root_pos.resize(frames, 3);
  c.root_quat.resize(frames, 4);
  c.joint_pos.resize(frames, 29);
  if (with_box) {
    c.object_pos.resize(frames, 3);
    c.object_quat.resize(frames, 4);
  }
  c.contacts.resize(frames, 7);
  c.contact_names = {"left_hand_box",   "right_hand_box",   "left_foot_box", "right_foot_box",
                     "left_foot_floor", "right_foot_floor", "non_foot_floor"};
  for (int t = 0; t < frames; ++t) {
    const double s = frames > 1 ? static_cast<double>(t) / (frames - 1) : 0.0;
    c.root_pos.row(t) << s * moved_x, s * moved_y, 0.78 + 0.01 * std::sin(0.3 * t + phase);
    c.root_quat.row(t) << 1, 0, 0, 0;
    for (int j = 0; j < 29; ++j)
      c.joint_pos(t, j) = 0.3 * std::sin(0.05 * t * (1 + j % 5) + phase + j);
    if (with_box) {
      c.object_pos.row(t) << 0.5 + s * moved_x, s * moved_y, 0.15 + 0.3 * std::sin(M_PI * s);
      c.object_quat.row(t) << 1, 0, 0, 0;
    }
    for (int k = 0; k < 7; ++k) c.contacts(t, k) = ((t / 20 + k) % 3 == 0) ? 1.0 : 0.0;
  }
  c.metadata = {{"task", "pick_place"}, {"source", "test"}};
  return c;
}

// "b<batch>-<item>", the job ids of the kill test.
inline std::string JobId(int batch, int item) {
  std::string id = "b";
  id += std::to_string(batch);
  id += '-';
  id += std::to_string(item);
  return id;
}

inline ResultRecord Result(const std::string& job, const std::string& task = "pick_place") {
  ResultRecord r;
  r.job_id = job;
  r.task = task;
  r.tracker = "wbc";
  r.worker = "eval-1";
  r.requested_goal = {1.0, 0.0};
  r.achieved_goal = {0.9, 0.1};
  r.fitness = 0.01;
  r.product = 0.01;
  r.gate = 1;
  r.terms = {0.8, 0.9, 1.0, 0.5, 0.9, 0.4, 0.7};
  r.tracked_s = 6.0;
  r.clip_s = 6.0;
  r.wall_s = 1.5;
  return r;
}

}  // namespace dart::archive::testing
