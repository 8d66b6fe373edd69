// The keyframe machinery the seed scripts share: cosine ramps, piecewise keys, yaw rotations and
// the robot's end-effector names (private to the library).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace dart::seeds {

inline constexpr int kLeft = 0, kRight = 1;
inline constexpr const char* kSole[2] = {"left_foot", "right_foot"};
inline constexpr const char* kPalm[2] = {"left_palm", "right_palm"};
// Half length of the sole box in front of the sole site (configs/robots/g1_29dof_robot.xml).
inline constexpr double kToe = 0.09;

// Smooth 0 -> 1 (cosine) over [a, b].
inline double Ramp(double t, double a, double b) {
  if (t <= a) return 0.0;
  if (t >= b) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - a) / (b - a));
}

inline Eigen::Matrix2d Rot2(double yaw) {
  Eigen::Matrix2d r;
  r << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return r;
}
inline Eigen::Quaterniond YawQuat(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

// Piecewise values between keys (time, value), cosine-blended, held outside.
template <typename V>
class Keys {
 public:
  explicit Keys(V initial) { keys_.push_back({0.0, initial}); }
  // The value holds until t, then blends to v over [t, t + d].
  void To(double t, double d, V v) {
    keys_.push_back({t, keys_.back().second});
    keys_.push_back({t + d, v});
  }
  V At(double t) const {
    if (t <= keys_.front().first) return keys_.front().second;
    for (size_t i = 1; i < keys_.size(); ++i) {
      if (t <= keys_[i].first) {
        const auto& [t0, v0] = keys_[i - 1];
        const auto& [t1, v1] = keys_[i];
        const double s = t1 > t0 ? Ramp(t, t0, t1) : 1.0;
        return v0 + s * (v1 - v0);
      }
    }
    return keys_.back().second;
  }
  V Max() const {
    V m = keys_.front().second;
    for (const auto& k : keys_) m = std::max(m, k.second);
    return m;
  }

 private:
  std::vector<std::pair<double, V>> keys_;
};

}  // namespace dart::seeds
