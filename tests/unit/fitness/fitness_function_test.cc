#include "dart/fitness/fitness_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "fitness_test_util.h"

namespace dart::fitness {
namespace {

using motion::Clip;
using motion::RowMatrix;
using testing::Demo;
using testing::ExpectError;
using testing::Robot;

const std::vector<std::string> kAllContacts = {"left_hand_box", "right_hand_box", "left_foot_box",
                                               "right_foot_box"};
// The demo lifts the box roughly in this window; both hands are expected on it there.
constexpr int kHoldFirst = 100;
constexpr int kHoldLast = 200;  // exclusive

ContactExpectation HandsOnBox(int frames) {
  ContactExpectation e;
  e.names = {"left_hand_box", "right_hand_box"};
  e.mask = RowMatrix::Zero(frames, 2);
  e.mask.middleRows(kHoldFirst, kHoldLast - kHoldFirst).setOnes();
  return e;
}

// A rollout identical to the demo, whose contact flags are made exactly where expected.
Clip PerfectRollout() {
  Clip c = Demo();
  c.contact_names = kAllContacts;
  c.contacts = RowMatrix::Zero(c.frames(), 4);
  c.contacts.middleRows(kHoldFirst, kHoldLast - kHoldFirst).leftCols(2).setOnes();
  return c;
}

const FitnessFunction& Fn() {
  static const FitnessFunction fn(FitnessOptions{}, Robot().model());
  return fn;
}

// Contacts counted in the expected frame only (contact.slack_frames 0).
const FitnessFunction& FnExact() {
  static const FitnessFunction fn(
      [] {
        FitnessOptions o;
        o.contact_slack_frames = 0;
        return o;
      }(),
      Robot().model());
  return fn;
}

FitnessResult Score(const Clip& rollout, const FitnessFunction& fn = Fn()) {
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &rollout;
  in.contacts = HandsOnBox(Demo().frames());
  return fn.Evaluate(in);
}

void ExpectStrictlyDecreasing(const std::vector<double>& v, const char* what) {
  for (size_t i = 1; i < v.size(); ++i) {
    EXPECT_LT(v[i], v[i - 1]) << what << " at step " << i;
  }
}

TEST(FitnessFunctionTest, PerfectTrackingScoresOne) {
  const Clip rollout = PerfectRollout();
  const FitnessResult r = Score(rollout);
  EXPECT_EQ(r.frames_used, 325);
  EXPECT_EQ(r.reference_frames, 325);
  EXPECT_DOUBLE_EQ(r.fps, 50.0);
  EXPECT_EQ(r.gate, 1.0);
  EXPECT_EQ(r.gate_reason, "");
  for (size_t i = 0; i < kTermNames.size(); ++i) {
    EXPECT_NEAR(r.TermValues()[i], 1.0, 1e-9) << kTermNames[i];
  }
  EXPECT_NEAR(r.product, 1.0, 1e-9);
  EXPECT_NEAR(r.fitness, 1.0, 1e-9);
  EXPECT_TRUE(r.obj.applicable);
  EXPECT_TRUE(r.contact.applicable);
  EXPECT_EQ(r.contact.expected_frames, kHoldLast - kHoldFirst);
  EXPECT_EQ(r.contact.expected_pairs, 2 * (kHoldLast - kHoldFirst));
  EXPECT_LT(r.root_ori.max_error, 1e-6);
  EXPECT_EQ(r.pos.sigma, 0.05);
  EXPECT_EQ(r.vel.sigma, 1.0);
  EXPECT_EQ(r.root_pos.sigma, 0.05);
  EXPECT_EQ(r.root_ori.sigma, 0.4);
  EXPECT_EQ(r.leg.sigma, 0.04);
  EXPECT_EQ(r.obj.sigma, 1.0);
}

TEST(FitnessFunctionTest, BodiesAreComputedWhenMissing) {
  // Neither clip has body arrays: both get them from the robot model.
  Clip reference = Demo();
  reference.body_names.clear();
  reference.body_pos_w.resize(0, 0);
  reference.body_quat_w.resize(0, 0);
  reference.body_lin_vel_w.resize(0, 0);
  reference.body_ang_vel_w.resize(0, 0);
  Clip rollout = PerfectRollout();
  rollout.body_lin_vel_w.resize(0, 0);  // velocities alone missing also triggers FK
  FitnessInputs in;
  in.reference = &reference;
  in.rollout = &rollout;
  in.contacts = HandsOnBox(reference.frames());
  const FitnessResult r = Fn().Evaluate(in);
  EXPECT_NEAR(r.fitness, 1.0, 1e-9);
  EXPECT_NEAR(r.pos.value, 1.0, 1e-12);
  EXPECT_NEAR(r.vel.value, 1.0, 1e-12);
}

TEST(FitnessFunctionTest, FallGatesToZeroButReportsTerms) {
  const Clip rollout = PerfectRollout();
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &rollout;
  in.contacts = HandsOnBox(Demo().frames());
  in.fell = true;
  in.termination_reason = "anchor_z_error";
  const FitnessResult r = Fn().Evaluate(in);
  EXPECT_EQ(r.gate, 0.0);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_NEAR(r.product, 1.0, 1e-9);
  for (double v : r.TermValues()) EXPECT_NEAR(v, 1.0, 1e-9);
  EXPECT_EQ(r.gate_reason, "fall: anchor_z_error");
}

TEST(FitnessFunctionTest, EarlyTerminationGatesAndScoresTrackedFrames) {
  Clip rollout = motion::SliceFrames(PerfectRollout(), 0, 200);
  // A root offset over the tracked frames shows the terms are computed on those 200 frames.
  rollout.root_pos.col(1).array() += 0.02;
  motion::ComputeForwardKinematics(Robot().model(), rollout);
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &rollout;
  in.contacts = HandsOnBox(Demo().frames());
  in.terminated_early = true;
  in.termination_reason = "ee_z_error";
  const FitnessResult r = Fn().Evaluate(in);
  EXPECT_EQ(r.gate, 0.0);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.frames_used, 200);
  EXPECT_EQ(r.reference_frames, 325);
  EXPECT_NEAR(r.root_pos.value, std::exp(-0.02 * 0.02 / (0.05 * 0.05)), 1e-12);
  EXPECT_NEAR(r.root_pos.rms_error, 0.02, 1e-12);
  EXPECT_GT(r.product, 0.0);
  EXPECT_NE(r.gate_reason.find("early_termination"), std::string::npos) << r.gate_reason;
  EXPECT_NE(r.gate_reason.find("200 of the reference's 325 frames"), std::string::npos)
      << r.gate_reason;
  EXPECT_NE(r.gate_reason.find("ee_z_error"), std::string::npos) << r.gate_reason;
  EXPECT_NEAR(r.contact.value, 1.0, 1e-12);
  EXPECT_EQ(r.contact.expected_frames, 100);

  // Shorter without any flag set: still gated.
  in.terminated_early = false;
  in.termination_reason.clear();
  EXPECT_EQ(Fn().Evaluate(in).gate, 0.0);
  // Full length but the tracker says it stopped early: gated.
  const Clip full = PerfectRollout();
  in.rollout = &full;
  in.terminated_early = true;
  const FitnessResult g = Fn().Evaluate(in);
  EXPECT_EQ(g.gate, 0.0);
  EXPECT_EQ(g.gate_reason, "early_termination");
  EXPECT_NEAR(g.product, 1.0, 1e-9);
}

TEST(FitnessFunctionTest, RootPositionTermFallsWithOffset) {
  std::vector<double> values;
  for (double d : {0.005, 0.01, 0.02, 0.05, 0.1, 0.2}) {
    Clip rollout = PerfectRollout();
    rollout.root_pos.col(0).array() += d;
    motion::ComputeForwardKinematics(Robot().model(), rollout);
    const FitnessResult r = Score(rollout);
    EXPECT_NEAR(r.root_pos.value, std::exp(-d * d / (0.05 * 0.05)), 1e-12) << d;
    EXPECT_NEAR(r.root_pos.rms_error, d, 1e-12);
    EXPECT_NEAR(r.root_pos.max_error, d, 1e-12);
    // Key bodies are compared in the root frame and a constant shift leaves velocities alone.
    EXPECT_NEAR(r.pos.value, 1.0, 1e-12) << d;
    EXPECT_NEAR(r.vel.value, 1.0, 1e-9) << d;
    EXPECT_NEAR(r.fitness, r.root_pos.value, 1e-9);
    values.push_back(r.root_pos.value);
  }
  ExpectStrictlyDecreasing(values, "R_root,pos");
}

TEST(FitnessFunctionTest, WorldFrameKeyBodiesSeeRootOffset) {
  FitnessOptions options;
  options.key_body_frame = BodyFrame::kWorld;
  const FitnessFunction fn(options, Robot().model());
  Clip rollout = PerfectRollout();
  rollout.root_pos.col(2).array() += 0.03;
  motion::ComputeForwardKinematics(Robot().model(), rollout);
  const FitnessResult r = Score(rollout, fn);
  EXPECT_NEAR(r.pos.value, std::exp(-0.03 * 0.03 / (0.05 * 0.05)), 1e-12);
}

TEST(FitnessFunctionTest, RootOrientationTermFallsWithGeodesicAngle) {
  std::vector<double> values;
  for (double a : {0.05, 0.1, 0.2, 0.4, 0.8, 1.6}) {
    Clip rollout = PerfectRollout();
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    for (int t = 0; t < rollout.frames(); ++t) {
      const Eigen::Quaterniond q = yaw * rollout.RootQuat(t);
      motion::QuatToWxyz(q, rollout.root_quat.row(t).data());
    }
    motion::ComputeForwardKinematics(Robot().model(), rollout);
    const FitnessResult r = Score(rollout);
    EXPECT_NEAR(r.root_ori.value, std::exp(-a * a / (0.4 * 0.4)), 1e-9) << a;
    EXPECT_NEAR(r.root_ori.rms_error, a, 1e-9);
    EXPECT_NEAR(r.pos.value, 1.0, 1e-12) << "posture is unchanged in the root frame";
    EXPECT_NEAR(r.root_pos.value, 1.0, 1e-12);
    values.push_back(r.root_ori.value);
  }
  ExpectStrictlyDecreasing(values, "R_root,ori");
}

TEST(FitnessFunctionTest, LegTermFallsWithOneJointError) {
  std::vector<double> leg, pos;
  for (double d : {0.01, 0.02, 0.04, 0.08, 0.16}) {
    Clip rollout = PerfectRollout();
    rollout.joint_pos.col(3).array() += d;  // left knee
    motion::ComputeForwardKinematics(Robot().model(), rollout);
    const FitnessResult r = Score(rollout);
    // Mean over the 12 leg joints of the squared error.
    EXPECT_NEAR(r.leg.value, std::exp(-d * d / 12.0 / (0.04 * 0.04)), 1e-12) << d;
    EXPECT_NEAR(r.root_pos.value, 1.0, 1e-12);
    leg.push_back(r.leg.value);
    pos.push_back(r.pos.value);
  }
  ExpectStrictlyDecreasing(leg, "R_leg");
  ExpectStrictlyDecreasing(pos, "R_pos (knee moves the ankle)");

  // An arm joint is not a leg joint.
  Clip rollout = PerfectRollout();
  rollout.joint_pos.col(18).array() += 0.1;  // left elbow
  EXPECT_NEAR(Score(rollout).leg.value, 1.0, 1e-12);
}

TEST(FitnessFunctionTest, ObjectTermFallsWithPoseError) {
  std::vector<double> values;
  for (double s : {0.05, 0.1, 0.2, 0.4, 0.8}) {
    Clip rollout = PerfectRollout();
    const double d = s, angle = 2 * s;
    const Eigen::Quaterniond rot(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
    rollout.object_pos.col(1).array() += d;
    for (int t = 0; t < rollout.frames(); ++t) {
      motion::QuatToWxyz(rollout.ObjectQuat(t) * rot, rollout.object_quat.row(t).data());
    }
    const FitnessResult r = Score(rollout);
    EXPECT_NEAR(r.obj.value, std::exp(-(d * d + angle * angle) / 1.0), 1e-9) << s;
    EXPECT_NEAR(r.obj.mean_sq_error, d * d + angle * angle, 1e-9);
    values.push_back(r.obj.value);
  }
  ExpectStrictlyDecreasing(values, "R_obj");

  // The orientation weight scales the angle's share.
  FitnessOptions options;
  options.object_orientation_weight = 0.25;
  const FitnessFunction fn(options, Robot().model());
  Clip rollout = PerfectRollout();
  const Eigen::Quaterniond rot(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()));
  for (int t = 0; t < rollout.frames(); ++t) {
    motion::QuatToWxyz(rot * rollout.ObjectQuat(t), rollout.object_quat.row(t).data());
  }
  EXPECT_NEAR(Score(rollout, fn).obj.value, std::exp(-0.25 * 0.36), 1e-9);
}

TEST(FitnessFunctionTest, NoObjectMeansObjectTermNotApplicable) {
  Clip reference = Demo();
  reference.object_pos.resize(0, 3);
  reference.object_quat.resize(0, 4);
  Clip rollout = PerfectRollout();
  rollout.object_pos.col(0).array() += 5.0;  // ignored: the reference has no object
  FitnessInputs in;
  in.reference = &reference;
  in.rollout = &rollout;
  in.contacts = HandsOnBox(reference.frames());
  const FitnessResult r = Fn().Evaluate(in);
  EXPECT_FALSE(r.obj.applicable);
  EXPECT_EQ(r.obj.value, 1.0);
  EXPECT_NEAR(r.fitness, 1.0, 1e-9);
}

TEST(FitnessFunctionTest, VelocityTermFallsWithLinkVelocityError) {
  std::vector<double> values;
  for (double d : {0.1, 0.2, 0.5, 1.0, 2.0}) {
    Clip rollout = PerfectRollout();
    for (int b = 0; b < rollout.num_bodies(); ++b) rollout.body_lin_vel_w.col(3 * b).array() += d;
    const FitnessResult r = Score(rollout);
    EXPECT_NEAR(r.vel.value, std::exp(-d * d / 1.0), 1e-12) << d;
    EXPECT_NEAR(r.pos.value, 1.0, 1e-12);
    values.push_back(r.vel.value);
  }
  ExpectStrictlyDecreasing(values, "R_vel");
}

TEST(FitnessFunctionTest, ContactTermFallsWithMissedFrames) {
  std::vector<double> values;
  for (int missed : {1, 5, 20, 50, 100}) {
    Clip rollout = PerfectRollout();
    rollout.contacts.block(kHoldFirst, 0, missed, 1).setZero();  // left hand lets go
    const FitnessResult r = Score(rollout, FnExact());
    EXPECT_NEAR(r.contact.value, 1.0 - missed / 100.0, 1e-12) << missed;
    EXPECT_NEAR(r.fitness, r.contact.value, 1e-9);
    values.push_back(r.contact.value);
  }
  ExpectStrictlyDecreasing(values, "R_contact");
}

TEST(FitnessFunctionTest, MissingExpectedContactLowersByItsFraction) {
  Clip rollout = PerfectRollout();
  // The right hand misses 25 of the 100 frames where both hands are expected.
  rollout.contacts.block(kHoldFirst + 10, 1, 25, 1).setZero();
  // Contacts made where none is expected change nothing.
  rollout.contacts.block(0, 2, 50, 2).setOnes();
  const FitnessResult frames = Score(rollout, FnExact());
  EXPECT_EQ(frames.contact.mode, "all_per_frame");
  EXPECT_EQ(frames.contact.expected_frames, 100);
  EXPECT_EQ(frames.contact.satisfied_frames, 75);
  EXPECT_EQ(frames.contact.expected_pairs, 200);
  EXPECT_EQ(frames.contact.satisfied_pairs, 175);
  EXPECT_NEAR(frames.contact.value, 0.75, 1e-12);
  ASSERT_EQ(frames.contact.per_contact.size(), 2u);
  EXPECT_EQ(frames.contact.per_contact[0].name, "left_hand_box");
  EXPECT_EQ(frames.contact.per_contact[0].made_frames, 100);
  EXPECT_EQ(frames.contact.per_contact[1].name, "right_hand_box");
  EXPECT_EQ(frames.contact.per_contact[1].expected_frames, 100);
  EXPECT_EQ(frames.contact.per_contact[1].made_frames, 75);

  FitnessOptions options;
  options.contact_mode = ContactMode::kPerContact;
  options.contact_slack_frames = 0;
  const FitnessFunction fn(options, Robot().model());
  const FitnessResult pairs = Score(rollout, fn);
  EXPECT_EQ(pairs.contact.mode, "per_contact");
  EXPECT_NEAR(pairs.contact.value, 175.0 / 200.0, 1e-12);
}

// contact.slack_frames (default 1): a contact made one frame early or late counts; a gap of one
// frame is forgiven, a gap of five loses its three inner frames.
TEST(FitnessFunctionTest, ContactSlackForgivesAFrameEitherSide) {
  Clip rollout = PerfectRollout();
  rollout.contacts.block(kHoldFirst + 10, 0, 1, 1).setZero();
  EXPECT_NEAR(Score(rollout).contact.value, 1.0, 1e-12);
  EXPECT_NEAR(Score(rollout, FnExact()).contact.value, 0.99, 1e-12);
  rollout.contacts.block(kHoldFirst + 30, 0, 5, 1).setZero();
  EXPECT_NEAR(Score(rollout).contact.value, 0.97, 1e-12);
  // Made only from the second expected frame on: the first is within the slack.
  Clip late = PerfectRollout();
  late.contacts.block(kHoldFirst, 0, 1, 2).setZero();
  EXPECT_NEAR(Score(late).contact.value, 1.0, 1e-12);
  EXPECT_NEAR(Score(late, FnExact()).contact.value, 0.99, 1e-12);
}

TEST(FitnessFunctionTest, NoExpectedContactsMeansContactTermOne) {
  const Clip rollout = Demo();  // no contact flags at all
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &rollout;
  const FitnessResult r = Fn().Evaluate(in);
  EXPECT_FALSE(r.contact.applicable);
  EXPECT_EQ(r.contact.value, 1.0);
  EXPECT_NEAR(r.fitness, 1.0, 1e-9);
}

TEST(FitnessFunctionTest, KernelOfMeanIsNeverAboveMeanOfKernels) {
  Clip rollout = PerfectRollout();
  // An error that grows over time: 0 at the start, 0.1 m at the end.
  for (int t = 0; t < rollout.frames(); ++t) rollout.root_pos(t, 0) += 0.1 * t / 324.0;
  motion::ComputeForwardKinematics(Robot().model(), rollout);
  FitnessOptions options;
  options.time_aggregation = TimeAggregation::kKernelOfMean;
  const FitnessFunction strict(options, Robot().model());
  const FitnessResult mean_of_kernels = Score(rollout);
  const FitnessResult kernel_of_mean = Score(rollout, strict);
  EXPECT_NEAR(kernel_of_mean.root_pos.value,
              std::exp(-kernel_of_mean.root_pos.mean_sq_error / (0.05 * 0.05)), 1e-12);
  EXPECT_LT(kernel_of_mean.root_pos.value, mean_of_kernels.root_pos.value);
  EXPECT_DOUBLE_EQ(kernel_of_mean.root_pos.mean_sq_error, mean_of_kernels.root_pos.mean_sq_error);
  EXPECT_NEAR(Score(PerfectRollout(), strict).fitness, 1.0, 1e-9);
}

TEST(FitnessFunctionTest, IncomparableInputsAreClearErrors) {
  const Clip good = PerfectRollout();
  auto eval = [&](const Clip* reference, const Clip* rollout, ContactExpectation contacts) {
    FitnessInputs in;
    in.reference = reference;
    in.rollout = rollout;
    in.contacts = std::move(contacts);
    return Fn().Evaluate(in);
  };
  const ContactExpectation hands = HandsOnBox(Demo().frames());

  Clip slow = good;
  slow.fps = 30.0;
  ExpectError([&] { eval(&Demo(), &slow, hands); }, {"50 fps", "30 fps", "rollout"});

  Clip joints = good;
  joints.joint_pos.conservativeResize(Eigen::NoChange, 28);
  ExpectError([&] { eval(&Demo(), &joints, hands); }, {"rollout", "28 joint columns", "29"});
  ExpectError([&] { eval(&joints, &good, hands); }, {"reference", "28 joint columns"});

  const Clip shorter = motion::SliceFrames(Demo(), 0, 300);
  ExpectError([&] { eval(&shorter, &good, HandsOnBox(300)); },
              {"rollout has 325 frames", "reference only 300"});

  ExpectError([&] { eval(&Demo(), &good, HandsOnBox(300)); }, {"mask is 300x2", "325x2"});

  ContactExpectation typo = hands;
  typo.names[1] = "right_hand_bx";
  ExpectError([&] { eval(&Demo(), &good, typo); },
              {"no contact flags named 'right_hand_bx'", "did you mean 'right_hand_box'"});

  Clip no_object = good;
  no_object.object_pos.resize(0, 3);
  no_object.object_quat.resize(0, 4);
  ExpectError([&] { eval(&Demo(), &no_object, hands); }, {"object", "rollout has none"});

  ExpectError([&] { eval(&Demo(), nullptr, hands); }, {"no rollout clip"});

  FitnessOptions options;
  options.key_bodies = {"pelvis", "left_knee_lnk"};
  const FitnessFunction fn(options, Robot().model());
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &good;
  ExpectError([&] { fn.Evaluate(in); }, {"key body 'left_knee_lnk'", "left_knee_link"});
}

}  // namespace
}  // namespace dart::fitness
