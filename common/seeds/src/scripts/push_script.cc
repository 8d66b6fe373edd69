// The push seed script (the registry: dart/seeds/seed_scripts.h; docs/seeds.md).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "../script.h"

namespace dart::seeds {
namespace {

// Push: the robot walks up behind the box (at the seed origin, its rear face towards the goal),
// crouches, puts both palms on the rear face, walks to the goal pushing it (the box slides on
// the floor along the straight line, following the robot's CoM progress), releases, stands.
void PushScript(const ScriptContext& c, Authored& a, const ComPath& com) {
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

}  // namespace

SeedScript PushSeedScript() {
  return {"push",
          "stand, approach (walk), reach, push (walk the goal distance), release, settle",
          GoalForm::kPolar,
          {{1.0, 20.0}, {1.33, -30.0}, {1.67, 10.0}, {2.0, -15.0}},
          PushScript,
          nullptr};
}

}  // namespace dart::seeds
