#include "dart/seeds/seed_maker.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <ranges>

#include "dart/balance/preview_controller.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/object_metadata.h"
#include "dart/tasks/task_registry.h"

namespace dart::seeds {
namespace {

constexpr int kLeft = 0, kRight = 1;
const char* const kSole[2] = {"left_foot", "right_foot"};
const char* const kPalm[2] = {"left_palm", "right_palm"};
// Half length of the sole box in front of the sole site (configs/robots/g1_29dof_robot.xml).
constexpr double kToe = 0.09;

// Smooth 0 -> 1 (cosine) over [a, b].
double Ramp(double t, double a, double b) {
  if (t <= a) return 0.0;
  if (t >= b) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - a) / (b - a));
}

Eigen::Matrix2d Rot2(double yaw) {
  Eigen::Matrix2d r;
  r << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return r;
}
Eigen::Quaterniond YawQuat(double yaw) {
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
  void Walk(const Eigen::Vector2d& displacement, const std::string& name) {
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
  // A swing of foot f to `to` over `d` seconds (through `via` if not empty), with the weight
  // shifted to the other foot first.
  void AddSwing(int f, const Eigen::Vector2d& to, double d, double height,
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

  // The ZMP reference at time t.
  Eigen::Vector2d ZmpAt(double t) const {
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
      return m +
             Ramp(t, swings_.front().t0 - ws, swings_.front().t0) * (swings_.front().stance - m);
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

  // Sole site position of foot f at time t and whether it is in stance.
  std::pair<Eigen::Vector3d, bool> FootAt(int f, double t) const {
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

  // Sole yaw offsets at the last swing's via points.
  void SetViaYaw(std::vector<double> yaw) { swings_.back().via_yaw = std::move(yaw); }
  // Sole yaw offset (rad, about the heading) of foot f at time t.
  double FootYawAt(int f, double t) const {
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

// What the script says about the box and the hands, per time, given the total CoM path.
struct Channels {
  Keys<double> crouch{0.0};  // m, CoM lowered
  Keys<double> engage{0.0};  // 0: hands free, 1: hands on the box
  Keys<double> lean{0.0};    // m, ZMP reference moved forward (towards the toes)
  Keys<double> hinge{0.0};   // rad, pelvis pitched forward (bending from the hips)
  // Box centre and yaw at time t (frame index k for the CoM path).
  std::function<Eigen::Vector3d(double t, int k)> box_pos;
  double box_yaw = 0.0;
  // Palm points in the box frame (x along the heading, z up, from the centre).
  Eigen::Vector3d palm_on_box[2];
  // The faces' outward normals there (box frame): the palms come in and leave along them.
  Eigen::Vector3d palm_normal[2] = {Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  // Airborne: the box's weight is on the hands at time t.
  std::function<bool(double t)> carried = [](double) { return false; };
  // 0..1: how much of the box's weight the robot's CoM balances (ramped over lift and lower).
  Keys<double> load{0.0};
};

// The default pose's geometry.
struct Nominal {
  Eigen::VectorXd q0;
  Eigen::Vector3d com;
  Eigen::Vector2d com_offset;   // CoM xy - feet middle xy
  Eigen::Vector3d palm_rel[2];  // palm - CoM (xy), palm z absolute
  Eigen::Vector3d pelvis_rel;   // pelvis - CoM (xy), pelvis z absolute
  double sole_z = 0, width = 0;
  Eigen::Quaterniond sole_q[2];
  Eigen::Quaterniond palm_q[2];
  double robot_mass = 0;
};

Nominal MakeNominal(const robot::RobotModel& robot, const kinematics::WholeBodyIk& ik,
                    const GaitOptions& gait) {
  Nominal n;
  n.q0 = robot.DefaultQpos();
  n.com = ik.Com(n.q0);
  const Eigen::Vector3d l = ik.SitePosition(n.q0, kSole[kLeft]);
  const Eigen::Vector3d r = ik.SitePosition(n.q0, kSole[kRight]);
  n.com_offset = n.com.head<2>() - 0.5 * (l + r).head<2>();
  n.sole_z = 0.5 * (l.z() + r.z());
  n.width = gait.step_width > 0 ? gait.step_width : (l - r).head<2>().norm();
  for (int h = 0; h < 2; ++h) {
    const Eigen::Vector3d p = ik.SitePosition(n.q0, kPalm[h]);
    n.palm_rel[h] = Eigen::Vector3d(p.x() - n.com.x(), p.y() - n.com.y(), p.z());
    n.sole_q[h] = ik.SiteOrientation(n.q0, kSole[h]);
    n.palm_q[h] = ik.SiteOrientation(n.q0, kPalm[h]);
  }
  n.pelvis_rel = Eigen::Vector3d(n.q0[0] - n.com.x(), n.q0[1] - n.com.y(), n.q0[2]);
  n.robot_mass = robot.TotalMass();
  return n;
}

std::string PhaseAt(const std::vector<Phase>& phases, double t) {
  for (const Phase& p : phases) {
    if (t >= p.t0 - 1e-9 && t <= p.t1 + 1e-9) return p.name;
  }
  return phases.empty() ? "?" : phases.back().name;
}

struct Authored {
  std::optional<Gait> gait;
  Channels ch;
  double duration = 0;
};

// The context shared by the task scripts.
struct Context {
  const tasks::Task& task;
  const robot::RobotModel& robot;
  const SeedOptions& o;
  const Nominal& nominal;
  tasks::BoxSpec box;
  Eigen::VectorXd goal;
  // Hand-off: correction of the presenting position (world xy) from the previous solve.
  Eigen::Vector2d present_correction = Eigen::Vector2d::Zero();
};

// The total CoM path of a gait (preview control); filled by Synthesize before the box path is
// queried.
struct ComPath {
  balance::Trajectory2 pos;
  Eigen::Vector2d At(int k) const {
    k = std::clamp(k, 0, static_cast<int>(pos.rows()) - 1);
    return pos.row(k).transpose();
  }
};

using ScriptFn = std::function<void(const Context&, Authored&, const ComPath&)>;

Gait NewGait(const Context& c, const Eigen::Vector2d& centre, double yaw) {
  Gait g(c.o.gait, centre, yaw, c.nominal.width, c.nominal.sole_z, c.nominal.com_offset);
  g.SaveInitialFeet();
  return g;
}

double HalfZ(const Context& c) { return 0.5 * c.box.size.z(); }

// Bending over the box: the CoM lowered, the ZMP leaning towards the toes and the pelvis
// pitched forward blend together to these values over [t, t + d].
void BendTo(Channels& ch, double t, double d, double crouch, double lean, double hinge) {
  ch.crouch.To(t, d, crouch);
  ch.lean.To(t, d, lean);
  ch.hinge.To(t, d, hinge);
}

void GraspPalms(const Context& c, Channels& ch) {
  const double y = 0.5 * c.box.size.y() + c.o.body.hand_offset;
  const double z = c.o.body.grasp_height - HalfZ(c);
  ch.palm_on_box[kLeft] = Eigen::Vector3d(0, y, z);
  ch.palm_on_box[kRight] = Eigen::Vector3d(0, -y, z);
}

// Push: the robot walks up behind the box (at the seed origin, its rear face towards the goal),
// crouches, puts both palms on the rear face, walks to the goal pushing it (the box slides on
// the floor along the straight line, following the robot's CoM progress), releases, stands.
void PushScript(const Context& c, Authored& a, const ComPath& com) {
  const auto& sc = c.o.script;
  const Eigen::Vector2d origin = c.task.spec().seed.origin.value_or(Eigen::Vector2d(0.5, 0.0));
  const Eigen::Vector2d goal = c.goal.head<2>();
  const Eigen::Vector2d d = (goal - origin).normalized();
  const double yaw = std::atan2(d.y(), d.x());
  const double distance = (goal - origin).norm();
  a.gait = NewGait(c, origin - (c.o.body.reach + sc.approach) * d, yaw);
  Gait& g = *a.gait;
  g.Stand(sc.stand, "stand");
  if (sc.approach > 0) g.Walk(sc.approach * d, "approach");
  const double t_reach = g.t();
  g.Stand(sc.reach, "reach");
  const double t_push = g.t();
  g.Walk(distance * d, "push");
  const double t_push_end = g.t();
  g.Stand(sc.push_release, "release");
  g.Stand(sc.settle, "settle");
  a.duration = g.t();
  Channels& ch = a.ch;
  BendTo(ch, t_reach, sc.reach, c.o.body.push_crouch, c.o.body.lean, c.o.body.push_hinge);
  BendTo(ch, t_push_end, sc.push_release, 0.0, 0.0, 0.0);
  ch.engage.To(t_reach, sc.reach, 1.0);
  ch.engage.To(t_push_end, sc.push_release, 0.0);
  ch.box_yaw = yaw;
  const double x = -(0.5 * c.box.size.x() + c.o.body.hand_offset);
  const double z = c.o.body.push_height - HalfZ(c);
  ch.palm_on_box[kLeft] = Eigen::Vector3d(x, c.o.body.push_spread, z);
  ch.palm_on_box[kRight] = Eigen::Vector3d(x, -c.o.body.push_spread, z);
  ch.palm_normal[kLeft] = ch.palm_normal[kRight] = -Eigen::Vector3d::UnitX();
  const double fps = c.o.fps;
  const Eigen::Vector3d start(origin.x(), origin.y(), HalfZ(c));
  ch.box_pos = [=, &com](double t, int) {
    const int k0 = static_cast<int>(std::lround(t_push * fps));
    const int k = static_cast<int>(std::lround(std::min(t, t_push_end) * fps));
    if (t <= t_push || com.pos.rows() == 0) return start;
    const int k1 = static_cast<int>(std::lround(t_push_end * fps));
    const double end = (com.At(k1) - com.At(k0)).dot(d);
    const double s =
        std::clamp((com.At(k) - com.At(k0)).dot(d) + Ramp(t, t_push, t_push_end) * (distance - end),
                   0.0, distance);
    return Eigen::Vector3d(start + s * Eigen::Vector3d(d.x(), d.y(), 0));
  };
}

// Kick: the robot stands behind the box (right sole behind its centre, toe kick_standoff from
// the rear face), shifts its weight to the left foot, swings the right foot back, strikes the
// rear face with the inner side of the foot (toes out by kick_foot_yaw), follows through and
// puts the foot back. The strike is sized by physics: a box that slides a distance D on a floor
// of friction mu leaves at v0 = sqrt(2 mu g D) and stops after 2 D / v0 s, so the foot meets the
// face at kick_speed_ratio x v0 (a cosine ramp from the backswing to kick_follow past the
// contact), and the box path decelerates at mu g from v0 (what physics does if the foot
// launches it at v0).
void KickScript(const Context& c, Authored& a, const ComPath&) {
  const auto& sc = c.o.script;
  const Eigen::Vector2d origin = c.task.spec().seed.origin.value_or(Eigen::Vector2d(0.5, 0.0));
  const Eigen::Vector2d goal = c.goal.head<2>();
  const Eigen::Vector2d d = (goal - origin).normalized();
  const Eigen::Vector2d lat(-d.y(), d.x());
  const double yaw = std::atan2(d.y(), d.x());
  const double distance = (goal - origin).norm();
  if (!(c.box.friction > 0)) {
    Fail("kick seed: the box's friction must be > 0 (the strike speed follows from it; got {})",
         c.box.friction);
  }
  constexpr double kGravity = 9.81;
  const double v0 = std::sqrt(2.0 * c.box.friction * kGravity * distance);  // launch speed
  const double slide = v0 > 0 ? 2.0 * distance / v0 : 0.0;                  // s, until it stops
  const double face = 0.5 * c.box.size.x();
  const Eigen::Vector2d right_sole = origin - (face + sc.kick_standoff + kToe) * d;
  a.gait = NewGait(c, right_sole + 0.5 * c.nominal.width * lat, yaw);
  Gait& g = *a.gait;
  g.Stand(sc.stand + c.o.gait.weight_shift, "stand");
  const Eigen::Vector3d start(right_sole.x(), right_sole.y(), c.nominal.sole_z);
  const Eigen::Vector3d d3(d.x(), d.y(), 0);
  const Eigen::Vector3d back = start - sc.kick_backswing * d3 + Eigen::Vector3d(0, 0, 0.08);
  // The sole site where the foot (turned toes-out by kick_foot_yaw) first touches the rear
  // face: its foremost corner along d lies kToe cos(yaw) + half_width sin(yaw) ahead of the
  // site. Then the end of the follow-through.
  const double half_width = 0.035;  // sole half width (configs/robots/g1_29dof_robot.xml)
  const double reach = kToe * std::cos(sc.kick_foot_yaw) + half_width * std::sin(sc.kick_foot_yaw);
  const Eigen::Vector3d contact(origin.x() - (face + reach) * d.x(),
                                origin.y() - (face + reach) * d.y(),
                                c.nominal.sole_z + sc.kick_height);
  const Eigen::Vector3d through = contact + sc.kick_follow * d3;
  // On the cosine ramp back -> through, the contact is at ramp value f (its share of the way
  // along d), reached at u_c with speed (pi / 2) sin(pi u_c) L / T: T follows from the speed.
  const double length = (through - back).norm();
  const double f = std::clamp((contact - back).dot(d3) / (through - back).dot(d3), 0.01, 0.99);
  const double u_c = std::acos(1.0 - 2.0 * f) / std::numbers::pi;
  const double v_foot = sc.kick_speed_ratio * v0;
  const double strike =
      std::max(0.05, 0.5 * std::numbers::pi * std::sin(std::numbers::pi * u_c) * length / v_foot);
  const double swing = sc.kick_back + strike + sc.kick_return;
  const double u_back = sc.kick_back / swing;
  const double u_strike = (sc.kick_back + strike) / swing;
  const double t_swing = g.t();
  g.AddSwing(kRight, right_sole, swing, 0.0, {{u_back, back}, {u_strike, through}}, false);
  g.SetViaYaw({-sc.kick_foot_yaw, -sc.kick_foot_yaw});
  const double t_hit = t_swing + sc.kick_back + u_c * strike;
  g.Mark("kick back", t_swing, t_swing + sc.kick_back);
  g.Mark("kick strike", t_swing + sc.kick_back, t_swing + sc.kick_back + strike);
  g.Mark("kick return", t_swing + sc.kick_back + strike, g.t());
  g.Stand(std::max(sc.settle, slide - (g.t() - t_hit) + 0.5), "settle");
  a.duration = g.t();
  Channels& ch = a.ch;
  ch.box_yaw = yaw;
  const Eigen::Vector3d box0(origin.x(), origin.y(), HalfZ(c));
  ch.box_pos = [=](double t, int) {
    if (t <= t_hit || slide <= 0) return box0;
    const double u = std::min((t - t_hit) / slide, 1.0);
    const double s = distance * (1.0 - (1.0 - u) * (1.0 - u));
    return Eigen::Vector3d(box0 + s * d3);
  };
}

// The opening of the scripts that pick the box up from the floor (pick-and-place, hand-off):
// the robot at the origin facing +x, the box `reach + approach` ahead; stand, approach, reach,
// grip. Returns the box's floor position (xy) and the reach and lift start times.
struct PickUp {
  Eigen::Vector2d box;
  double t_reach = 0, t_lift = 0;
};

PickUp BeginPickUp(const Context& c, Authored& a) {
  const auto& sc = c.o.script;
  PickUp p;
  p.box = Eigen::Vector2d(c.o.body.reach + sc.approach, 0.0);
  a.gait = NewGait(c, Eigen::Vector2d::Zero(), 0.0);
  Gait& g = *a.gait;
  g.Stand(sc.stand, "stand");
  if (sc.approach > 0) g.Walk(Eigen::Vector2d(sc.approach, 0), "approach");
  p.t_reach = g.t();
  g.Stand(sc.reach, "reach");
  g.Stand(sc.grip, "grip");
  p.t_lift = g.t();
  return p;
}

// Pick-and-place: the robot walks up to the box, crouches, palms on the side faces, lifts it,
// carries it by the goal displacement (sideways steps at the start heading), puts it down,
// releases and stands up.
void PickPlaceScript(const Context& c, Authored& a, const ComPath& com) {
  const auto& sc = c.o.script;
  const auto& b = c.o.body;
  const Eigen::Vector2d disp = c.goal.head<2>();  // start heading = world x
  const PickUp pick = BeginPickUp(c, a);
  const Eigen::Vector2d p0 = pick.box;
  const double t_reach = pick.t_reach, t_lift = pick.t_lift;
  Gait& g = *a.gait;
  // The carry walk starts `carry_overlap` before the lift ends (its first weight shift while the
  // box still rises) and the lowering starts as long before the walk ends.
  const double overlap = std::min({sc.carry_overlap, sc.lift, sc.lower});
  g.Stand(sc.lift - overlap, "lift");
  const double t_carry = g.t();
  g.Walk(disp, "carry");
  const double t_walked = g.t();
  const double t_lower = std::max(t_carry, t_walked - overlap);
  g.Stand(sc.lower - (t_walked - t_lower), "lower");
  const double t_release = g.t();
  g.Stand(sc.release, "release");
  g.Stand(sc.settle, "settle");
  a.duration = g.t();
  Channels& ch = a.ch;
  BendTo(ch, t_reach, sc.reach, b.crouch, b.lean, b.hinge);
  BendTo(ch, t_lift, sc.lift, 0.03, 0.0, 0.0);
  BendTo(ch, t_lower, sc.lower, b.crouch, b.lean, b.hinge);
  BendTo(ch, t_release, sc.release, 0.0, 0.0, 0.0);
  ch.engage.To(t_reach, sc.reach, 1.0);
  ch.engage.To(t_release, sc.release, 0.0);
  GraspPalms(c, ch);
  const double fps = c.o.fps;
  const Eigen::Vector3d rest(p0.x(), p0.y(), HalfZ(c));
  const Eigen::Vector3d up(b.carry_reach - b.reach, 0.0, b.carry_height - HalfZ(c));
  ch.box_pos = [=, &com](double t, int) {
    Eigen::Vector3d p =
        rest + Ramp(t, t_lift, t_lift + sc.lift) * up - Ramp(t, t_lower, t_release) * up;
    if (t > t_carry && com.pos.rows() > 0) {
      const int k0 = static_cast<int>(std::lround(t_carry * fps));
      const int k = static_cast<int>(std::lround(std::min(t, t_walked) * fps));
      const int k1 = static_cast<int>(std::lround(t_walked * fps));
      // The CoM's progress, corrected smoothly so that the carry ends exactly at the goal
      // displacement (the CoM may still lag the last footstep by millimetres).
      const Eigen::Vector2d dc = com.At(k) - com.At(k0);
      const Eigen::Vector2d end = com.At(k1) - com.At(k0);
      p.head<2>() += dc + Ramp(t, t_carry, t_walked) * (disp - end);
    }
    return p;
  };
  ch.carried = [=](double t) { return t > t_lift && t < t_release; };
  ch.load.To(t_lift, sc.lift, 1.0);
  ch.load.To(t_lower, sc.lower, 0.0);
}

// Hand-off: the robot walks up to the box, crouches, palms on the side faces, lifts it and
// presents it at the goal height and horizontal distance from the pelvis, held to the end.
void HandoffScript(const Context& c, Authored& a, const ComPath& com) {
  const auto& sc = c.o.script;
  const auto& b = c.o.body;
  const double height = c.goal[0], distance = c.goal[1];
  const PickUp pick = BeginPickUp(c, a);
  const Eigen::Vector2d p0 = pick.box;
  const double t_reach = pick.t_reach, t_lift = pick.t_lift;
  Gait& g = *a.gait;
  g.Stand(sc.lift, "lift");
  const double t_present = g.t();
  g.Stand(sc.present_hold, "present");
  a.duration = g.t();
  Channels& ch = a.ch;
  BendTo(ch, t_reach, sc.reach, b.crouch, b.lean, b.hinge);
  BendTo(ch, t_lift, sc.lift, 0.0, 0.0, 0.0);
  ch.engage.To(t_reach, sc.reach, 1.0);
  GraspPalms(c, ch);
  const Eigen::Vector3d rest(p0.x(), p0.y(), HalfZ(c));
  const int last = static_cast<int>(std::lround(a.duration * c.o.fps));
  const Eigen::Vector2d correction = c.present_correction;
  const Eigen::Vector3d pelvis_rel = c.nominal.pelvis_rel;
  ch.box_pos = [=, &com](double t, int) {
    Eigen::Vector2d pelvis = com.At(last) + pelvis_rel.head<2>();
    const Eigen::Vector3d present(pelvis.x() + distance + correction.x(),
                                  pelvis.y() + correction.y(), height);
    // The box rises first and comes in towards the body later (present_rise of the lift), so
    // that a box presented close to the chest clears the thighs on its way up.
    const double t_in = t_lift + sc.present_rise * (t_present - t_lift);
    const Eigen::Vector3d d = present - rest;
    const double up = Ramp(t, t_lift, t_present), in = Ramp(t, t_in, t_present);
    return Eigen::Vector3d(rest + Eigen::Vector3d(in * d.x(), in * d.y(), up * d.z()));
  };
  ch.carried = [=](double t) { return t > t_lift; };
  ch.load.To(t_lift, sc.lift, 1.0);
}

ScriptFn FindScript(const std::string& task) {
  if (task == "push") return PushScript;
  if (task == "kick") return KickScript;
  if (task == "pick_place") return PickPlaceScript;
  if (task == "handoff") return HandoffScript;
  Fail("dart seeds: task '{}' has no seed script; the tasks with seeds are {}", task,
       fmt::join(SeedTaskNames(), ", "));
}

struct Synthesized {
  motion::Clip clip;
  std::vector<std::string> frame_phase;
  std::vector<bool> held;  // palms on the box (engage == 1)
  std::vector<bool> carried;
  std::vector<bool> stance[2];
};

std::string GoalText(const Eigen::VectorXd& g) {
  std::vector<std::string> v;
  for (int i = 0; i < g.size(); ++i) v.push_back(fmt::format("{:.3f}", g[i]));
  return fmt::format("({})", fmt::join(v, ", "));
}

Synthesized Synthesize(const Context& c, const ScriptFn& script, const std::string& seed_name) {
  const SeedOptions& o = c.o;
  const Nominal& n = c.nominal;
  Authored a;
  ComPath com;
  script(c, a, com);
  const Gait& g = *a.gait;
  const int frames = static_cast<int>(std::lround(a.duration * o.fps)) + 1;
  const double dt = 1.0 / o.fps;

  // CoM height per frame and the ZMP reference; preview control gives the total CoM x-y.
  Eigen::VectorXd com_z(frames);
  balance::Trajectory2 zmp(frames, 2);
  for (int k = 0; k < frames; ++k) {
    const double t = k * dt;
    com_z[k] = n.com.z() - a.ch.crouch.At(t);
    zmp.row(k) = (g.ZmpAt(t) + a.ch.lean.At(t) * g.Heading()).transpose();
  }
  balance::PreviewParams params;
  params.dt = dt;
  params.preview_time = o.gait.preview_time;
  params.com_height = n.com.z();
  Eigen::VectorXd heights = com_z;
  for (int k = 0; k < frames; ++k) heights[k] = std::round(heights[k] * 100.0) / 100.0;
  balance::AxisStates initial = balance::AxisStates::Zero();
  initial(0, 0) = zmp(0, 0);
  initial(0, 1) = zmp(0, 1);
  const balance::ComTrajectory total =
      balance::PreviewController(params).Filter(zmp, initial, heights);
  com.pos = total.pos;

  // Per frame: box, palms, feet, robot CoM.
  Synthesized s;
  motion::Clip& ref = s.clip;
  ref.fps = o.fps;
  ref.root_pos.resize(frames, 3);
  ref.root_quat.resize(frames, 4);
  ref.joint_pos.resize(frames, 29);
  ref.object_pos.resize(frames, 3);
  ref.object_quat.resize(frames, 4);
  const Eigen::Quaterniond q_yaw = YawQuat(g.yaw());
  const Eigen::Quaterniond box_q = YawQuat(a.ch.box_yaw);
  std::vector<Eigen::Vector3d> palm_target[2], sole_target[2];
  std::vector<double> sole_yaw[2];
  std::vector<double> engage(static_cast<size_t>(frames));
  std::vector<Eigen::Vector3d> robot_com(static_cast<size_t>(frames));
  s.frame_phase.resize(static_cast<size_t>(frames));
  s.held.resize(static_cast<size_t>(frames));
  s.carried.resize(static_cast<size_t>(frames));
  const double m_box = c.box.mass;
  for (int k = 0; k < frames; ++k) {
    const auto uk = static_cast<size_t>(k);
    const double t = k * dt;
    s.frame_phase[uk] = PhaseAt(g.phases(), t);
    const Eigen::Vector3d box = a.ch.box_pos(t, k);
    ref.object_pos.row(k) = box.transpose();
    motion::QuatToWxyz(box_q, &ref.object_quat(k, 0));
    s.carried[uk] = a.ch.carried(t);
    Eigen::Vector2d c_xy = com.At(k);
    {  // the robot's CoM balances the carried box: total = (M c_r + m b) / (M + m)
      const double m = a.ch.load.At(t) * m_box;
      c_xy = ((n.robot_mass + m) * c_xy - m * box.head<2>()) / n.robot_mass;
    }
    robot_com[uk] = Eigen::Vector3d(c_xy.x(), c_xy.y(), com_z[k]);
    const double e = a.ch.engage.At(t);
    engage[uk] = e;
    s.held[uk] = e > 0.999;
    for (int h = 0; h < 2; ++h) {
      const Eigen::Vector2d rel = Rot2(g.yaw()) * n.palm_rel[h].head<2>();
      const Eigen::Vector3d free(c_xy.x() + rel.x(), c_xy.y() + rel.y(),
                                 n.palm_rel[h].z() - a.ch.crouch.At(t));
      const Eigen::Vector3d on = box + box_q * a.ch.palm_on_box[h];
      // Half-way in (or out) the palm is body.pregrasp outside the face: it comes in along
      // the face's normal instead of cutting through the box.
      const Eigen::Vector3d away = o.body.pregrasp * (box_q * a.ch.palm_normal[h]);
      palm_target[h].push_back((1 - e) * free + e * on + 4.0 * e * (1 - e) * away);
      auto [p, stance] = g.FootAt(h, t);
      sole_yaw[h].push_back(g.FootYawAt(h, t));
      sole_target[h].push_back(p);
      s.stance[h].push_back(stance);
    }
    const Eigen::Vector2d pr = Rot2(g.yaw()) * n.pelvis_rel.head<2>();
    ref.root_pos.row(k) = Eigen::RowVector3d(c_xy.x() + pr.x(), c_xy.y() + pr.y(),
                                             n.pelvis_rel.z() - a.ch.crouch.At(t));
    const Eigen::Quaterniond q0(n.q0[3], n.q0[4], n.q0[5], n.q0[6]);
    motion::QuatToWxyz(q_yaw * q0, &ref.root_quat(k, 0));
    ref.joint_pos.row(k) = n.q0.segment<29>(7).transpose();
  }

  // Whole-body IK per frame.
  kinematics::IkOptions iko;
  iko.max_iterations = o.ik.max_iterations;
  const kinematics::WholeBodyIk ik(c.robot, iko);
  const SeedIkOptions& w = o.ik;
  const double hinge_max = a.ch.hinge.Max();
  auto problem = [&](int k, const Eigen::VectorXd& posture) {
    const auto uk = static_cast<size_t>(k);
    kinematics::IkProblem p;
    for (int f = 0; f < 2; ++f) {
      auto pos = kinematics::Target::SitePosition(kSole[f], sole_target[f][uk], w.foot_weight);
      pos.tolerance = w.foot_position_tolerance;
      auto rot = kinematics::Target::SiteOrientation(
          kSole[f], YawQuat(g.yaw() + sole_yaw[f][uk]) * n.sole_q[f], w.foot_weight);
      rot.tolerance = w.foot_orientation_tolerance;
      p.targets.push_back(pos);
      p.targets.push_back(rot);
    }
    auto cm = kinematics::Target::ComXY(robot_com[uk].head<2>(), w.com_weight);
    cm.tolerance = w.com_tolerance;
    p.targets.push_back(cm);
    // The crouch: the CoM height, a preference (the CoM x-y, feet and hands come first).
    auto height = kinematics::Target::Com(robot_com[uk], w.com_height_weight);
    height.tolerance = w.com_height_tolerance;
    p.targets.push_back(height);
    // Upright at the heading, or pitched forward by the script's hinge (its weight blended in).
    const double hinge = a.ch.hinge.At(k * dt);
    const double hinge_share = hinge_max > 0 ? hinge / hinge_max : 0.0;
    const Eigen::Quaterniond q_pelvis =
        q_yaw * Eigen::Quaterniond(Eigen::AngleAxisd(hinge, Eigen::Vector3d::UnitY()));
    auto pelvis = kinematics::Target::BodyOrientation(
        "pelvis", q_pelvis, w.pelvis_weight + hinge_share * (w.hinge_weight - w.pelvis_weight));
    pelvis.tolerance = 10.0;  // a preference, never a failure
    p.targets.push_back(pelvis);
    const double e = engage[uk];
    for (int h = 0; h < 2; ++h) {
      auto palm = kinematics::Target::SitePosition(
          kPalm[h], palm_target[h][uk],
          w.free_hand_weight + e * (w.hand_weight - w.free_hand_weight));
      palm.tolerance = s.held[uk] ? w.hand_tolerance : w.free_hand_tolerance;
      p.targets.push_back(palm);
      if (w.palm_orientation_weight > 0) {  // keeps the arm on one branch (no roll flips)
        auto roll = kinematics::Target::SiteOrientation(kPalm[h], q_yaw * n.palm_q[h],
                                                        w.palm_orientation_weight);
        roll.tolerance = 10.0;
        p.targets.push_back(roll);
      }
    }
    p.posture_reference = posture;
    p.posture_weight = w.posture_weight;
    return p;
  };
  // Frame by frame, warm-started, the posture term pulling towards the previous frame's
  // solution (continuity: one solution branch) moved a little towards the default pose.
  kinematics::ClipIkResult solved;
  solved.clip = ref;
  Eigen::VectorXd q = kinematics::ClipFrameQpos(c.robot, ref, 0);
  for (int k = 0; k < frames; ++k) {
    Eigen::VectorXd posture = q;
    if (k == 0) posture = kinematics::ClipFrameQpos(c.robot, ref, 0);
    posture.tail(29) += w.default_pull * (n.q0.tail(29) - posture.tail(29));
    // Every target is solved to the optimum (solver tolerances tiny: the solve runs until it
    // stalls, so that the motion is smooth rather than stopping at the first pose within
    // tolerance); success is then judged against the seed tolerances (soft targets: never).
    kinematics::IkProblem pr = problem(k, posture);
    std::vector<double> judge;
    for (auto& t : pr.targets) {
      judge.push_back(t.tolerance);
      t.tolerance = 1e-7;
    }
    kinematics::IkResult r = ik.Solve(pr, q);
    r.converged = true;
    for (size_t i = 0; i < r.residuals.size(); ++i) {
      r.residuals[i].tolerance = judge[i];
      r.converged = r.converged && r.residuals[i].met();
    }
    q = r.qpos;
    kinematics::SetClipFrame(c.robot, q, solved.clip, k);
    if (!r.converged) ++solved.failed_frames;
    solved.max_residual = std::max(solved.max_residual, r.MaxResidual());
    solved.frames.push_back(r);
  }
  if (solved.failed_frames > 0) {
    // The worst failed frame (largest residual / tolerance) names its keyframe.
    int worst = -1;
    double worst_ratio = 0.0;
    for (int k = 0; k < frames; ++k) {
      for (const auto& res : solved.frames[static_cast<size_t>(k)].residuals) {
        const double ratio = res.value / res.tolerance;
        if (!res.met() && ratio > worst_ratio) worst_ratio = ratio, worst = k;
      }
    }
    {
      const int k = worst;
      const kinematics::IkResult& r = solved.frames[static_cast<size_t>(k)];
      Fail(
          "seed {} (task {}, goal {}): keyframe '{}' (frame {}, t = {:.2f} s) is not reachable: "
          "IK did not converge after {} iterations: {} ({} of {} frames failed)",
          seed_name, c.task.name(), GoalText(c.goal), s.frame_phase[static_cast<size_t>(k)], k,
          k * dt, r.iterations, kinematics::FormatResiduals(r), solved.failed_frames, frames);
    }
  }
  s.clip = solved.clip;
  s.clip.object_pos = ref.object_pos;
  s.clip.object_quat = ref.object_quat;
  return s;
}

// The filter (optional), the contact columns and, while carried, the box following the palms.
motion::Clip Finish(const tasks::Task& task, const robot::RobotModel& robot,
                    const SeedOptions& options, const Synthesized& s) {
  motion::Clip clip = s.clip;
  clip.metadata["source"] = "dart seeds";
  clip.metadata["task"] = task.name();
  const tasks::BoxSpec& box = *task.spec().box;
  motion::WriteObjectProperties(box.size, box.mass, box.friction, clip);
  const int frames = clip.frames();
  if (options.filter) {
    filter::FilterOptions fo = filter::FilterOptions::FromConfig(
        Config::Load(options.filter_config.empty() ? ConfigPath("filter/default.yaml").string()
                                                   : options.filter_config));
    // The palms are already on the box faces (the script put them there): the filter keeps
    // them where they are instead of re-targeting them on its nearest face.
    fo.hands_on_box = false;
    fo.ik.hand_weight = std::max(fo.ik.hand_weight, options.ik.hand_weight);
    fo.ik.hand_tolerance = std::min(fo.ik.hand_tolerance, options.ik.hand_tolerance);
    clip = filter::FilterReference(clip, robot, fo, box).clip;
  }
  // Contact columns: the filter's stance (when it ran) and the script's holds.
  if (clip.contact_names != filter::FilterContactNames()) {
    clip.contact_names = filter::FilterContactNames();
    clip.contacts = motion::RowMatrix::Zero(frames, 4);
    for (int k = 0; k < frames; ++k) {
      clip.contacts(k, 0) = s.stance[kLeft][static_cast<size_t>(k)] ? 1.0 : 0.0;
      clip.contacts(k, 1) = s.stance[kRight][static_cast<size_t>(k)] ? 1.0 : 0.0;
    }
  }
  for (int k = 0; k < frames; ++k) {
    clip.contacts(k, 2) = clip.contacts(k, 3) = s.held[static_cast<size_t>(k)] ? 1.0 : 0.0;
  }
  // While carried, the box follows the palms (authored box + reached palms - IK palms); after
  // the carry it keeps the last shift in x-y (resting where it was put down).
  const kinematics::WholeBodyIk fk(robot);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  bool carried_before = false;
  for (int k = 0; k < frames; ++k) {
    if (s.carried[static_cast<size_t>(k)]) {
      const Eigen::VectorXd q_out = kinematics::ClipFrameQpos(robot, clip, k);
      const Eigen::VectorXd q_ik = kinematics::ClipFrameQpos(robot, s.clip, k);
      shift.setZero();
      for (int h = 0; h < 2; ++h) {
        shift += 0.5 * (fk.SitePosition(q_out, kPalm[h]) - fk.SitePosition(q_ik, kPalm[h]));
      }
      carried_before = true;
      clip.object_pos.row(k) += shift.transpose();
    } else if (carried_before) {
      clip.object_pos.row(k).head<2>() += shift.head<2>().transpose();
    }
  }
  return clip;
}

}  // namespace

const std::vector<std::string>& SeedTaskNames() {
  static const std::vector<std::string> names(kSeedTasks.begin(), kSeedTasks.end());
  return names;
}

std::vector<Eigen::VectorXd> DefaultSeedGoals(const tasks::Task& task, const SeedOptions& o) {
  std::vector<Eigen::VectorXd> goals;
  const std::string& name = task.name();
  if (name == "handoff") {
    for (const auto& p : o.goals.handoff) goals.push_back(Eigen::Vector2d(p.x(), p.y()));
    return goals;
  }
  const std::vector<Eigen::Vector2d>* polar = nullptr;
  if (name == "push") polar = &o.goals.push;
  if (name == "kick") polar = &o.goals.kick;
  if (name == "pick_place") polar = &o.goals.pick_place;
  if (polar == nullptr) FindScript(name);  // throws
  const Eigen::Vector2d origin = task.spec().seed.origin.value_or(Eigen::Vector2d::Zero());
  for (const auto& p : *polar) {
    const double a = p.y() * std::numbers::pi / 180.0;
    goals.push_back(Eigen::Vector2d(origin + p.x() * Eigen::Vector2d(std::cos(a), std::sin(a))));
  }
  return goals;
}

void RequireSeedGoal(const tasks::Task& task, const Eigen::VectorXd& goal) {
  const tasks::SeedRange& r = task.spec().seed;
  if (goal.size() != task.dims()) {
    Fail("task {}: a goal has {} values ({}), got {}", task.name(), task.dims(),
         fmt::join(task.spec().axes | std::views::transform([](const auto& a) { return a.name; }),
                   ", "),
         goal.size());
  }
  for (int i = 0; i < goal.size(); ++i) {
    if (!std::isfinite(goal[i]) || goal[i] < r.min[i] || goal[i] > r.max[i]) {
      Fail("task {}: seed goal {} = {} is outside the seed range [{}, {}] ({})", task.name(),
           task.spec().axes[static_cast<size_t>(i)].name, goal[i], r.min[i], r.max[i],
           task.spec().file);
    }
  }
  if (r.origin) {
    const double d = (goal.head<2>() - *r.origin).norm();
    if (d < r.distance_min - 1e-9 || d > r.distance_max + 1e-9) {
      Fail(
          "task {}: seed goal {} is {:.3f} m from the seed origin ({}, {}), outside the seed "
          "distance range [{}, {}] m ({})",
          task.name(), GoalText(goal), d, r.origin->x(), r.origin->y(), r.distance_min,
          r.distance_max, task.spec().file);
    }
  }
}

Seed MakeSeed(const tasks::Task& task, const Eigen::VectorXd& goal, const robot::RobotModel& robot,
              const SeedOptions& shared_options, int index) {
  const auto start = std::chrono::steady_clock::now();
  const SeedOptions options = shared_options.ForTask(task.name());
  const ScriptFn script = FindScript(task.name());
  RequireSeedGoal(task, goal);
  if (!task.spec().box) Fail("task {}: has no box; seeds need one", task.name());
  Seed seed;
  seed.name = fmt::format("{}_{:02d}", task.name(), index);
  seed.task = task.name();
  seed.goal = goal;
  const kinematics::WholeBodyIk ik(robot);
  const Nominal nominal = MakeNominal(robot, ik, options.gait);
  Context c{task, robot, options, nominal, *task.spec().box, goal, Eigen::Vector2d::Zero()};
  const int iterations = task.name() == "handoff" ? options.goal_iterations : 1;
  motion::Clip clip;
  // Hand-off: the presenting point moves along the pelvis -> box line until the distance is
  // the goal's (secant steps on the scalar correction; the pelvis moves with the box, so the
  // distance does not follow the correction one to one).
  double corr = 0.0, prev_corr = 0.0, prev_err = 0.0;
  Eigen::Vector2d u = Eigen::Vector2d::UnitX();
  for (int it = 0; it < iterations; ++it) {
    c.present_correction = corr * u;
    const Synthesized s = Synthesize(c, script, seed.name);
    clip = Finish(task, robot, options, s);
    seed.ik_iterations = it + 1;
    if (task.name() != "handoff") break;
    const int last = clip.frames() - 1;
    const Eigen::Vector2d pelvis = clip.RootPos(last).head<2>();
    const Eigen::Vector2d box = clip.ObjectPos(last).head<2>();
    if (it == 0) u = (box - pelvis).normalized();
    const double err = goal[1] - (box - pelvis).norm();
    if (std::abs(err) < 0.25 * options.goal_tolerance) break;
    double next = corr + 0.5 * err;
    if (it > 0 && std::abs(err - prev_err) > 1e-6) {
      next = corr - err * (corr - prev_corr) / (err - prev_err);
    }
    prev_corr = corr;
    prev_err = err;
    corr = std::clamp(next, -0.3, 0.3);
  }
  clip.metadata["seed"] = seed.name;
  clip.metadata["goal"] = GoalText(goal);
  motion::ComputeForwardKinematics(robot.model(), clip);
  motion::ValidateClip(clip, seed.name);
  seed.achieved = task.AchievedGoal(clip);
  const double err = (seed.achieved - goal).norm();
  if (err > options.goal_tolerance) {
    Fail(
        "seed {} (task {}): the clip achieves goal {}, {:.3f} m from the requested {} "
        "(tolerance {} m)",
        seed.name, task.name(), GoalText(seed.achieved), err, GoalText(goal),
        options.goal_tolerance);
  }
  seed.clip = std::move(clip);
  seed.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return seed;
}

std::vector<Seed> MakeSeeds(const tasks::Task& task, const std::vector<Eigen::VectorXd>& goals,
                            const robot::RobotModel& robot, const SeedOptions& options) {
  const std::vector<Eigen::VectorXd> g = goals.empty() ? DefaultSeedGoals(task, options) : goals;
  for (const auto& goal : g) RequireSeedGoal(task, goal);  // all bad goals before any work
  std::vector<Seed> seeds;
  for (size_t i = 0; i < g.size(); ++i) {
    seeds.push_back(MakeSeed(task, g[i], robot, options, static_cast<int>(i)));
  }
  return seeds;
}

std::vector<Seed> MakeDefaultSeeds(const std::string& task_name, const SeedOptions& options) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(task_name);
  const robot::RobotModel robot = robot::RobotModel::Load();
  return MakeSeeds(*task, {}, robot, options);
}

std::vector<std::filesystem::path> WriteSeeds(const std::vector<Seed>& seeds,
                                              const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) Fail("dart seeds: cannot create {}: {}", dir.string(), ec.message());
  std::vector<std::filesystem::path> paths;
  for (const Seed& s : seeds) {
    const std::filesystem::path p = dir / (s.name + ".npz");
    motion::WriteClipNpz(s.clip, p);
    paths.push_back(p);
  }
  return paths;
}

}  // namespace dart::seeds
