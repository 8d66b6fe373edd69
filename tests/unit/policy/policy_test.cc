// The tracking policy as it runs (dart::policy, the `policy` tracker): the observation's layout
// and values against the scene they describe, the normaliser against a direct computation, the
// MLP against a hand computation, the checkpoint round trip and its errors, and the tracker on
// the shared demo.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "dart/core/error.h"
#include "dart/motion/npz.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy/observation.h"
#include "dart/test_support/temp_dir.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/tracking/rollout.h"
#include "test_clips.h"

namespace dart::policy {
namespace {

using tracking::testing::DemoClip;
using tracking::testing::StandingClip;

TEST(Observation, TermsAreBeyondMimicsInOrder) {
  std::vector<std::string> names;
  for (const auto& t : ObservationTerms(ObservationSet::kBeyondMimic)) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"command", "motion_anchor_pos_b",
                                             "motion_anchor_ori_b", "base_lin_vel", "base_ang_vel",
                                             "joint_pos", "joint_vel", "actions"}));
  EXPECT_EQ(ObservationSize(ObservationSet::kBeyondMimic), 160);
  EXPECT_EQ(ObservationSize(ObservationSet::kNoStateEstimation), 154);
  EXPECT_EQ(ObservationSize(ObservationSet::kHorizon), 160 + 5 * 38 + 9);
  EXPECT_EQ(ParseObservationSet("no_state_estimation", "x"), ObservationSet::kNoStateEstimation);
  EXPECT_THROW(ParseObservationSet("beyond", "x"), Error);
}

// On the reference's own state the anchor terms are zero / identity, the command and joint terms
// are the reference's, the velocities the scene's.
TEST(Observation, DescribesTheSceneAgainstTheReference) {
  const motion::Clip demo = DemoClip();
  sim::Scene scene;
  const ReferenceTrack ref(demo, scene);
  const int t = 40;
  scene.SetState(demo, t);
  std::vector<float> last(29), obs(160);
  for (int j = 0; j < 29; ++j) last[static_cast<size_t>(j)] = 0.01f * static_cast<float>(j);
  BuildObservation(ObservationSet::kBeyondMimic, ref, t, scene, last, obs);
  for (int j = 0; j < 29; ++j) {
    EXPECT_NEAR(obs[static_cast<size_t>(j)], demo.joint_pos(t, j), 1e-5);
    EXPECT_NEAR(obs[static_cast<size_t>(29 + j)], ref.dq(t)[j], 1e-4);
    EXPECT_NEAR(obs[static_cast<size_t>(73 + j)],
                demo.joint_pos(t, j) - scene.joints()[j].default_q, 1e-5);
    EXPECT_NEAR(obs[static_cast<size_t>(131 + j)], last[static_cast<size_t>(j)], 1e-7);
  }
  // The reference anchor where the robot's is: position 0, orientation identity (6D).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(obs[static_cast<size_t>(58 + i)], 0.0, 1e-4);
  const double identity6[6] = {1, 0, 0, 1, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(obs[static_cast<size_t>(61 + i)], identity6[i], 1e-4);
  // Base angular velocity: MuJoCo's free-joint angular velocity (body frame).
  const int v = scene.ids().root_dof;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs[static_cast<size_t>(70 + i)], scene.data()->qvel[v + 3 + i], 1e-5);
  }
  // Base linear velocity: the free joint's world-frame velocity in the pelvis frame.
  const int rq = scene.ids().root_qpos;
  const Eigen::Quaterniond pelvis(scene.data()->qpos[rq + 3], scene.data()->qpos[rq + 4],
                                  scene.data()->qpos[rq + 5], scene.data()->qpos[rq + 6]);
  const Eigen::Vector3d lin_b =
      pelvis.toRotationMatrix().transpose() *
      Eigen::Vector3d(scene.data()->qvel[v], scene.data()->qvel[v + 1], scene.data()->qvel[v + 2]);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(obs[static_cast<size_t>(67 + i)], lin_b[i], 1e-5);
  EXPECT_GT(lin_b.norm(), 0.01);  // the demo moves at frame 40
  // Joint velocities: the scene's (SetState's central differences: the reference's dq).
  for (int j = 0; j < 29; ++j) EXPECT_NEAR(obs[static_cast<size_t>(102 + j)], ref.dq(t)[j], 1e-3);

  // Move the robot 0.3 m along world x, turned 90 degrees about z: the reference anchor is then
  // 0.3 m behind it in its own frame (-x world = +y in a frame turned by +90 degrees).
  const Eigen::Vector3d before = scene.BodyPos(scene.ids().bodies.torso);
  mjData* d = scene.mutable_data();
  const int r = scene.ids().root_qpos;
  d->qpos[r] += 0.3;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q0(d->qpos[r + 3], d->qpos[r + 4], d->qpos[r + 5], d->qpos[r + 6]);
  const Eigen::Quaterniond q1 = turn * q0;
  d->qpos[r + 3] = q1.w();
  d->qpos[r + 4] = q1.x();
  d->qpos[r + 5] = q1.y();
  d->qpos[r + 6] = q1.z();
  // Rotating the pelvis about z also swings the torso about the pelvis: compare with geometry.
  mj_forward(scene.model(), d);
  BuildObservation(ObservationSet::kBeyondMimic, ref, t, scene, last, obs);
  const Eigen::Vector3d expected =
      scene.BodyQuat(scene.ids().bodies.torso).toRotationMatrix().transpose() *
      (before - scene.BodyPos(scene.ids().bodies.torso));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(obs[static_cast<size_t>(58 + i)], expected[i], 1e-4);
  EXPECT_GT(expected.norm(), 0.2);  // the 0.3 m shift and the swing about the pelvis

  // Without state estimation: the same values minus the anchor position and base velocity.
  std::vector<float> small(154);
  BuildObservation(ObservationSet::kNoStateEstimation, ref, t, scene, last, small);
  for (int i = 0; i < 58; ++i)
    EXPECT_EQ(small[static_cast<size_t>(i)], obs[static_cast<size_t>(i)]);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(small[static_cast<size_t>(58 + i)], obs[static_cast<size_t>(61 + i)]);
  }
  for (int i = 0; i < 3 + 29 * 3; ++i) {
    EXPECT_EQ(small[static_cast<size_t>(64 + i)], obs[static_cast<size_t>(70 + i)]);
  }
  EXPECT_THROW(
      BuildObservation(ObservationSet::kHorizon, ref, t, scene, last, std::span<float>(obs)),
      Error);
}

TEST(Normalizer, MatchesTheMeanAndVarianceOfEverySample) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(2.0f, 3.0f);
  std::vector<float> all;
  Normalizer n;
  n.Reset(4);
  for (int batch : {7, 1, 30}) {
    std::vector<float> x(static_cast<size_t>(batch * 4));
    for (float& v : x) v = g(rng);
    n.Update(x, batch);
    all.insert(all.end(), x.begin(), x.end());
  }
  const int total = static_cast<int>(all.size() / 4);
  EXPECT_EQ(n.count, total);
  for (int c = 0; c < 4; ++c) {
    double mean = 0, var = 0;
    for (int i = 0; i < total; ++i) mean += all[static_cast<size_t>(4 * i + c)];
    mean /= total;
    for (int i = 0; i < total; ++i) {
      var += std::pow(all[static_cast<size_t>(4 * i + c)] - mean, 2);
    }
    var /= total;
    EXPECT_NEAR(n.mean[c], mean, 1e-4);
    EXPECT_NEAR(n.var[c], var, 1e-3);
  }
}

TEST(MlpPolicy, ActsAsTheNetworkSaysAndRoundTrips) {
  const sim::Scene scene;
  MlpPolicy p = MlpPolicy::Init(ObservationSet::kBeyondMimic, {3}, scene.joints(), 7);
  ASSERT_EQ(p.layers().size(), 2u);
  EXPECT_EQ(p.layers()[0].weight.rows(), 3);
  EXPECT_EQ(p.layers()[0].weight.cols(), 160);
  EXPECT_EQ(p.layers()[1].weight.rows(), 29);
  for (int i = 0; i < 160; ++i) {
    p.normalizer().mean[i] = 0.5f;
    p.normalizer().var[i] = 4.0f;
  }
  std::vector<float> obs(160), a(29);
  for (int i = 0; i < 160; ++i) obs[static_cast<size_t>(i)] = 0.01f * static_cast<float>(i) - 0.3f;
  p.Act(obs, a);
  // By hand: x = (obs - 0.5) / (2 + 0.01), h = elu(W0 x + b0), a = W1 h + b1.
  Eigen::VectorXf x(160);
  for (int i = 0; i < 160; ++i) x[i] = (obs[static_cast<size_t>(i)] - 0.5f) / 2.01f;
  Eigen::VectorXf h = p.layers()[0].weight * x + p.layers()[0].bias;
  for (int i = 0; i < 3; ++i) h[i] = h[i] > 0 ? h[i] : std::expm1(h[i]);
  const Eigen::VectorXf want = p.layers()[1].weight * h + p.layers()[1].bias;
  for (int j = 0; j < 29; ++j) EXPECT_NEAR(a[static_cast<size_t>(j)], want[j], 1e-5);

  // q* = default + scale a, the table's gains; ActionFor inverts it.
  const sim::PdCommand cmd = p.Command(a);
  for (int j = 0; j < 29; ++j) {
    EXPECT_NEAR(cmd.q[j], scene.joints()[j].default_q + scene.joints()[j].ActionScale() * a[j],
                1e-9);
    EXPECT_EQ(cmd.kp[j], scene.joints()[j].kp);
    EXPECT_EQ(cmd.tau[j], 0.0);
  }
  std::vector<float> back(29);
  p.ActionFor(cmd.q, back);
  for (int j = 0; j < 29; ++j)
    EXPECT_NEAR(back[static_cast<size_t>(j)], a[static_cast<size_t>(j)], 1e-5);

  const std::filesystem::path dir = test_support::MakeTempDir("policy");
  p.stage = "dagger";
  p.iterations = 12;
  p.Save(dir / "p.npz");
  const MlpPolicy q = MlpPolicy::Load(dir / "p.npz");
  EXPECT_EQ(q.stage, "dagger");
  EXPECT_EQ(q.iterations, 12);
  EXPECT_EQ(q.hidden(), std::vector<int>{3});
  std::vector<float> a2(29);
  q.Act(obs, a2);
  EXPECT_EQ(a2, a);
  // numpy's view of it: BeyondMimic's metadata names.
  const motion::NpzEntries e = motion::ReadNpz(dir / "p.npz");
  EXPECT_EQ(e.at("observation_names").ToStrings().front(), "command");
  EXPECT_EQ(e.at("joint_names").ToStrings().size(), 29u);

  // Bad checkpoints name the file and what is wrong.
  motion::NpzEntries broken = e;
  broken.erase("W1");
  motion::WriteNpz(dir / "broken.npz", broken);
  try {
    MlpPolicy::Load(dir / "broken.npz");
    ADD_FAILURE() << "no throw";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("no entry 'W1'"), std::string::npos) << err.what();
  }
  broken = e;
  broken["obs_mean"] = motion::NpyArray::FromFloats({3}, std::vector<float>{1, 2, 3});
  motion::WriteNpz(dir / "broken.npz", broken);
  EXPECT_THROW(MlpPolicy::Load(dir / "broken.npz"), Error);
  EXPECT_THROW(MlpPolicy::Load(dir / "missing.npz"), Error);
}

// An untrained policy whose last layer is zero commands the default pose: the tracker's
// command is the table's default pose with its gains, whatever the reference.
TEST(PolicyTracker, AZeroPolicyHoldsTheDefaultPose) {
  sim::Scene scene;
  MlpPolicy p = MlpPolicy::Init(ObservationSet::kNoStateEstimation, {16}, scene.joints(), 1);
  p.layers().back().weight.setZero();
  p.layers().back().bias.setZero();
  tracking::PolicyTracker tracker(std::move(p));
  const motion::Clip demo = DemoClip();
  tracking::RolloutOptions options;
  options.max_frames = 20;
  const tracking::RolloutResult r = tracking::RunRollout(scene, tracker, demo, options);
  EXPECT_EQ(r.frames, 20);
  const sim::PdCommand hold = sim::PdCommand::HoldDefault(scene.joints());
  const sim::PdCommand cmd = tracker.Act(scene, 20);
  EXPECT_TRUE(cmd.q.isApprox(hold.q, 1e-9));
  EXPECT_TRUE(cmd.kp.isApprox(hold.kp));
  EXPECT_EQ(tracker.last_observation().size(), 154u);
  EXPECT_EQ(tracker.Diagnostics()["steps"].get<int>(), r.frames);
  // Without a checkpoint key the registry says what to give.
  try {
    tracking::MakeTracker("policy");
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs 'checkpoint: PATH'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dart::policy
