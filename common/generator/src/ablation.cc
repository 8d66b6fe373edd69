#include "dart/generator/ablation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dart/core/error.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::generator {

ClipMetrics ScoreGeneratedClip(const tasks::Task& task, const Eigen::VectorXd& goal,
                               const motion::Clip& clip, double success_radius,
                               double airborne_margin) {
  if (!clip.has_object()) Fail("generator metrics: the clip has no object");
  ClipMetrics m;
  m.goal_error = (task.AchievedGoal(clip) - goal).norm();
  m.success = m.goal_error <= success_radius;
  double horizontal = 0.0;
  for (int t = 1; t < clip.frames(); ++t) {
    const Eigen::Vector3d d = clip.ObjectPos(t) - clip.ObjectPos(t - 1);
    m.path_length += d.norm();
    horizontal += d.head<2>().norm();
  }
  const double chord = (clip.ObjectPos(clip.frames() - 1) - clip.ObjectPos(0)).head<2>().norm();
  m.straightness = horizontal > 1e-9 ? chord / horizontal : 1.0;
  std::vector<std::pair<int, Eigen::Vector3d>> hands;
  for (const char* name : {"left_hand", "right_hand"}) {
    const tasks::ContactBody& body = tasks::FindContactBody(name);
    const int b = clip.BodyIndex(body.body);
    if (b < 0) {
      Fail("generator metrics: the clip has no pose of body {} (compute forward kinematics)",
           body.body);
    }
    hands.emplace_back(b, Eigen::Vector3d(body.probe[0], body.probe[1], body.probe[2]));
  }
  const double lifted = clip.ObjectPos(0).z() + airborne_margin;
  double sum = 0.0;
  for (int t = 0; t < clip.frames(); ++t) {
    if (clip.ObjectPos(t).z() <= lifted) continue;
    ++m.airborne_frames;
    for (const auto& [b, probe] : hands) {
      const Eigen::Vector3d p = clip.BodyPos(t, b) + clip.BodyQuat(t, b) * probe;
      sum += (p - clip.ObjectPos(t)).norm() / static_cast<double>(hands.size());
    }
  }
  m.hand_object =
      m.airborne_frames > 0 ? sum / m.airborne_frames : std::numeric_limits<double>::quiet_NaN();

  const tasks::ContactSchedule schedule = task.ExpectedContacts(clip);
  const int frames = clip.frames();
  std::vector<bool> touched(static_cast<size_t>(frames), false);
  for (int t = 0; t < frames; ++t) {
    if (schedule.expected.cols() > 0 && schedule.expected.row(t).maxCoeff() > 0.5) {
      ++m.contact_frames;
      for (int k = std::max(0, t - 2); k <= std::min(frames - 1, t + 2); ++k) {
        touched[static_cast<size_t>(k)] = true;
      }
    }
  }
  auto speed = [&](int t) {
    return (clip.ObjectPos(t) - clip.ObjectPos(t - 1)).head<2>().norm() * clip.fps;
  };
  for (int t = 2; t < frames; ++t) {
    const double v = speed(t);
    if (v > kUntouchedSpeed && (v - speed(t - 1)) * clip.fps > kUntouchedAcceleration &&
        !touched[static_cast<size_t>(t)]) {
      ++m.untouched_frames;
    }
  }
  return m;
}

MetricsSummary Summarise(const std::vector<ClipMetrics>& metrics) {
  MetricsSummary s;
  s.clips = static_cast<int>(metrics.size());
  if (metrics.empty()) return s;
  int hand_clips = 0;
  for (const ClipMetrics& m : metrics) {
    s.goal_error += m.goal_error;
    s.success += m.success ? 1.0 : 0.0;
    s.straightness += m.straightness;
    s.path_length += m.path_length;
    s.contact_frames += m.contact_frames;
    s.untouched_frames += m.untouched_frames;
    if (!std::isnan(m.hand_object)) {
      s.hand_object += m.hand_object;
      ++hand_clips;
    }
  }
  const double n = static_cast<double>(metrics.size());
  s.goal_error /= n;
  s.success /= n;
  s.straightness /= n;
  s.path_length /= n;
  s.contact_frames /= n;
  s.untouched_frames /= n;
  s.hand_object =
      hand_clips > 0 ? s.hand_object / hand_clips : std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace dart::generator
