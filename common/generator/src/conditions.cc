// What the generator reads from a clip besides its features, torch-free: the window condition
// (goal, achieved goal, headings, the remaining goal), the end of the object's set-down (the
// sampler's `stop: rest`) and the light prefix both use.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dart/core/error.h"
#include "dart/generator/generator.h"
#include "dart/motion/features.h"
#include "light_prefix.h"

namespace dart::generator {

motion::Clip LightPrefix(const motion::Clip& clip, int frames) {
  motion::Clip out;
  out.fps = clip.fps;
  out.root_pos = clip.root_pos.topRows(frames);
  out.root_quat = clip.root_quat.topRows(frames);
  out.joint_pos = clip.joint_pos.topRows(frames);
  if (clip.has_object()) {
    out.object_pos = clip.object_pos.topRows(frames);
    out.object_quat = clip.object_quat.topRows(frames);
  }
  if (clip.has_contacts()) {
    out.contacts = clip.contacts.topRows(frames);
    out.contact_names = clip.contact_names;
  }
  out.metadata = clip.metadata;
  return out;
}

int ObjectRestEnd(const motion::Clip& clip, const SampleOptions& sample) {
  if (!clip.has_object() || clip.frames() < 2) return 0;
  const int need = std::max(1, static_cast<int>(std::lround(sample.rest_time * clip.fps)));
  const Eigen::Vector3d start = clip.ObjectPos(0);
  double moved = 0.0;
  int run = 0;
  for (int t = 1; t < clip.frames(); ++t) {
    const Eigen::Vector3d p = clip.ObjectPos(t);
    const double speed = (p - clip.ObjectPos(t - 1)).norm() * clip.fps;
    const bool on_floor = !sample.rest_on_floor || std::abs(p.z() - start.z()) < 0.03;
    run = moved > sample.rest_motion && speed < sample.rest_speed && on_floor ? run + 1 : 0;
    moved = std::max(moved, (p - start).norm());
    if (run >= need) return t + 1;
  }
  return 0;
}

Eigen::VectorXd WindowCondition(const tasks::Task& task, const Eigen::VectorXd& goal,
                                const motion::Clip& clip, int anchor_frame, bool remaining_goal) {
  if (goal.size() != task.dims()) {
    Fail("generator: task {} has {} goal dims, the goal has {}", task.name(), task.dims(),
         goal.size());
  }
  if (anchor_frame < 0 || anchor_frame >= clip.frames()) {
    Fail("generator: anchor frame {} outside the clip's {} frames", anchor_frame, clip.frames());
  }
  const Eigen::VectorXd achieved = task.AchievedGoal(LightPrefix(clip, anchor_frame + 1));
  const double yaw0 = motion::SplitYaw(clip.RootQuat(0)).yaw;
  const double yaw = motion::SplitYaw(clip.RootQuat(anchor_frame)).yaw;
  Eigen::VectorXd c(2 * goal.size() + 4 + (remaining_goal ? 2 : 0));
  c.head(2 * goal.size() + 4) << goal, achieved, std::cos(yaw - yaw0), std::sin(yaw - yaw0),
      std::cos(yaw), std::sin(yaw);
  if (remaining_goal) {
    Eigen::Vector2d rest = Eigen::Vector2d::Zero();
    const tasks::PlanarGoal planar = task.planar_goal();
    if (planar != tasks::PlanarGoal::kNone) {
      // In the world, then in the anchor's heading frame (headings as the task's metric takes
      // them: tasks::Yaw).
      const double frame_yaw =
          planar == tasks::PlanarGoal::kStartHeading ? tasks::Yaw(clip.RootQuat(0)) : 0.0;
      const Eigen::Vector2d world =
          Eigen::Rotation2Dd(frame_yaw) * (goal.head<2>() - achieved.head<2>());
      rest = Eigen::Rotation2Dd(-tasks::Yaw(clip.RootQuat(anchor_frame))) * world;
    }
    c.tail<2>() = rest;
  }
  return c;
}

}  // namespace dart::generator
