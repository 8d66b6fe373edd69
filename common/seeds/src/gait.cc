#include "gait.h"

#include <cmath>
#include <numbers>

namespace dart::seeds {

void Gait::Walk(const Eigen::Vector2d& displacement, const std::string& name) {
  Begin(name);
  const double length = displacement.norm();
  if (length < 1e-6) {
    t_ += o_.double_support;
    End();
    return;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(length / o_.step_length - 1e-9)));
  const Eigen::Vector2d v = displacement / n;
  const int first = v.dot(Lateral()) > 1e-9 ? kLeft : kRight;
  const Eigen::Vector2d c0 = Centre();
  const Eigen::Vector2d lateral = Lateral();
  t_ += o_.weight_shift;
  for (int i = 1; i <= n + 1; ++i) {
    const int f = (i % 2 == 1) ? first : 1 - first;
    const Eigen::Vector2d c = c0 + std::min(i, n) * v;
    const Eigen::Vector2d to = c + (f == kLeft ? 0.5 : -0.5) * width_ * lateral;
    if (i > 1) t_ += o_.double_support;
    AddSwing(f, to, o_.single_support, o_.swing_height, {}, false);
  }
  t_ += o_.weight_shift;
  End();
}

void Gait::AddSwing(int f, const Eigen::Vector2d& to, double d, double height,
                    std::vector<std::pair<double, Eigen::Vector3d>> via, bool linear) {
  Swing s;
  s.foot = f;
  s.t0 = t_;
  s.t1 = t_ + d;
  s.from = Eigen::Vector3d(feet_[f].x(), feet_[f].y(), sole_z_);
  s.to = Eigen::Vector3d(to.x(), to.y(), sole_z_);
  s.stance = feet_[1 - f];
  s.height = height;
  s.via = std::move(via);
  s.via_yaw.assign(s.via.size(), 0.0);
  s.linear_via = linear;
  swings_.push_back(std::move(s));
  feet_[f] = to;
  t_ += d;
}

Eigen::Vector2d Gait::ZmpAt(double t) const {
  // Keys: the stance keys of the swings; between two swings further apart than two weight
  // shifts (or before the first / after the last) the ZMP rests at the middle of the feet.
  if (swings_.empty()) return Mid();
  auto mid_after = [&](size_t i) {  // feet middle after swing i (-1: before all)
    Eigen::Vector2d l = init_feet_[kLeft], r = init_feet_[kRight];
    for (size_t k = 0; k <= i && i != static_cast<size_t>(-1); ++k) {
      (swings_[k].foot == kLeft ? l : r) = swings_[k].to.head<2>();
    }
    return Eigen::Vector2d(0.5 * (l + r) + Rot2(yaw_) * com_offset_);
  };
  const double ws = o_.weight_shift;
  if (t <= swings_.front().t0) {
    const Eigen::Vector2d m = mid_after(static_cast<size_t>(-1));
    return m + Ramp(t, swings_.front().t0 - ws, swings_.front().t0) * (swings_.front().stance - m);
  }
  for (size_t i = 0; i < swings_.size(); ++i) {
    const Swing& s = swings_[i];
    if (t <= s.t1) return s.stance;
    const bool last = i + 1 == swings_.size();
    const double next_t0 = last ? 1e18 : swings_[i + 1].t0;
    if (t > next_t0) continue;
    const Eigen::Vector2d next = last ? mid_after(i) : swings_[i + 1].stance;
    if (last || next_t0 - s.t1 > 2 * ws + 1e-9) {
      const Eigen::Vector2d m = mid_after(i);
      if (t <= s.t1 + ws) return s.stance + Ramp(t, s.t1, s.t1 + ws) * (m - s.stance);
      if (last || t <= next_t0 - ws) return m;
      return m + Ramp(t, next_t0 - ws, next_t0) * (next - m);
    }
    return s.stance + Ramp(t, s.t1, next_t0) * (next - s.stance);
  }
  return mid_after(swings_.size() - 1);
}

std::pair<Eigen::Vector3d, bool> Gait::FootAt(int f, double t) const {
  Eigen::Vector3d p(init_feet_[f].x(), init_feet_[f].y(), sole_z_);
  for (const Swing& s : swings_) {
    if (s.foot != f) continue;
    if (t >= s.t1) {
      p = s.to;
      continue;
    }
    if (t <= s.t0) break;
    const double u = (t - s.t0) / (s.t1 - s.t0);
    if (s.via.empty()) {
      Eigen::Vector3d q = s.from + Ramp(u, 0, 1) * (s.to - s.from);
      q.z() += s.height * std::sin(std::numbers::pi * u);
      return {q, false};
    }
    std::vector<std::pair<double, Eigen::Vector3d>> pts = {{0.0, s.from}};
    pts.insert(pts.end(), s.via.begin(), s.via.end());
    pts.push_back({1.0, s.to});
    for (size_t k = 1; k < pts.size(); ++k) {
      if (u <= pts[k].first) {
        const double a = pts[k - 1].first, b = pts[k].first;
        const double w = s.linear_via && k == 2 ? (u - a) / (b - a) : Ramp(u, a, b);
        return {pts[k - 1].second + w * (pts[k].second - pts[k - 1].second), false};
      }
    }
    return {s.to, false};
  }
  return {p, true};
}

double Gait::FootYawAt(int f, double t) const {
  for (const Swing& s : swings_) {
    if (s.foot != f || t <= s.t0 || t >= s.t1 || s.via.empty()) continue;
    const double u = (t - s.t0) / (s.t1 - s.t0);
    std::vector<std::pair<double, double>> pts = {{0.0, 0.0}};
    for (size_t k = 0; k < s.via.size(); ++k) pts.push_back({s.via[k].first, s.via_yaw[k]});
    pts.push_back({1.0, 0.0});
    for (size_t k = 1; k < pts.size(); ++k) {
      if (u <= pts[k].first) {
        return pts[k - 1].second +
               Ramp(u, pts[k - 1].first, pts[k].first) * (pts[k].second - pts[k - 1].second);
      }
    }
  }
  return 0.0;
}

std::string PhaseAt(const std::vector<Phase>& phases, double t) {
  for (const Phase& p : phases) {
    if (t >= p.t0 - 1e-9 && t <= p.t1 + 1e-9) return p.name;
  }
  return phases.empty() ? "?" : phases.back().name;
}

}  // namespace dart::seeds
