// The pick-and-place seed script (the registry: dart/seeds/seed_scripts.h; docs/seeds.md).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "../script.h"

namespace dart::seeds {
namespace {

// Pick-and-place: the robot walks up to the box, crouches, palms on the side faces, lifts it,
// carries it by the goal displacement (sideways steps at the start heading), puts it down,
// releases and stands up.
void PickPlaceScript(const ScriptContext& c, Authored& a, const ComPath& com) {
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

}  // namespace

SeedScript PickPlaceSeedScript() {
  return {
      "pick_place",     "stand, approach, reach, grip, lift, carry (walk), lower, release, settle",
      GoalForm::kPolar, {{1.0, 20.0}, {1.33, -30.0}, {1.67, 10.0}, {2.0, -15.0}},
      PickPlaceScript,  nullptr};
}

}  // namespace dart::seeds
