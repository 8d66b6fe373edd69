// DAgger from wbc (dart::policy_train): the label reproduces the teacher's torque at the policy's
// gains, and a proof of learning small enough for CI: on a 4 s standing reference, where PD on
// the default pose (a zero policy) and a fresh network fall, five DAgger rounds from a fixed seed
// give a student that stands to the end, as its teacher does.
#include "dart/policy_train/dagger.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dart/core/error.h"
#include "dart/test_support/standing_student.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/tracking/rollout.h"
#include "dart/tracking/tracker.h"
#include "test_clips.h"

namespace dart::policy_train {
namespace {

using tracking::testing::StandingClip;

double TrackedSeconds(const policy::MlpPolicy& p, const motion::Clip& clip) {
  sim::Scene scene;
  tracking::PolicyTracker tracker(p);
  return tracking::RunRollout(scene, tracker, clip).tracked_duration;
}

TEST(Dagger, TheLabelGivesTheTeachersTorqueAtThePolicysGains) {
  const sim::Scene scene;
  const policy::MlpPolicy p =
      policy::MlpPolicy::Init(policy::ObservationSet::kBeyondMimic, {8}, scene.joints(), 1);
  sim::JointVector q, dq;
  for (int j = 0; j < 29; ++j) {
    q[j] = p.default_q()[j] + 0.05 * (j % 5 - 2);
    dq[j] = 0.3 * ((j % 3) - 1);
  }
  // A teacher with the policy's gains, dq* = 0 and no feed-forward: the label is its q*.
  sim::PdCommand teacher;
  teacher.kp = p.kp();
  teacher.kd = p.kd();
  for (int j = 0; j < 29; ++j) teacher.q[j] = p.default_q()[j] + 0.1 * p.action_scale()[j] * j;
  std::vector<float> a(29);
  TeacherLabel(teacher, q, dq, p, 100.0, a);
  for (int j = 0; j < 29; ++j) EXPECT_NEAR(a[static_cast<size_t>(j)], 0.1 * j, 1e-4) << j;
  // Another teacher (stiffer, damped towards a velocity, with feed-forward): the policy's PD at the
  // label gives the teacher's torque.
  for (int j = 0; j < 29; ++j) {
    teacher.kp[j] = 3 * p.kp()[j];
    teacher.kd[j] = 0.5 * p.kd()[j];
    teacher.dq[j] = 0.2;
    teacher.tau[j] = 1.5 - 0.1 * j;
  }
  TeacherLabel(teacher, q, dq, p, 100.0, a);
  const sim::PdCommand student = p.Command(a);
  for (int j = 0; j < 29; ++j) {
    const double want = teacher.kp[j] * (teacher.q[j] - q[j]) +
                        teacher.kd[j] * (teacher.dq[j] - dq[j]) + teacher.tau[j];
    const double got = student.kp[j] * (student.q[j] - q[j]) + student.kd[j] * (0 - dq[j]);
    EXPECT_NEAR(got, want, 1e-3 * std::max(1.0, std::abs(want))) << j;
  }
  // Clipped.
  TeacherLabel(teacher, q, dq, p, 0.5, a);
  for (float v : a) EXPECT_LE(std::abs(v), 0.5f + 1e-6f);
}

TEST(Dagger, AStudentOfWbcStandsWhereAFreshNetworkFalls) {
  const motion::Clip stand = StandingClip(200);  // 3.98 s
  const sim::Scene scene;
  policy::MlpPolicy zero = policy::MlpPolicy::Init(policy::ObservationSet::kNoStateEstimation,
                                                   {128, 128}, scene.joints(), 1);
  policy::MlpPolicy fresh = zero;
  zero.layers().back().weight.setZero();
  zero.layers().back().bias.setZero();
  const double zero_s = TrackedSeconds(zero, stand), fresh_s = TrackedSeconds(fresh, stand);

  const DaggerOptions o = test_support::StandingDaggerOptions(5);
  std::vector<TrainingClip> clips = {{"stand", stand, {}, nullptr}};
  const std::vector<DaggerRound> rows = TrainDagger(fresh, clips, o);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(fresh.stage, "dagger");
  EXPECT_EQ(fresh.iterations, 5);
  EXPECT_EQ(rows[0].beta, 1.0);
  EXPECT_GT(rows.back().samples, rows.front().samples);
  const double student_s = TrackedSeconds(fresh, stand);
  std::printf(
      "standing 3.98 s: zero policy %.2f s, fresh network %.2f s, student after %d rounds "
      "%.2f s (%d samples, last loss %.4f)\n",
      zero_s, fresh_s, o.rounds, student_s, rows.back().samples, rows.back().loss);
  for (const DaggerRound& r : rows) {
    std::printf("  round %d: beta %.3f, %d samples, loss %.4f, %d/%d to the end, %.2f s\n", r.round,
                r.beta, r.samples, r.loss, r.to_end, r.episodes, r.mean_tracked_s);
  }
  EXPECT_LT(zero_s, 2.0);
  EXPECT_LT(fresh_s, 2.0);
  EXPECT_NEAR(student_s, 3.98, 1e-9) << "the student did not stand to the end";
}

// start_state: reference starts the episode's physics where the evaluator starts the student (the
// reference as given); teacher (the default) from wbc's filtered first frame. One episode of one
// step at frame 0: the normaliser's mean is then that one observation, whose joint_pos block is
// the start pose.
TEST(Dagger, EpisodesStartFromTheReferenceAsGivenOrTheTeachersStart) {
  // Raw mocap: its first frame is not wbc's.
  const motion::Clip demo = tracking::testing::DemoClip();
  const sim::Scene scene;
  int offset = 0;
  for (const policy::ObservationTerm& t :
       policy::ObservationTerms(policy::ObservationSet::kNoStateEstimation)) {
    if (t.name == "joint_pos") break;
    offset += t.size;
  }
  auto start_error = [&](const char* start_state) {
    DaggerOptions o = DaggerOptions::FromConfig(Config::Parse(
        fmt::format("rounds: 1\nepisodes: 1\nmax_episode_frames: 2\nepochs: 1\nhidden: [8]\n"
                    "threads: 1\nstart_first_frame_share: 1\nstart_state: {}\n",
                    start_state),
        "dagger.yaml"));
    policy::MlpPolicy p =
        policy::MlpPolicy::Init(policy::ObservationSet::kNoStateEstimation, {8}, scene.joints(), 1);
    TrainDagger(p, {{"demo", demo, {}, nullptr}}, o);
    double worst = 0;
    for (int j = 0; j < sim::kNumJoints; ++j) {
      const double q0 = demo.joint_pos(0, j) - p.default_q()[j];
      worst = std::max(worst, std::abs(p.normalizer().mean[offset + j] - q0));
    }
    return worst;
  };
  const double reference = start_error("reference"), teacher = start_error("teacher");
  std::printf(
      "demo frame 0: start pose off the reference by %.2e rad (reference), %.3f (teacher)\n",
      reference, teacher);
  EXPECT_LT(reference, 1e-5);  // float rounding of the observation
  EXPECT_GT(teacher, 0.2);     // measured 0.229 rad (wbc's filter on this frame)
  EXPECT_THROW(DaggerOptions::FromConfig(Config::Parse("start_state: filtered\n", "dagger.yaml")),
               Error);
}

TEST(Dagger, OptionsAreReadAndCheckedByName) {
  const DaggerOptions o = DaggerOptions::FromConfig(
      Config::Parse("rounds: 3\nhidden: [64, 32]\nobservation: beyondmimic\n", "dagger.yaml"));
  EXPECT_EQ(o.rounds, 3);
  EXPECT_EQ(o.hidden, (std::vector<int>{64, 32}));
  EXPECT_EQ(o.observation, policy::ObservationSet::kBeyondMimic);
  EXPECT_THROW(DaggerOptions::FromConfig(Config::Parse("round: 3\n", "dagger.yaml")), Error);
  EXPECT_THROW(DaggerOptions::FromConfig(Config::Parse("hidden: [1.5]\n", "dagger.yaml")), Error);
  EXPECT_THROW(
      TrainDagger(*std::make_unique<policy::MlpPolicy>(policy::MlpPolicy::Init(
                      policy::ObservationSet::kBeyondMimic, {4}, sim::Scene().joints(), 1)),
                  {}, o),
      Error);
}

}  // namespace
}  // namespace dart::policy_train
