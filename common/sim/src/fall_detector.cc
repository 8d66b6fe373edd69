#include "dart/sim/fall_detector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dart/core/error.h"

namespace dart::sim {

double OrientationError(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double dot = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, dot));
}

FallReference FallReference::FromClip(const motion::Clip& clip, int frame) {
  if (frame < 0 || frame >= clip.frames()) {
    Fail("clip: frame {} out of range for a fall reference (the clip has {})", frame,
         clip.frames());
  }
  FallReference r;
  r.pelvis_pos = clip.RootPos(frame);
  r.pelvis_quat = clip.RootQuat(frame).normalized();
  if (clip.has_bodies()) {
    const int torso = clip.BodyIndex("torso_link");
    if (torso >= 0) r.torso_quat = clip.BodyQuat(frame, torso).normalized();
  }
  return r;
}

FallReference FallReference::FromScene(const Scene& scene) {
  FallReference r;
  r.pelvis_pos = scene.BodyPos(scene.ids().bodies.pelvis);
  r.pelvis_quat = scene.BodyQuat(scene.ids().bodies.pelvis);
  r.torso_quat = scene.BodyQuat(scene.ids().bodies.torso);
  return r;
}

FallCheck FallDetector::Check(const Scene& scene, const FallReference& ref) const {
  FallCheck c;
  const int pelvis = scene.ids().bodies.pelvis;
  c.pelvis_drop = ref.pelvis_pos.z() - scene.BodyPos(pelvis).z();
  c.pelvis_angle_error = OrientationError(scene.BodyQuat(pelvis), ref.pelvis_quat);
  if (ref.torso_quat && thresholds_.check_torso) {
    c.torso_angle_error =
        OrientationError(scene.BodyQuat(scene.ids().bodies.torso), *ref.torso_quat);
  }
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double max_deg = thresholds_.max_orientation_error * kDeg;
  if (c.pelvis_drop > thresholds_.pelvis_drop) {
    c.reason = fmt::format("pelvis {:.3f} m below the reference (> {:.3f})", c.pelvis_drop,
                           thresholds_.pelvis_drop);
  } else if (c.torso_angle_error > thresholds_.max_orientation_error) {
    c.reason = fmt::format("torso orientation {:.1f} deg from the reference (> {:.1f})",
                           c.torso_angle_error * kDeg, max_deg);
  } else if (c.pelvis_angle_error > thresholds_.max_orientation_error) {
    c.reason = fmt::format("pelvis orientation {:.1f} deg from the reference (> {:.1f})",
                           c.pelvis_angle_error * kDeg, max_deg);
  }
  c.fallen = !c.reason.empty();
  return c;
}

}  // namespace dart::sim
