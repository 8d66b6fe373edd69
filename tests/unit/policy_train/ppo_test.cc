// PPO fine-tuning (dart::policy_train::TrainPpo): the critic's pre-training fits the returns and
// leaves the actor as it is; fine-tuning a distilled student keeps it standing (the purpose of
// pre-training the critic: the actor is not wrecked at the start), and at ten times the rate with
// the anchor towards the starting actor; PPO raises the return of a
// student whose actions were shifted off (the proof of learning, docs/policy.md); the state file
// carries the critic and the action noise into a resumed run; the options are read by name.
#include "dart/policy_train/ppo.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "dart/core/error.h"
#include "dart/policy_train/dagger.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/standing_student.h"
#include "dart/test_support/temp_dir.h"
#include "test_clips.h"

namespace dart::policy_train {
namespace {

using tracking::testing::StandingClip;

PpoOptions SmallOptions() {
  PpoOptions o;
  o.envs = 16;
  o.steps = 24;
  o.epochs = 4;
  o.minibatches = 4;
  o.lr = 3e-4;
  o.init_std = 0.1;
  o.critic_hidden = {64, 64};
  o.critic_pretrain_iterations = 10;
  o.threads = 1;
  o.seed = 3;
  return o;
}

// The mean action's return from 8 start frames, 0.5 s apart (one rollout is chaotic).
PolicyReturn MeanReturn(const policy::MlpPolicy& p, const TrainingClip& clip, const PpoOptions& o) {
  PolicyReturn m;
  for (int start = 0; start < 200; start += 25) {
    const PolicyReturn r = EvaluateReturn(p, clip, o, start);
    m.total += r.total / 8;
    m.tracked_s += r.tracked_s / 8;
    m.fell = m.fell || r.fell;
  }
  return m;
}

void Print(const std::vector<PpoIteration>& rows) {
  for (const PpoIteration& r : rows) {
    std::printf(
        "iter %2d%s: reward/step %.5f, return %.4f over %d episodes (%d falls, %.2f s), value "
        "loss %.5f, kl %.4f, std %.3f, physics %.2f s, network %.2f s, update %.2f s\n",
        r.iteration, r.critic_only ? " (critic)" : "", r.mean_reward, r.mean_return, r.episodes,
        r.falls, r.mean_episode_s, r.value_loss, r.kl, r.std, r.physics_s, r.network_s, r.update_s);
  }
}

TEST(Ppo, CriticPretrainingFitsTheValueAndLeavesTheActor) {
  const std::vector<TrainingClip> clips = {{"stand", StandingClip(100), {}, nullptr}};
  policy::MlpPolicy p = policy::MlpPolicy::Init(policy::ObservationSet::kNoStateEstimation,
                                                {32, 32}, sim::Scene().joints(), 2);
  p.layers().back().weight.setZero();  // PD on the default pose: a policy with some returns
  p.layers().back().bias.setZero();
  const policy::MlpPolicy before = p;
  PpoOptions o = SmallOptions();
  o.iterations = 8;
  o.critic_pretrain_iterations = 8;
  const std::filesystem::path dir = test_support::MakeTempDir("ppo_state");
  const std::vector<PpoIteration> rows = TrainPpo(p, clips, o, dir / "state.pt");
  Print(rows);
  ASSERT_EQ(rows.size(), 8u);
  for (const PpoIteration& r : rows) EXPECT_TRUE(r.critic_only);
  for (size_t l = 0; l < p.layers().size(); ++l) {
    EXPECT_EQ(p.layers()[l].weight, before.layers()[l].weight) << "layer " << l;
    EXPECT_EQ(p.layers()[l].bias, before.layers()[l].bias) << "layer " << l;
  }
  EXPECT_EQ(p.stage, "ppo");
  EXPECT_EQ(p.iterations, 8);
  // The value loss falls as the critic learns the returns (measured 0.719 / 0.420 in the first
  // two iterations, 0.238 / 0.169 in the last two: 0.36 of the first).
  double first = 0, last = 0;
  for (int i = 0; i < 2; ++i) first += rows[static_cast<size_t>(i)].value_loss / 2;
  for (int i = 6; i < 8; ++i) last += rows[static_cast<size_t>(i)].value_loss / 2;
  EXPECT_LT(last, 0.5 * first);
  ASSERT_TRUE(std::filesystem::exists(dir / "state.pt"));
  // Resumed with another init_std: the saved noise is kept.
  PpoOptions again = o;
  again.iterations = 1;
  again.init_std = 0.7;
  const std::vector<PpoIteration> more = TrainPpo(p, clips, again, dir / "state.pt");
  EXPECT_NEAR(more.at(0).std, 0.1, 1e-4);
  EXPECT_FALSE(more.at(0).critic_only) << "a resumed critic is not pre-trained again";
  EXPECT_EQ(more.at(0).iteration, 8);
}

TEST(Ppo, FineTuningKeepsADistilledStudentStanding) {
  const std::vector<TrainingClip> clips = {{"stand", StandingClip(200), {}, nullptr}};
  policy::MlpPolicy p = test_support::StandingStudent(clips);
  PpoOptions o = SmallOptions();
  o.iterations = 25;
  // configs/policy/ppo.yaml's rate: at 3e-4 the same run fell to 7.25 of 11.13 (docs/policy.md).
  o.lr = 3e-5;
  const PolicyReturn before = MeanReturn(p, clips[0], o);
  const std::vector<PpoIteration> rows = TrainPpo(p, clips, o);
  Print(rows);
  const PolicyReturn after = MeanReturn(p, clips[0], o);
  std::printf("mean return from 8 starts: distilled %.4f (%.2f s), fine-tuned %.4f (%.2f s)\n",
              before.total, before.tracked_s, after.total, after.tracked_s);
  EXPECT_FALSE(before.fell);
  EXPECT_FALSE(after.fell) << "fine-tuning wrecked the student";
  // Measured: 11.1340 -> 11.1287 (libtorch on one thread), 11.1387 (and OpenBLAS on one): 2.23 s
  // of the 3.98 s clip from 8 starts, each to the end.
  EXPECT_GT(after.total, 0.9 * before.total);
}

// The anchor (anchor_weight): at lr 3e-4, where the plain update wrecks the distilled student
// (11.13 -> 7.25 above; 7.68 with this test's 25 iterations and weight 0), the term that keeps
// the actor near the one it started from keeps it standing. Measured (2026-12-24): weight 10
// 6.72 (too weak), 100 11.137 (mean squared deviation 9.2e-4 at the end), 300 11.142, 1000
// 11.139 (1.6e-4).
TEST(Ppo, AnAnchorKeepsADistilledStudentAtTenTimesTheRate) {
  const std::vector<TrainingClip> clips = {{"stand", StandingClip(200), {}, nullptr}};
  policy::MlpPolicy p = test_support::StandingStudent(clips);
  PpoOptions o = SmallOptions();
  o.iterations = 25;
  o.lr = 3e-4;
  o.anchor_weight = 100;
  const PolicyReturn before = MeanReturn(p, clips[0], o);
  const std::vector<PpoIteration> rows = TrainPpo(p, clips, o);
  Print(rows);
  std::printf("anchor term at the end: %.6f\n", rows.back().anchor);
  const PolicyReturn after = MeanReturn(p, clips[0], o);
  std::printf("mean return from 8 starts: distilled %.4f (%.2f s), anchored %.4f (%.2f s)\n",
              before.total, before.tracked_s, after.total, after.tracked_s);
  EXPECT_FALSE(after.fell) << "fine-tuning wrecked the student";
  EXPECT_GT(after.total, 0.9 * before.total);
  EXPECT_EQ(rows.front().anchor, 0.0) << "no anchor term while only the critic learns";
  EXPECT_GT(rows.back().anchor, 0.0);
}

// The proof of learning: the standing student with every action shifted by +0.3 (bent at every
// joint, it falls within a second) gets its return back up by 35 PPO iterations at lr 3e-4.
// Measured (2026-12-24; DART_PPO_SEED=N picks another seed): x1.92 with the fixed seed 3; x1.53,
// 1.21, 1.29, 1.31, 1.44, 2.23 with seeds 4-9. The bar, x1.15, is below the lowest seed: another
// CPU's BLAS rounds differently and the run then diverges like another seed would.
TEST(Ppo, FineTuningRaisesTheReturnOfAShiftedStudent) {
  const std::vector<TrainingClip> clips = {{"stand", StandingClip(200), {}, nullptr}};
  policy::MlpPolicy p = test_support::StandingStudent(clips);
  PpoOptions o = SmallOptions();
  o.iterations = 35;
  if (const char* seed = std::getenv("DART_PPO_SEED")) o.seed = std::strtoull(seed, nullptr, 10);
  const PolicyReturn unshifted = MeanReturn(p, clips[0], o);
  p.layers().back().bias.array() += 0.3f;
  const PolicyReturn shifted = MeanReturn(p, clips[0], o);
  Print(TrainPpo(p, clips, o));
  const PolicyReturn tuned = MeanReturn(p, clips[0], o);
  std::printf(
      "seed %llu: mean return from 8 starts: student %.4f (%.2f s), shifted %.4f "
      "(%.2f s), fine-tuned %.4f (%.2f s): x%.2f\n",
      static_cast<unsigned long long>(o.seed), unshifted.total, unshifted.tracked_s, shifted.total,
      shifted.tracked_s, tuned.total, tuned.tracked_s, tuned.total / shifted.total);
  EXPECT_LT(shifted.total, 0.5 * unshifted.total);  // the shift does spoil the student
  EXPECT_GT(tuned.total, 1.15 * shifted.total);
}

TEST(Ppo, OptionsAreReadAndCheckedByName) {
  const PpoOptions o = PpoOptions::FromConfig(Config::Parse(
      "iterations: 3\ncritic_hidden: [64, 32]\nenvs: 4\nanchor_weight: 2.5\n", "ppo.yaml"));
  EXPECT_EQ(o.iterations, 3);
  EXPECT_EQ(o.anchor_weight, 2.5);
  EXPECT_EQ(o.envs, 4);
  EXPECT_EQ(o.critic_hidden, (std::vector<int>{64, 32}));
  test_support::ExpectError(
      [] { PpoOptions::FromConfig(Config::Parse("iteration: 3\n", "ppo.yaml")); },
      {"ppo.yaml", "iteration", "did you mean 'iterations'"});
  test_support::ExpectError(
      [] { PpoOptions::FromConfig(Config::Parse("gamma: 1.5\n", "ppo.yaml")); }, {"gamma"});
  test_support::ExpectError(
      [] {
        policy::MlpPolicy p = policy::MlpPolicy::Init(policy::ObservationSet::kBeyondMimic, {4},
                                                      sim::Scene().joints(), 1);
        TrainPpo(p, {}, PpoOptions{});
      },
      {"no training clips"});
  EXPECT_EQ(CriticObservationSize(), 160 + 14 * 9 + 12);
}

}  // namespace
}  // namespace dart::policy_train
