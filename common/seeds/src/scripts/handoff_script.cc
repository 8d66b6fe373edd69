// The hand-off seed script (the registry: dart/seeds/seed_scripts.h; docs/seeds.md).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "../script.h"

namespace dart::seeds {
namespace {

// Hand-off: the robot walks up to the box, crouches, palms on the side faces, lifts it and
// presents it at the goal height and horizontal distance from the pelvis, held to the end.
void HandoffScript(const ScriptContext& c, Authored& a, const ComPath& com) {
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

// The presenting point moves along the pelvis -> box line until the distance is the goal's
// (secant steps on the scalar correction; the pelvis moves with the box, so the distance does
// not follow the correction one to one).
class PresentingDistance : public GoalCorrection {
 public:
  bool Next(const motion::Clip& clip, const Eigen::VectorXd& goal, const SeedOptions& options,
            int iteration, ScriptContext& context) override {
    const int last = clip.frames() - 1;
    const Eigen::Vector2d pelvis = clip.RootPos(last).head<2>();
    const Eigen::Vector2d box = clip.ObjectPos(last).head<2>();
    if (iteration == 0) u_ = (box - pelvis).normalized();
    const double err = goal[1] - (box - pelvis).norm();
    if (std::abs(err) < 0.25 * options.goal_tolerance) return true;
    double next = corr_ + 0.5 * err;
    if (iteration > 0 && std::abs(err - prev_err_) > 1e-6) {
      next = corr_ - err * (corr_ - prev_corr_) / (err - prev_err_);
    }
    prev_corr_ = corr_;
    prev_err_ = err;
    corr_ = std::clamp(next, -0.3, 0.3);
    context.present_correction = corr_ * u_;
    return false;
  }

 private:
  double corr_ = 0.0, prev_corr_ = 0.0, prev_err_ = 0.0;
  Eigen::Vector2d u_ = Eigen::Vector2d::UnitX();
};

std::unique_ptr<GoalCorrection> NewPresentingDistance() {
  return std::make_unique<PresentingDistance>();
}

}  // namespace

SeedScript HandoffSeedScript() {
  return {"handoff",
          "stand, approach, reach, grip, lift, present (held to the end)",
          GoalForm::kHeightDistance,
          {{0.95, 0.35}, {1.05, 0.4}},
          HandoffScript,
          NewPresentingDistance};
}

}  // namespace dart::seeds
