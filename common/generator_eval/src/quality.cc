#include "dart/generator_eval/quality.h"

#include <cmath>

#include "dart/core/error.h"
#include "dart/seeds/seed_check.h"

namespace dart::generator_eval {
namespace {

// The box counts as airborne (held, for the hand check) this far above its start height (m): the
// rule of the Table II H-o metric and of dart feasibility.
constexpr double kAirborneMargin = 0.03;

}  // namespace

ClipQuality MeasureQuality(const motion::Clip& clip, const tasks::Task& task,
                           const robot::RobotModel& robot) {
  if (clip.frames() < 2) Fail("clip quality: a clip needs at least 2 frames");
  motion::Clip labelled = clip;
  // One rule for seeds and generated clips: stance by the 1 cm rule of the seed check (no
  // foot-floor columns), holding while the box is airborne.
  labelled.contact_names.clear();
  labelled.contacts.resize(clip.frames(), 0);
  int airborne = 0;
  if (clip.has_object()) {
    labelled.contact_names = {"left_hand_box", "right_hand_box"};
    labelled.contacts.setZero(clip.frames(), 2);
    const double rest = clip.ObjectPos(0).z() + kAirborneMargin;
    for (int t = 0; t < clip.frames(); ++t) {
      if (clip.ObjectPos(t).z() > rest) {
        labelled.contacts.row(t).setOnes();
        ++airborne;
      }
    }
  }
  const seeds::SeedCheck c = seeds::CheckSeedClip(labelled, task, robot, "clip");
  ClipQuality q;
  q.duration_s = clip.duration();
  q.foot_drift = c.foot_sliding;
  q.sliding_total = c.feasibility.total_sliding;
  q.penetration = c.penetration;
  q.flight_frames = c.feasibility.flight_frames;
  q.joint_limit_violations = c.joint_limit_violations;
  q.hand_box_distance = c.hand_box_distance;
  q.airborne_frames = airborne;
  q.box_airborne_unsupported = c.box_airborne_unsupported;
  q.zmp_outside =
      std::isfinite(c.feasibility.max_zmp_outside) ? c.feasibility.max_zmp_outside : 0.0;
  q.residual_force = c.feasibility.max_residual_force;
  q.residual_moment = c.feasibility.max_residual_moment;
  q.torque_excess = c.feasibility.max_torque_excess;
  q.infeasible_fraction = c.feasibility.InfeasibleFraction();
  return q;
}

ClipQuality MeanQuality(const std::vector<ClipQuality>& clips) {
  ClipQuality m;
  if (clips.empty()) return m;
  for (const ClipQuality& q : clips) {
    m.duration_s += q.duration_s;
    m.foot_drift += q.foot_drift;
    m.sliding_total += q.sliding_total;
    m.penetration += q.penetration;
    m.flight_frames += q.flight_frames;
    m.joint_limit_violations += q.joint_limit_violations;
    m.hand_box_distance += q.hand_box_distance;
    m.airborne_frames += q.airborne_frames;
    m.box_airborne_unsupported += q.box_airborne_unsupported;
    m.zmp_outside += q.zmp_outside;
    m.residual_force += q.residual_force;
    m.residual_moment += q.residual_moment;
    m.torque_excess += q.torque_excess;
    m.infeasible_fraction += q.infeasible_fraction;
  }
  const double n = static_cast<double>(clips.size());
  m.duration_s /= n;
  m.foot_drift /= n;
  m.sliding_total /= n;
  m.penetration /= n;
  m.flight_frames /= n;
  m.joint_limit_violations /= n;
  m.hand_box_distance /= n;
  m.airborne_frames /= n;
  m.box_airborne_unsupported /= n;
  m.zmp_outside /= n;
  m.residual_force /= n;
  m.residual_moment /= n;
  m.torque_excess /= n;
  m.infeasible_fraction /= n;
  return m;
}

nlohmann::json ClipQuality::ToJson() const {
  return {{"duration_s", duration_s},
          {"foot_drift_m", foot_drift},
          {"sliding_total_m", sliding_total},
          {"penetration_m", penetration},
          {"flight_frames", flight_frames},
          {"joint_limit_violations", joint_limit_violations},
          {"hand_box_distance_m", hand_box_distance},
          {"airborne_frames", airborne_frames},
          {"box_airborne_unsupported_frames", box_airborne_unsupported},
          {"zmp_outside_m", zmp_outside},
          {"residual_force_n", residual_force},
          {"residual_moment_nm", residual_moment},
          {"torque_excess_nm", torque_excess},
          {"infeasible_fraction", infeasible_fraction}};
}

}  // namespace dart::generator_eval
