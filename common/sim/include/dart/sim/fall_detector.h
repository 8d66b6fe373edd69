// Fall detection against the reference, not against upright: the shared demo bends down to pick
// the box (torso up to 99 deg from upright, pelvis down to 0.49 m, facts.md), so "fallen" means
// far from where the reference is at the same time: the pelvis more than 0.25 m below the
// reference pelvis, or the pelvis or torso orientation more than 60 deg from the reference's.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <optional>
#include <string>

#include "dart/motion/clip.h"
#include "dart/sim/scene.h"

namespace dart::sim {

struct FallThresholds {
  double pelvis_drop = 0.25;                                       // m below the reference pelvis
  double max_orientation_error = 60.0 * std::numbers::pi / 180.0;  // rad, pelvis and torso
  bool check_torso = true;
};

// The reference pose at one instant.
struct FallReference {
  Eigen::Vector3d pelvis_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond pelvis_quat = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Quaterniond> torso_quat;  // checked when present

  // Frame `frame` of a clip: the root pose, the torso from body_quat_w ("torso_link") when the
  // clip has bodies. Throws dart::Error for a frame out of range.
  static FallReference FromClip(const motion::Clip& clip, int frame);
  // The scene's current pelvis and torso (e.g. the pose a hold test starts from).
  static FallReference FromScene(const Scene& scene);
};

struct FallCheck {
  bool fallen = false;
  std::string reason;  // empty when not fallen, e.g. "pelvis 0.31 m below the reference (> 0.25)"
  double pelvis_drop = 0.0;         // m, reference z - simulated z
  double pelvis_angle_error = 0.0;  // rad
  double torso_angle_error = 0.0;   // rad (0 without a torso reference)
};

// Angle (rad, 0..pi) of the rotation between two orientations.
double OrientationError(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

class FallDetector {
 public:
  explicit FallDetector(FallThresholds thresholds = {}) : thresholds_(thresholds) {}
  const FallThresholds& thresholds() const { return thresholds_; }
  FallCheck Check(const Scene& scene, const FallReference& reference) const;

 private:
  FallThresholds thresholds_;
};

}  // namespace dart::sim
