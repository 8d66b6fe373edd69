// The footstep plan of a seed script: steps at a fixed heading, swings (optionally through via
// points, as the kick's), the ZMP reference and the named phases (private to the library).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "dart/seeds/seed_options.h"
#include "keyframes.h"

namespace dart::seeds {

// One swing of a sole: from -> to over [t0, t1] (xy cosine blend, half-sine lift), or through
// `via` points (phase in [0, 1], position) when given.
struct Swing {
  int foot = kRight;
  double t0 = 0, t1 = 0;
  Eigen::Vector3d from, to;
  Eigen::Vector2d stance;  // the other sole's xy (ZMP target)
  double height = 0;
  std::vector<std::pair<double, Eigen::Vector3d>> via;
  std::vector<double> via_yaw;  // sole yaw offsets (rad) at the via points; 0 at the ends
  bool linear_via = false;
};

struct Phase {
  std::string name;
  double t0 = 0, t1 = 0;
};

// The footstep plan and the phases of a script.
class Gait {
 public:
  Gait(const GaitOptions& o, Eigen::Vector2d centre, double yaw, double width, double sole_z,
       Eigen::Vector2d com_offset)
      : o_(o), yaw_(yaw), width_(width), sole_z_(sole_z), com_offset_(com_offset) {
    const Eigen::Vector2d lateral = Lateral();
    feet_[kLeft] = centre + 0.5 * width * lateral;
    feet_[kRight] = centre - 0.5 * width * lateral;
  }

  double t() const { return t_; }
  double yaw() const { return yaw_; }
  Eigen::Vector2d Heading() const { return {std::cos(yaw_), std::sin(yaw_)}; }
  Eigen::Vector2d Lateral() const { return {-std::sin(yaw_), std::cos(yaw_)}; }
  // Where the ZMP rests in double support (feet middle + the default pose's CoM offset).
  Eigen::Vector2d Mid() const {
    return 0.5 * (feet_[kLeft] + feet_[kRight]) + Rot2(yaw_) * com_offset_;
  }
  Eigen::Vector2d Centre() const { return 0.5 * (feet_[kLeft] + feet_[kRight]); }
  Eigen::Vector2d Foot(int f) const { return feet_[f]; }
  const std::vector<Phase>& phases() const { return phases_; }
  const std::vector<Swing>& swings() const { return swings_; }

  // A phase of `d` seconds with the feet still.
  void Stand(double d, const std::string& name) {
    Begin(name);
    t_ += d;
    End();
  }
  // Steps of the gait centre by `displacement` (world x-y) at the current heading: n steps of
  // at most step_length, then a closing step; the first foot is the one on the side of the
  // lateral motion.
  void Walk(const Eigen::Vector2d& displacement, const std::string& name);
  // A swing of foot f to `to` over `d` seconds (through `via` if not empty), with the weight
  // shifted to the other foot first.
  void AddSwing(int f, const Eigen::Vector2d& to, double d, double height,
                std::vector<std::pair<double, Eigen::Vector3d>> via, bool linear);

  // The ZMP reference at time t.
  Eigen::Vector2d ZmpAt(double t) const;

  // Sole site position of foot f at time t and whether it is in stance.
  std::pair<Eigen::Vector3d, bool> FootAt(int f, double t) const;

  // Sole yaw offsets at the last swing's via points.
  void SetViaYaw(std::vector<double> yaw) { swings_.back().via_yaw = std::move(yaw); }
  // Sole yaw offset (rad, about the heading) of foot f at time t.
  double FootYawAt(int f, double t) const;
  // Names [t0, t1] for error messages (e.g. the sub-phases of a swing).
  void Mark(const std::string& name, double t0, double t1) { phases_.push_back({name, t0, t1}); }
  void SaveInitialFeet() { init_feet_[kLeft] = feet_[kLeft], init_feet_[kRight] = feet_[kRight]; }

 private:
  void Begin(const std::string& name) { phases_.push_back({name, t_, t_}); }
  void End() { phases_.back().t1 = t_; }

  GaitOptions o_;
  double yaw_, width_, sole_z_;
  Eigen::Vector2d com_offset_;
  Eigen::Vector2d feet_[2];
  Eigen::Vector2d init_feet_[2];
  double t_ = 0.0;
  std::vector<Swing> swings_;
  std::vector<Phase> phases_;
};

// The name of the phase at time t (the last one after the end).
std::string PhaseAt(const std::vector<Phase>& phases, double t);

}  // namespace dart::seeds
