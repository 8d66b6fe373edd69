// The kinematic quality measures on the shared demo and on copies of it with one defect each: a
// sliding stance, joints beyond their limits, a box floating away from the hands.
#include "dart/generator_eval/quality.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::generator_eval {
namespace {

struct Fixture {
  robot::RobotModel robot = robot::RobotModel::Load();
  std::unique_ptr<tasks::Task> task = tasks::LoadTask("pick_place");
  motion::Clip demo = motion::ReadClip(test_support::DemoNpz());
};
const Fixture& F() {
  static const Fixture f;
  return f;
}

void Print(const char* what, const ClipQuality& q) {
  std::printf(
      "measured %s: length %.2f s, drift %.4f m, sliding %.3f m, penetration %.4f m, flight %.0f, "
      "joint limits %.0f, hand-box %.3f m over %.0f airborne frames, unsupported %.0f, ZMP %.3f "
      "m, residual %.1f N, torque excess %.1f N m\n",
      what, q.duration_s, q.foot_drift, q.sliding_total, q.penetration, q.flight_frames,
      q.joint_limit_violations, q.hand_box_distance, q.airborne_frames, q.box_airborne_unsupported,
      q.zmp_outside, q.residual_force, q.torque_excess);
}

TEST(ClipQuality, TheDemoAndOneDefectAtATime) {
  const ClipQuality clean = MeasureQuality(F().demo, *F().task, F().robot);
  Print("demo", clean);
  EXPECT_NEAR(clean.duration_s, 6.48, 1e-9);
  // The demo lifts its box for about 200 frames (the Table II H-o test counts 204) and holds it.
  EXPECT_GT(clean.airborne_frames, 150);
  EXPECT_EQ(clean.box_airborne_unsupported, 0);

  // Joints beyond their limits in 5 frames: exactly 5 more entries.
  motion::Clip limits = F().demo;
  for (int t = 100; t < 105; ++t) limits.joint_pos(t, 3) = 10.0;  // left knee
  const ClipQuality ql = MeasureQuality(limits, *F().task, F().robot);
  EXPECT_EQ(ql.joint_limit_violations, clean.joint_limit_violations + 5);

  // The box 1.5 m above the floor, 3 m away, for 10 frames: airborne without a hand.
  motion::Clip floating = F().demo;
  for (int t = 20; t < 30; ++t) {
    floating.object_pos.row(t) = Eigen::RowVector3d(3.0, 3.0, 1.5);
  }
  const ClipQuality qf = MeasureQuality(floating, *F().task, F().robot);
  EXPECT_EQ(qf.box_airborne_unsupported, clean.box_airborne_unsupported + 10);

  // The whole robot gliding 0.5 m forward over the first 2.5 s (0.2 m/s, below the stance speed
  // of dart feasibility, so that the soles count as sliding stance, not as flight).
  motion::Clip gliding = F().demo;
  for (int t = 0; t < gliding.frames(); ++t) gliding.root_pos(t, 0) += 0.004 * std::min(t, 125);
  const ClipQuality qg = MeasureQuality(gliding, *F().task, F().robot);
  Print("gliding demo", qg);
  // Measured: total stance sliding 0.269 -> 0.713 m. The per-segment drift of the 1 cm rule
  // hardly moves (0.420 -> 0.443 m): the demo's walk already keeps its soles that low.
  EXPECT_GT(qg.sliding_total, clean.sliding_total + 0.33);
  EXPECT_GE(qg.foot_drift, clean.foot_drift);

  const ClipQuality mean = MeanQuality({clean, ql});
  EXPECT_DOUBLE_EQ(mean.joint_limit_violations, clean.joint_limit_violations + 2.5);
  test_support::ExpectError(
      [&] { MeasureQuality(motion::SliceFrames(F().demo, 0, 1), *F().task, F().robot); },
      {"at least 2 frames"});
}

}  // namespace
}  // namespace dart::generator_eval
