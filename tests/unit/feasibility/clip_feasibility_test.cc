// The feasibility score on a standing clip and on the two shared references (facts.md, "The
// shared demo in physics"), read from ../shared.
#include "dart/feasibility/clip_feasibility.h"

#include <gtest/gtest.h>

#include <iostream>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/resample.h"
#include "dart/test_support/shared_data.h"

namespace dart::feasibility {
namespace {

const std::string kDemo = test_support::DemoNpz().string();
const std::string kWalk = test_support::LafanWalkCsv().string();

const robot::RobotModel& Robot() {
  static const robot::RobotModel robot = robot::RobotModel::Load();
  return robot;
}

motion::Clip StandingClip(int frames) {
  const Eigen::VectorXd q = Robot().DefaultQpos();
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, robot::kNumJoints);
  const int base = Robot().BaseQposAdr();
  for (int t = 0; t < frames; ++t) {
    clip.root_pos.row(t) = q.segment<3>(base).transpose();
    clip.root_quat.row(t) = q.segment<4>(base + 3).transpose();
    for (const robot::JointInfo& j : Robot().joints()) clip.joint_pos(t, j.index) = q(j.qpos_adr);
  }
  return clip;
}

const FeasibilityReport& Demo() {
  static const FeasibilityReport r =
      ScoreClip(motion::ReadClip(kDemo), Robot(), FeasibilityOptions{}, kDemo);
  return r;
}

motion::Clip WalkClip() {
  motion::ImportOptions io;
  io.start_s = 0;
  io.end_s = 10;
  return motion::ImportClip(kWalk, io);
}

const FeasibilityReport& Walk() {
  static const FeasibilityReport r = ScoreClip(WalkClip(), Robot(), FeasibilityOptions{}, kWalk);
  return r;
}

TEST(ClipFeasibility, StandingStillIsFeasible) {
  const FeasibilityReport r = ScoreClip(StandingClip(20), Robot(), {}, "standing");
  const FeasibilitySummary& s = r.summary;
  EXPECT_NEAR(s.robot_weight, 327, 5);
  EXPECT_EQ(s.double_support_frames, 20);
  EXPECT_EQ(s.infeasible_frames, 0);
  EXPECT_EQ(s.zmp_outside_frames, 0);
  EXPECT_NEAR(s.mean_required_force, s.robot_weight, 1e-6 * s.robot_weight);
  EXPECT_LT(s.mean_required_moment, 1e-6);
  EXPECT_LT(s.max_residual_force, 0.01);
  EXPECT_LT(s.max_residual_moment, 0.01);
  EXPECT_EQ(s.max_torque_excess, 0.0);
  EXPECT_EQ(s.max_sliding, 0.0);
  EXPECT_LT(s.max_penetration, 0.001);
  for (const FrameFeasibility& f : r.frames) EXPECT_LT(f.zmp_outside, -0.02);
}

TEST(ClipFeasibility, StandingOnOneLegBesideTheCoMIsNot) {
  // Lift the left foot by flexing its hip and knee: the CoM stays between the feet.
  motion::Clip clip = StandingClip(20);
  const int hip = Robot().joints().IndexOf("left_hip_pitch_joint");
  const int knee = Robot().joints().IndexOf("left_knee_joint");
  clip.joint_pos.col(hip).array() -= 0.6;
  clip.joint_pos.col(knee).array() += 1.2;
  const FeasibilityReport r = ScoreClip(clip, Robot(), {}, "one leg");
  EXPECT_EQ(r.summary.single_support_frames, 20);
  EXPECT_EQ(r.summary.zmp_outside_frames, 20);
  EXPECT_EQ(r.summary.infeasible_frames, 20);
  EXPECT_GT(r.summary.mean_residual_moment, 5.0);
}

TEST(ClipFeasibility, FlightLeavesTheWholeWrench) {
  motion::Clip clip = StandingClip(10);
  clip.root_pos.col(2).array() += 0.5;
  const FeasibilityReport r = ScoreClip(clip, Robot(), {}, "flying");
  EXPECT_EQ(r.summary.flight_frames, 10);
  EXPECT_EQ(r.summary.infeasible_frames, 10);
  EXPECT_NEAR(r.summary.mean_residual_force, r.summary.robot_weight, 1e-6 * r.summary.robot_weight);
  EXPECT_EQ(r.summary.zmp_outside_frames, 10);
  EXPECT_TRUE(r.ToJson(true)["frames"]["zmp_outside"][0].is_null());
}

TEST(ClipFeasibility, ASkatingStanceIsMeasuredAsSliding) {
  // The standing pose gliding forward at 0.1 m/s: still stance (< 0.25 m/s), 2 mm per frame.
  motion::Clip clip = StandingClip(30);
  for (int t = 0; t < clip.frames(); ++t) clip.root_pos(t, 0) += 0.1 * t / clip.fps;
  const FeasibilityReport r = ScoreClip(clip, Robot(), {}, "skating");
  EXPECT_EQ(r.summary.double_support_frames, 30);
  EXPECT_NEAR(r.summary.max_sliding, 0.002, 1e-9);
  EXPECT_NEAR(r.summary.total_sliding, 29 * 0.002, 1e-8);
  EXPECT_EQ(r.summary.infeasible_frames, 0);
  // Faster than the stance speed: no stance at all.
  for (int t = 0; t < clip.frames(); ++t) clip.root_pos(t, 0) += 0.4 * t / clip.fps;
  EXPECT_EQ(ScoreClip(clip, Robot(), {}, "sprinting").summary.flight_frames, 30);
}

TEST(ClipFeasibility, OneFrameIsAnError) {
  EXPECT_THROW(ScoreClip(StandingClip(1), Robot(), {}, "one"), Error);
}

TEST(ClipFeasibility, WalkNeedsItsWeightAndLeavesTheFeetInSingleSupport) {
  const FeasibilitySummary& s = Walk().summary;
  std::cout << Walk().ToTable(false);
  EXPECT_EQ(s.frames, 500);
  EXPECT_NEAR(s.mean_required_force, s.robot_weight, 0.05 * s.robot_weight);
  EXPECT_GT(s.mean_required_moment, 1.0);
  EXPECT_LT(s.mean_required_moment, 20.0);
  // facts.md's prototype: 7.7 N m mean about the pelvis.
  EXPECT_GT(s.mean_pelvis_moment, 4.0);
  EXPECT_LT(s.mean_pelvis_moment, 12.0);
  EXPECT_LT(s.max_required_force, 1.5 * s.robot_weight);  // smoothed accelerations
  EXPECT_EQ(s.flight_frames, 0);
  EXPECT_LT(s.max_sliding, 0.01);
  EXPECT_GT(s.ZmpOutsideFraction(), 0.25);
  EXPECT_GT(s.single_support_frames, 100);
  EXPECT_GT(s.zmp_outside_single_support_frames, 0.7 * s.single_support_frames);
  EXPECT_EQ(s.box_held_frames, 0);
  EXPECT_EQ(s.unconverged_frames, 0);
}

TEST(ClipFeasibility, DemoCarriesTheBoxAndLeavesTheFeetSometimes) {
  const FeasibilitySummary& s = Demo().summary;
  std::cout << Demo().ToTable(false);
  EXPECT_EQ(s.frames, 325);
  EXPECT_GT(s.mean_required_force, 0.98 * s.robot_weight);
  EXPECT_LT(s.mean_required_force, 1.15 * s.robot_weight);
  EXPECT_GT(s.mean_required_moment, 3.0);
  // facts.md's prototype: 33 N m mean about the pelvis.
  EXPECT_GT(s.mean_pelvis_moment, 25.0);
  EXPECT_LT(s.mean_pelvis_moment, 45.0);
  EXPECT_LT(s.max_required_force, 1.6 * s.robot_weight);
  // The box is lifted about 1 s in and set down about 5 s in (of 6.5 s).
  EXPECT_GT(s.box_held_frames, 150);
  EXPECT_LT(s.box_held_frames, 260);
  EXPECT_GT(s.ZmpOutsideFraction(), 0.05);
  EXPECT_LT(s.ZmpOutsideFraction(), 0.7);
  EXPECT_GT(s.max_zmp_outside, 0.05);
  EXPECT_LT(s.max_zmp_outside, 0.4);
  EXPECT_LT(s.max_penetration, 0.02);
  EXPECT_EQ(s.unconverged_frames, 0);
}

TEST(ClipFeasibility, AHeavyBoxLoadsTheFeetAndTheArms) {
  motion::Clip clip = motion::ReadClip(kDemo);
  clip.metadata["object_mass"] = "40";
  const FeasibilityReport heavy = ScoreClip(clip, Robot(), {}, kDemo);
  const FeasibilitySummary& s = heavy.summary;
  const double extra = 38.0 * 9.81 * Demo().summary.box_held_frames / s.frames;
  EXPECT_NEAR(s.mean_required_force - Demo().summary.mean_required_force, extra, 0.1 * extra);
  EXPECT_EQ(s.box_held_frames, Demo().summary.box_held_frames);
  // 40 kg in two hands is beyond the G1's 25 N m shoulders and elbows.
  EXPECT_GT(s.max_torque_excess, 10.0);
  EXPECT_NE(s.max_torque_excess_joint.find("_"), std::string::npos);
  EXPECT_DOUBLE_EQ(heavy.options.box_mass, 40.0);
}

TEST(ClipFeasibility, BadInputIsAnErrorNamingTheSource) {
  motion::Clip clip = StandingClip(5);
  clip.metadata["object_size"] = "0.3 big 0.3";
  try {
    ScoreClip(clip, Robot(), {}, "my_clip.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("my_clip.npz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("object_size"), std::string::npos) << e.what();
  }
  motion::Clip narrow = StandingClip(5);
  narrow.joint_pos.conservativeResize(5, 20);
  EXPECT_THROW(ScoreClip(narrow, Robot(), {}, "narrow"), Error);
}

TEST(ClipFeasibility, SameInputGivesBitIdenticalOutput) {
  const FeasibilityReport again =
      ScoreClip(motion::ReadClip(kDemo), Robot(), FeasibilityOptions{}, kDemo);
  EXPECT_EQ(again.ToJson(true).dump(), Demo().ToJson(true).dump());
  EXPECT_EQ(again.ToTable(true), Demo().ToTable(true));
}

TEST(ClipFeasibility, JsonHasPerFrameArrays) {
  const nlohmann::json j = Walk().ToJson(true);
  EXPECT_EQ(j["frames"]["time"].size(), 500u);
  EXPECT_EQ(j["frames"]["residual_force"][0].size(), 3u);
  EXPECT_EQ(j["summary"]["frames"], 500);
  EXPECT_FALSE(Walk().ToJson(false).contains("frames"));
}

}  // namespace
}  // namespace dart::feasibility
