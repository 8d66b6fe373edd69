// The whole-body-control tracker in real MuJoCo: it stands with the joint table's real gains
// where PD playback falls, it takes the stance schedule from the reference's contact columns when
// it has them, and its YAML file documents exactly its defaults.
#include "dart/tracking/wbc_tracker.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/motion/resample.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/shared_data.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/playback_tracker.h"
#include "dart/tracking/rollout.h"
#include "dart/tracking/tracker.h"
#include "test_clips.h"

namespace dart::tracking {
namespace {

using testing::IkClip;
using testing::Ramp;
using testing::StandingClip;

// Bounds below are what was measured (release build, 2026-12-17; the values match those of
// 2026-12-13/14 in docs/control.md) plus about 30 % for numerical differences between builds and
// machines: MuJoCo and the controller are deterministic for one binary.
//
// Prints a measured value beside the bound it is held to (ctest -V or a failure shows it).
double Measured(const char* what, double value) {
  std::printf("measured %s: %.4f\n", what, value);
  return value;
}

// The controller alone, on the reference as given.
WbcTrackerOptions NoFilter() {
  return WbcTrackerOptions::FromConfig(Config::Parse("filter: false\n", "<test>"));
}

TEST(WbcTracker, StandsWithTheRealGainsWherePlaybackFalls) {
  const motion::Clip standing = StandingClip(250);  // 5 s
  sim::Scene scene;
  PlaybackTracker playback;
  const RolloutResult pd = RunRollout(scene, playback, standing);
  EXPECT_TRUE(pd.fell);
  WbcTracker wbc;  // with the filter (the default): a standing clip stays standing
  const RolloutResult r = RunRollout(scene, wbc, standing);
  EXPECT_TRUE(r.completed) << r.reason;
  EXPECT_EQ(r.frames, 250);
  EXPECT_NEAR(r.rollout.root_pos(249, 2), standing.root_pos(249, 2), 0.01);
  const nlohmann::json d = wbc.Diagnostics();
  EXPECT_EQ(d["steps"].get<int>(), 249);
  // Measured 0.4 mm and 0.53 N.
  EXPECT_LT(Measured("max_com_error_m", d["max_com_error_m"].get<double>()), 0.0006);
  EXPECT_LT(Measured("mean_residual_force_n", d["mean_residual_force_n"].get<double>()), 0.7);
  EXPECT_EQ(d["steps_without_contact"].get<int>(), 0);
  // The filter ran in Reset and reported.
  ASSERT_TRUE(d.contains("filter"));
  EXPECT_EQ(wbc.tracked_reference().frames(), 250);
  EXPECT_EQ(wbc.tracked_reference().metadata.at("filtered"), "1");
}

TEST(WbcTracker, UsesTheReferenceContactColumns) {
  motion::Clip standing = StandingClip(20);
  standing.contact_names = {"left_foot_floor", "right_foot_floor"};
  standing.contacts = motion::RowMatrix::Ones(20, 2);
  standing.contacts.col(1).segment(5, 10).setZero();  // the right foot is "lifted" 5..14
  sim::Scene scene;
  WbcTracker wbc(NoFilter());
  wbc.Reset(standing, 0, scene);
  ASSERT_EQ(wbc.right_stance().size(), 20u);
  EXPECT_TRUE(wbc.right_stance()[4]);
  EXPECT_FALSE(wbc.right_stance()[5]);
  EXPECT_FALSE(wbc.right_stance()[14]);
  EXPECT_TRUE(wbc.right_stance()[15]);
  EXPECT_TRUE(wbc.left_stance()[10]);
  // Without the columns the feasibility rule finds both soles on the floor.
  WbcTracker detect(NoFilter());
  detect.Reset(StandingClip(20), 0, scene);
  for (int t = 0; t < 20; ++t) {
    EXPECT_TRUE(detect.left_stance()[static_cast<size_t>(t)]);
    EXPECT_TRUE(detect.right_stance()[static_cast<size_t>(t)]);
  }
}

// configs/trackers/wbc.yaml lists every key with its default: reading it changes nothing.
TEST(WbcTracker, ConfigFileHoldsTheDefaults) {
  const WbcTrackerOptions file =
      WbcTrackerOptions::FromConfig(Config::Load(ConfigPath("trackers/wbc.yaml")));
  const WbcTrackerOptions code;
  const control::WbcOptions& a = file.controller;
  const control::WbcOptions& b = code.controller;
  EXPECT_EQ(a.com_kp, b.com_kp);
  EXPECT_EQ(a.com_kd, b.com_kd);
  EXPECT_EQ(a.com_kp_z, b.com_kp_z);
  EXPECT_EQ(a.com_kd_z, b.com_kd_z);
  EXPECT_EQ(a.rot_kp, b.rot_kp);
  EXPECT_EQ(a.rot_kd, b.rot_kd);
  EXPECT_EQ(a.cp_kp, b.cp_kp);
  EXPECT_EQ(a.support_margin, b.support_margin);
  EXPECT_EQ(a.max_linear_acc, b.max_linear_acc);
  EXPECT_EQ(a.max_angular_acc, b.max_angular_acc);
  EXPECT_EQ(a.max_joint_acc, b.max_joint_acc);
  EXPECT_EQ(a.com_weight, b.com_weight);
  EXPECT_EQ(a.torso_weight, b.torso_weight);
  EXPECT_EQ(a.hand_weight, b.hand_weight);
  EXPECT_EQ(a.hand_kp, b.hand_kp);
  EXPECT_EQ(a.hand_kd, b.hand_kd);
  EXPECT_EQ(a.swing_weight, b.swing_weight);
  EXPECT_EQ(a.swing_kp, b.swing_kp);
  EXPECT_EQ(a.swing_kd, b.swing_kd);
  EXPECT_EQ(a.swing_rot_kp, b.swing_rot_kp);
  EXPECT_EQ(a.swing_rot_kd, b.swing_rot_kd);
  EXPECT_EQ(a.step_gain, b.step_gain);
  EXPECT_EQ(a.max_step_adjust, b.max_step_adjust);
  EXPECT_EQ(a.clamp_zmp, b.clamp_zmp);
  EXPECT_EQ(a.joint_kp, b.joint_kp);
  EXPECT_EQ(a.joint_kd, b.joint_kd);
  EXPECT_EQ(a.kp_scale, b.kp_scale);
  EXPECT_EQ(a.kd_scale, b.kd_scale);
  EXPECT_EQ(a.tau_limit, b.tau_limit);
  EXPECT_EQ(a.contact_height, b.contact_height);
  EXPECT_EQ(a.contact_damping, b.contact_damping);
  EXPECT_EQ(a.contact.dynamics_weight, b.contact.dynamics_weight);
  EXPECT_EQ(a.contact.joint_weight, b.contact.joint_weight);
  EXPECT_EQ(a.feed_forward, b.feed_forward);
  EXPECT_EQ(a.anchor_to_feet, b.anchor_to_feet);
  EXPECT_EQ(a.contact_fallback, b.contact_fallback);
  EXPECT_EQ(a.contact.mu, b.contact.mu);
  EXPECT_EQ(a.contact.edges, b.contact.edges);
  EXPECT_EQ(a.contact.regularisation, b.contact.regularisation);
  EXPECT_EQ(a.contact.weights, b.contact.weights);
  EXPECT_EQ(a.contact.min_normal, b.contact.min_normal);
  EXPECT_EQ(file.acceleration_window, code.acceleration_window);
  EXPECT_EQ(file.acceleration_scale, code.acceleration_scale);
  EXPECT_EQ(file.stance_height, code.stance_height);
  EXPECT_EQ(file.stance_speed, code.stance_speed);
  EXPECT_EQ(file.hand_loads, code.hand_loads);
  EXPECT_EQ(file.load_ramp, code.load_ramp);
  EXPECT_EQ(a.unload_penalty, b.unload_penalty);
  EXPECT_EQ(file.grip_force, code.grip_force);
  EXPECT_EQ(file.grip_depth, code.grip_depth);
  EXPECT_EQ(file.filter, code.filter);
  EXPECT_EQ(file.filter_config, code.filter_config);
  EXPECT_EQ(file.start_filtered, code.start_filtered);
  EXPECT_EQ(file.hand_forces, code.hand_forces);
  EXPECT_EQ(file.hand_anchor, code.hand_anchor);
}

TEST(WbcTracker, ActBeforeResetIsAnError) {
  sim::Scene scene;
  WbcTracker wbc;
  EXPECT_THROW(wbc.Act(scene, 1), Error);
}

struct Errors {
  double max_pelvis = 0, max_joint = 0;
};

Errors Compare(const motion::Clip& ref, const RolloutResult& r) {
  Errors e;
  for (int t = 0; t < r.frames; ++t) {
    e.max_pelvis = std::max(e.max_pelvis, (r.rollout.root_pos.row(t) - ref.root_pos.row(t)).norm());
    e.max_joint = std::max(
        e.max_joint, (r.rollout.joint_pos.row(t) - ref.joint_pos.row(t)).cwiseAbs().maxCoeff());
  }
  return e;
}

// The controller alone tracks a feasible clip to its end; its errors.
Errors TrackAlone(const motion::Clip& clip) {
  sim::Scene scene;
  WbcTracker wbc(NoFilter());
  const RolloutResult r = RunRollout(scene, wbc, clip);
  EXPECT_TRUE(r.completed) << r.reason;
  return Compare(clip, r);
}

// A 12 cm squat over 1.5 s and back: feasible, tracked closely with the real gains (PD
// playback with the same gains falls while standing still).
TEST(WbcTracker, TracksAFeasibleSquat) {
  const motion::Clip squat = IkClip(
      200, [](double) { return Eigen::Vector2d::Zero(); },
      [](double s) { return 0.12 * (Ramp(s, 0.5, 2.0) - Ramp(s, 2.2, 3.7)); },
      [](double) { return 0.0; });
  const Errors e = TrackAlone(squat);
  // Measured 3.4 mm and 0.026 rad.
  EXPECT_LT(Measured("squat max_pelvis", e.max_pelvis), 0.0045);
  EXPECT_LT(Measured("squat max_joint", e.max_joint), 0.034);
}

// Weight over the left sole, the right foot lifted 6 cm for 1.5 s, then put down: single
// support from the reference's contact columns.
TEST(WbcTracker, BalancesOnOneFoot) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const motion::Clip lift = IkClip(
      250,
      [](double s) {
        return Eigen::Vector2d(0.0, 0.115 * (Ramp(s, 0.2, 1.2) - Ramp(s, 3.6, 4.6)));
      },
      [](double) { return 0.0; },
      [](double s) { return 0.06 * (Ramp(s, 1.4, 1.9) - Ramp(s, 2.9, 3.4)); });
  sim::Scene scene;
  WbcTracker wbc(NoFilter());
  const RolloutResult r = RunRollout(scene, wbc, lift);
  EXPECT_TRUE(r.completed) << r.reason;
  const Errors e = Compare(lift, r);
  EXPECT_LT(Measured("lift max_pelvis", e.max_pelvis), 0.0052);  // measured 4.0 mm
  EXPECT_LT(Measured("lift max_joint", e.max_joint), 0.031);     // measured 0.0235 rad
  // The right sole was off the floor in mid-lift (frame 120 = 2.4 s), the left one on it.
  EXPECT_EQ(r.rollout.contacts(120, 5), 0.0);
  EXPECT_EQ(r.rollout.contacts(120, 4), 1.0);
}

// Stepping in place (ZMP preview control + IK): dynamically feasible, tracked without a fall.
TEST(WbcTracker, TracksFeasibleSteppingInPlace) {
  const motion::Clip stepping = testing::SteppingClip(6);
  const Errors e = TrackAlone(stepping);
  // Measured 8.8 mm and 0.038 rad.
  EXPECT_LT(Measured("stepping max_pelvis", e.max_pelvis), 0.0115);
  EXPECT_LT(Measured("stepping max_joint", e.max_joint), 0.05);
}

// The shared demo (pick-and-place, with the 0.32 x 0.30 x 0.30 m box): the filter puts the hands
// on the box faces, the controller grips the box where it actually is, lifts it, carries it and
// sets it down, tracked to the end without a fall. Started from the demo's own first frame
// (start_filtered: false), as the default pipeline tracks it; from the filtered first frame it is
// tracked to the end too, further from the reference (docs/control.md).
TEST(WbcTracker, TracksTheDemoToTheEndCarryingTheBox) {
  const motion::Clip demo = testing::DemoClip();
  const auto task = tasks::LoadTask("pick_place");
  const fitness::FitnessFunction fit;
  WbcTracker wbc(WbcTrackerOptions::FromConfig(Config::Parse("start_filtered: false\n", "<test>")));
  const EvalReport report = EvaluateReference(*task, wbc, demo, fit);
  EXPECT_TRUE(report.rollout.completed) << report.rollout.reason;
  EXPECT_FALSE(report.rollout.fell);
  // Held for most of the demo and lifted; measured (hand_anchor: reference): the hands loaded
  // for 194 of 324 steps, 0.58 m lift, box 0.074 m from the demo's on average, set down 0.049 m
  // from where the demo sets it.
  EXPECT_GT(Measured("demo steps_with_hand_load",
                     report.tracker_diagnostics["steps_with_hand_load"].get<int>()),
            170);
  EXPECT_GT(Measured("demo box_max_lift", report.errors.box_max_lift), 0.45);
  EXPECT_LT(Measured("demo box_mean", report.errors.box_mean), 0.115);
  EXPECT_LT(Measured("demo box_final_error", report.errors.box_final_error), 0.06);
  // The holding hands stay near their targets on the box (measured at most 0.158 m).
  const double hand_max = report.tracker_diagnostics["max_hand_error_m"].get<double>();
  EXPECT_GT(hand_max, 0.0);
  EXPECT_LT(Measured("demo hand_max", hand_max), 0.2);
  EXPECT_EQ(report.tracker_diagnostics["per_step"]["hand_error_m"].size(),
            report.tracker_diagnostics["steps"].get<size_t>());

  // With the hands on the box where it actually is (the old behaviour) the box ends far from
  // where the demo sets it down (measured 0.341 m, 0.235 m on average; 0.492 and 0.304 m with
  // pyramidal friction cones): following a sagging box lets it sag.
  WbcTracker actual(WbcTrackerOptions::FromConfig(
      Config::Parse("start_filtered: false\nhand_anchor: box\n", "<test>")));
  const EvalReport on_box = EvaluateReference(*task, actual, demo, fit);
  EXPECT_GT(Measured("on_box box_final_error", on_box.errors.box_final_error), 0.26);
  EXPECT_GT(Measured("on_box box_mean", on_box.errors.box_mean), 2.0 * report.errors.box_mean);
}

// The bar: the first 10 s of the LAFAN1 walk in ../shared, filtered and tracked to the end
// without a fall (PD playback falls after 0.92 s), by the wbc tracker as the task `none` has it
// (configs/tasks/none.yaml's tracker options, as plain `dart eval --task none`).
TEST(WbcTracker, TracksTheFirstTenSecondsOfTheLafanWalk) {
  motion::ImportOptions io;
  io.start_s = 0.0;
  io.end_s = 10.0;
  const motion::Clip walk = motion::ImportClip(test_support::LafanWalkCsv(), io);
  const auto task = tasks::LoadTask("none");
  const fitness::FitnessFunction fit;
  const std::unique_ptr<Tracker> wbc = MakeTracker("wbc", *task);
  const EvalReport report = EvaluateReference(*task, *wbc, walk, fit);
  EXPECT_TRUE(report.rollout.completed) << report.rollout.reason;
  EXPECT_FALSE(report.rollout.fell);
  // Measured 4.17 cm mean and fitness 0.122 (docs/control.md).
  EXPECT_LT(Measured("lafan0 pelvis_mean", report.errors.pelvis_mean), 0.054);
  EXPECT_NEAR(Measured("lafan0 fitness", report.fitness.fitness), 0.122, 0.04);
}

// Taking over a motion in progress: 10 s windows of the same walk that start mid-stride (faster,
// longer steps, turns on a pivoting stance foot, long single supports) are tracked to the end as
// well. Of its 27 windows without flight frames (starts 0, 5, ... 100 and 200 ... 225 s), 24
// complete (35-45, 100-110 and 200-210 s fall; docs/control.md); this sample is five that fell
// before the task's tracker options and the contact fallback (5, 30, 40, 95, 205 s) and three that
// did not (10, 60, 80 s).
TEST(WbcTracker, TracksLaterWindowsOfTheLafanWalk) {
  const auto task = tasks::LoadTask("none");
  const fitness::FitnessFunction fit;
  // Measured pelvis mean errors (cm): 5.9, 5.8, 5.2, 9.4, 5.2, 12.9, 5.8, 6.5 (the stepping
  // strategy lets the robot drift from the mocap's path); bounds +30 %.
  const std::map<double, double> bound = {{5.0, 0.077},  {10.0, 0.076}, {30.0, 0.068},
                                          {40.0, 0.123}, {60.0, 0.068}, {80.0, 0.168},
                                          {95.0, 0.076}, {205.0, 0.085}};
  for (const auto& [start, max_pelvis] : bound) {
    motion::ImportOptions io;
    io.start_s = start;
    io.end_s = start + 10.0;
    const motion::Clip walk = motion::ImportClip(test_support::LafanWalkCsv(), io);
    const std::unique_ptr<Tracker> wbc = MakeTracker("wbc", *task);
    const EvalReport report = EvaluateReference(*task, *wbc, walk, fit);
    EXPECT_TRUE(report.rollout.completed) << start << " s: " << report.rollout.reason;
    EXPECT_LT(Measured("later window pelvis_mean", report.errors.pelvis_mean), max_pelvis)
        << start << " s";
  }
}

// Walking forward 8 steps of 20 cm (ZMP preview + IK): feasible, tracked without a fall.
TEST(WbcTracker, TracksAFeasibleForwardWalk) {
  const motion::Clip walk = testing::SteppingClip(8, 0.15, 0.45, 0.05, 0.2);
  ASSERT_GT(walk.root_pos(walk.frames() - 1, 0) - walk.root_pos(0, 0), 0.6);
  const Errors e = TrackAlone(walk);
  // Measured 10.1 cm (drift along the walk) and 0.354 rad (the stepping strategy moves the swing
  // feet by the capture-point error).
  EXPECT_LT(Measured("walk max_pelvis", e.max_pelvis), 0.13);
  EXPECT_LT(Measured("walk max_joint", e.max_joint), 0.46);
}

}  // namespace
}  // namespace dart::tracking
