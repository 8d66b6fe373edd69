// The kick seed script (the registry: dart/seeds/seed_scripts.h; docs/seeds.md).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "../script.h"
#include "dart/core/error.h"

namespace dart::seeds {
namespace {

// Kick: the robot stands behind the box (right sole behind its centre, toe kick_standoff from
// the rear face), shifts its weight to the left foot, swings the right foot back, strikes the
// rear face with the inner side of the foot (toes out by kick_foot_yaw), follows through and
// puts the foot back. The strike is sized by physics: a box that slides a distance D on a floor
// of friction mu leaves at v0 = sqrt(2 mu g D) and stops after 2 D / v0 s, so the foot meets the
// face at kick_speed_ratio x v0 (a cosine ramp from the backswing to kick_follow past the
// contact), and the box path decelerates at mu g from v0 (what physics does if the foot
// launches it at v0).
void KickScript(const ScriptContext& c, Authored& a, const ComPath&) {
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

}  // namespace

SeedScript KickSeedScript() {
  return {
      "kick",           "stand, weight shift, kick back, strike (sized by physics), return, settle",
      GoalForm::kPolar, {{1.0, 20.0}, {1.33, -30.0}, {1.67, 10.0}, {2.0, -15.0}},
      KickScript,       nullptr};
}

}  // namespace dart::seeds
