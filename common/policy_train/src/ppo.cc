#include "dart/policy_train/ppo.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <torch/torch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <thread>

#include "actor_net.h"
#include "dart/core/error.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/policy/observation.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/fall_detector.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::policy_train {
namespace {

namespace nn = torch::nn;
using Clock = std::chrono::steady_clock;
constexpr int kJoints = sim::kNumJoints;
constexpr int kBodies = 14;
constexpr int kCriticExtra = kBodies * 9 + 6 + 6;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double QuatAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// A training clip prepared once: its reference track (anchor by FK), the bodies' reference
// states, the expected hand-box contacts per frame.
struct PreparedClip {
  const TrainingClip* source = nullptr;
  policy::ReferenceTrack track;
  motion::Clip kinematic;                           // body states by FK on the scene's model
  std::vector<int> bodies;                          // BeyondMimic's 14 in `kinematic`
  std::vector<std::array<bool, 2>> hands_expected;  // left, right per frame
};

struct CriticNet : nn::Module {
  CriticNet(int in, const std::vector<int>& hidden) {
    int prev = in;
    for (size_t l = 0; l <= hidden.size(); ++l) {
      const int out = l < hidden.size() ? hidden[l] : 1;
      linears.push_back(register_module(fmt::format("c{}", l), nn::Linear(prev, out)));
      prev = out;
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    for (size_t l = 0; l < linears.size(); ++l) {
      x = linears[l]->forward(x);
      if (l + 1 < linears.size()) x = torch::elu(x);
    }
    return x.squeeze(-1);
  }
  std::vector<nn::Linear> linears;
};

// One environment: a scene tracking a clip from some start frame.
struct Env {
  std::unique_ptr<sim::Scene> scene;
  const PreparedClip* clip = nullptr;
  std::vector<int> body_ids;  // the 14 bodies in the scene
  int frame = 0, start = 0, length = 0;
  double ret = 0;
  std::array<float, kJoints> last_action{};
  std::mt19937_64 rng;
  double next_push = 0;
  double base_box_mass = 0, base_box_friction = 0;
  std::vector<float> obs, critic_obs;
  // The step's outcome.
  float reward = 0;
  bool terminal = false, timeout = false;
  // Episodes that ended during the iteration (return, seconds, fell).
  std::vector<std::array<double, 3>> ended;
};

class Trainer {
 public:
  // `fixed_start` >= 0: every episode starts at that frame (an evaluation), else at a random one.
  Trainer(policy::MlpPolicy& policy, const std::vector<TrainingClip>& clips,
          const PpoOptions& options, int fixed_start = -1)
      : policy_(policy), options_(options), fall_(), fixed_start_(fixed_start) {
    for (const TrainingClip& c : clips) Prepare(c);
    envs_.resize(static_cast<size_t>(options.envs));
    for (size_t i = 0; i < envs_.size(); ++i) {
      envs_[i].rng.seed(options.seed * 1000003ULL + i);
      Reset(envs_[i]);
    }
  }

  std::vector<Env>& envs() { return envs_; }
  const PpoOptions& options() const { return options_; }

  // Builds both observations of every env (parallel).
  void Observe() {
    Parallel([&](Env& e) { ObserveEnv(e); });
  }

  // Applies actions (n_envs x 29, policy units) and steps physics (parallel).
  void Act(const float* actions) {
    Parallel([&](Env& e) {
      const size_t i = static_cast<size_t>(&e - envs_.data());
      StepEnv(e, actions + i * kJoints);
    });
  }

 private:
  template <typename F>
  void Parallel(F&& f) {
    std::atomic<size_t> next{0};
    std::mutex m;
    std::string error;
    auto worker = [&] {
      for (size_t i = next++; i < envs_.size(); i = next++) {
        try {
          f(envs_[i]);
        } catch (const std::exception& ex) {
          std::lock_guard<std::mutex> lock(m);
          error = ex.what();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, options_.threads); ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (!error.empty()) Fail("ppo: {}", error);
  }

  void Prepare(const TrainingClip& c) {
    PreparedClip p;
    p.source = &c;
    const sim::Scene scene(c.scene);
    p.track = policy::ReferenceTrack(c.clip, scene);
    p.kinematic.fps = c.clip.fps;
    p.kinematic.root_pos = c.clip.root_pos;
    p.kinematic.root_quat = c.clip.root_quat;
    p.kinematic.joint_pos = c.clip.joint_pos;
    motion::ComputeForwardKinematics(scene.model(), p.kinematic);
    for (auto name : robot::TrackedBodyNames()) {
      const int b = p.kinematic.BodyIndex(std::string(name));
      if (b < 0) Fail("ppo: {}: no body '{}' in the model", c.name, name);
      p.bodies.push_back(b);
    }
    p.hands_expected.assign(static_cast<size_t>(c.clip.frames()), {false, false});
    if (c.task && c.task->has_box() && c.clip.has_object()) {
      const tasks::ContactSchedule s = c.task->ExpectedContacts(c.clip);
      for (size_t k = 0; k < s.pairs.size(); ++k) {
        const int hand = s.pairs[k].robot == "left_hand"    ? 0
                         : s.pairs[k].robot == "right_hand" ? 1
                                                            : -1;
        if (hand < 0) continue;
        for (int t = 0; t < c.clip.frames(); ++t) {
          if (s.expected(t, static_cast<Eigen::Index>(k)) > 0.5) {
            p.hands_expected[static_cast<size_t>(t)][static_cast<size_t>(hand)] = true;
          }
        }
      }
    }
    clips_.push_back(std::move(p));
  }

  void Reset(Env& e) {
    const PreparedClip& c =
        clips_[std::uniform_int_distribution<size_t>(0, clips_.size() - 1)(e.rng)];
    if (!e.scene || e.clip != &c) {
      e.scene = std::make_unique<sim::Scene>(c.source->scene);
      e.body_ids.clear();
      for (auto name : robot::TrackedBodyNames())
        e.body_ids.push_back(e.scene->BodyId(std::string(name)));
      if (e.scene->has_box()) {
        const int b = e.scene->ids().box_body, g = e.scene->ids().box_geom;
        e.base_box_mass = e.scene->model()->body_mass[b];
        e.base_box_friction = e.scene->model()->geom_friction[3 * g];
      }
    }
    e.clip = &c;
    const int frames = c.source->clip.frames();
    e.start = fixed_start_ >= 0
                  ? fixed_start_
                  : std::uniform_int_distribution<int>(0, std::max(0, frames - 2))(e.rng);
    e.frame = e.start;
    e.length = 0;
    e.ret = 0;
    e.last_action.fill(0);
    Randomise(e);
    e.scene->SetState(c.source->clip, e.start);
    e.next_push = options_.push_interval_s;
  }

  void Randomise(Env& e) {
    mjModel* m = e.scene->mutable_model();
    auto draw = [&](double lo, double hi) {
      return lo >= hi ? lo : std::uniform_real_distribution<double>(lo, hi)(e.rng);
    };
    if (e.scene->has_box()) {
      const int b = e.scene->ids().box_body, g = e.scene->ids().box_geom;
      const double scale = draw(options_.box_mass_scale_min, options_.box_mass_scale_max);
      const double ratio = e.base_box_mass * scale / m->body_mass[b];
      m->body_mass[b] *= ratio;
      for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= ratio;
      m->geom_friction[3 * g] = e.base_box_friction * draw(options_.box_friction_scale_min,
                                                           options_.box_friction_scale_max);
    }
    if (options_.foot_friction_max <= 0) return;  // the model's own
    const double foot = draw(options_.foot_friction_min, options_.foot_friction_max);
    for (int g = 0; g < m->ngeom; ++g) {
      const sim::GeomRole r = e.scene->role(g);
      if (r == sim::GeomRole::kLeftFoot || r == sim::GeomRole::kRightFoot) {
        m->geom_friction[3 * g] = foot;
      }
    }
  }

  void ObserveEnv(Env& e) {
    const sim::Scene& s = *e.scene;
    const policy::RobotSnapshot robot = policy::Snapshot(s);
    sim::JointVector default_q;
    for (int j = 0; j < kJoints; ++j) default_q[j] = s.joints()[j].default_q;
    const int target = e.frame + 1;
    e.obs.resize(static_cast<size_t>(policy_.observation_size()));
    policy::BuildObservation(policy_.observation_set(), e.clip->track, target, robot, default_q,
                             e.last_action, e.obs);
    // Privileged: BeyondMimic's 160, then the bodies in the anchor frame, the box, foot forces.
    const int n = policy::ObservationSize(policy::ObservationSet::kBeyondMimic);
    e.critic_obs.resize(static_cast<size_t>(n + kCriticExtra));
    policy::BuildObservation(policy::ObservationSet::kBeyondMimic, e.clip->track, target, robot,
                             default_q, e.last_action, std::span<float>(e.critic_obs.data(), n));
    const Eigen::Matrix3d to_anchor = robot.anchor_quat.toRotationMatrix().transpose();
    size_t k = static_cast<size_t>(n);
    auto put = [&](double v) { e.critic_obs[k++] = static_cast<float>(v); };
    for (int b : e.body_ids) {
      const Eigen::Vector3d p = to_anchor * (s.BodyPos(b) - robot.anchor_pos);
      for (int i = 0; i < 3; ++i) put(p[i]);
      double six[6];
      policy::Rotation6D(to_anchor * s.BodyQuat(b).toRotationMatrix(), six);
      for (double v : six) put(v);
    }
    const mjData* d = s.data();
    if (s.has_box()) {
      const Eigen::Vector3d p = to_anchor * (s.BodyPos(s.ids().box_body) - robot.anchor_pos);
      const int dof = s.ids().box_dof;
      const Eigen::Vector3d v =
          to_anchor * Eigen::Vector3d(d->qvel[dof], d->qvel[dof + 1], d->qvel[dof + 2]);
      for (int i = 0; i < 3; ++i) put(p[i]);
      for (int i = 0; i < 3; ++i) put(v[i]);
    } else {
      for (int i = 0; i < 6; ++i) put(0);
    }
    Eigen::Vector3d feet[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const sim::GeomRole r1 = s.role(con.geom1), r2 = s.role(con.geom2);
      const bool floor = r1 == sim::GeomRole::kFloor || r2 == sim::GeomRole::kFloor;
      const sim::GeomRole other = r1 == sim::GeomRole::kFloor ? r2 : r1;
      if (!floor || (other != sim::GeomRole::kLeftFoot && other != sim::GeomRole::kRightFoot)) {
        continue;
      }
      mjtNum f[6];
      mj_contactForce(s.model(), d, c, f);
      // The contact frame's rows are its axes in the world: normal first.
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(con.frame);
      feet[other == sim::GeomRole::kLeftFoot ? 0 : 1] +=
          frame.transpose() * Eigen::Vector3d(f[0], f[1], f[2]);
    }
    for (const auto& f : feet) {
      for (int i = 0; i < 3; ++i) put(f[i] / 100.0);  // in 100 N
    }
  }

  void StepEnv(Env& e, const float* action) {
    sim::Scene& s = *e.scene;
    const PreparedClip& c = *e.clip;
    std::array<float, kJoints> a{};
    std::copy_n(action, kJoints, a.begin());
    const sim::PdCommand cmd = policy_.Command(a);
    if (options_.push_interval_s > 0 && s.time() >= e.next_push) {
      mjData* d = s.mutable_data();
      std::uniform_real_distribution<double> u(-options_.push_velocity, options_.push_velocity);
      for (int i = 0; i < 2; ++i) d->qvel[s.ids().root_dof + i] += u(e.rng);
      e.next_push = s.time() + options_.push_interval_s;
    }
    const sim::StepResult step = s.Step(cmd);
    ++e.frame;
    ++e.length;
    const int t = c.track.Clamp(e.frame);
    e.terminal = !step.status.ok();
    double r = 0;
    if (!e.terminal) {
      const motion::Clip& k = c.kinematic;
      const int torso = c.bodies[7];
      const Eigen::Vector3d ref_anchor = k.BodyPos(t, torso);
      const Eigen::Quaterniond ref_anchor_q = k.BodyQuat(t, torso);
      const Eigen::Vector3d anchor = s.BodyPos(e.body_ids[7]);
      const Eigen::Quaterniond anchor_q = s.BodyQuat(e.body_ids[7]);
      auto gauss = [](double err, double sigma) { return std::exp(-err / (sigma * sigma)); };
      r += 0.5 * gauss((ref_anchor - anchor).squaredNorm(), 0.3);
      r += 0.5 * gauss(std::pow(QuatAngle(ref_anchor_q, anchor_q), 2), 0.4);
      double pos = 0, ori = 0, lin = 0, ang = 0;
      const mjData* d = s.data();
      for (int i = 0; i < kBodies; ++i) {
        const int rb = c.bodies[static_cast<size_t>(i)], sb = e.body_ids[static_cast<size_t>(i)];
        pos += ((k.BodyPos(t, rb) - ref_anchor) - (s.BodyPos(sb) - anchor)).squaredNorm();
        ori += std::pow(QuatAngle(k.BodyQuat(t, rb), s.BodyQuat(sb)), 2);
        // MuJoCo's cvel: angular then linear, at the subtree CoM, in the world frame; the
        // reference's FK velocities are the bodies' frames': a fair proxy for tracking.
        const mjtNum* cv = d->cvel + 6 * sb;
        const Eigen::Vector3d w(cv[0], cv[1], cv[2]), v(cv[3], cv[4], cv[5]);
        lin += (Eigen::Vector3d(k.body_lin_vel_w.block<1, 3>(t, 3 * rb).transpose()) - v)
                   .squaredNorm();
        ang += (Eigen::Vector3d(k.body_ang_vel_w.block<1, 3>(t, 3 * rb).transpose()) - w)
                   .squaredNorm();
      }
      r += gauss(pos / kBodies, 0.3) + gauss(ori / kBodies, 0.4) + gauss(lin / kBodies, 1.0) +
           gauss(ang / kBodies, 3.14);
      double rate = 0;
      for (int j = 0; j < kJoints; ++j) rate += std::pow(a[j] - e.last_action[j], 2);
      r -= 0.1 * rate;
      const sim::JointVector q = s.pd().JointPositions(d);
      double beyond = 0;
      for (int j = 0; j < kJoints; ++j) {
        const auto& jt = s.joints()[j];
        beyond += std::max(0.0, jt.lower + 0.02 - q[j]) + std::max(0.0, q[j] - (jt.upper - 0.02));
      }
      r -= 10.0 * beyond;
      if (s.has_box() && c.source->clip.has_object()) {
        r += gauss((c.source->clip.ObjectPos(t) - s.BodyPos(s.ids().box_body)).squaredNorm(), 0.3);
        const auto& want = c.hands_expected[static_cast<size_t>(t)];
        const int expected = want[0] + want[1];
        if (expected > 0) {
          r += 0.5 * ((want[0] && step.box_touched[0]) + (want[1] && step.box_touched[1])) /
               static_cast<double>(expected);
        }
      }
      r *= s.control_dt();
      e.terminal = fall_.Check(s, sim::FallReference::FromClip(c.kinematic, t)).fallen;
    }
    e.reward = static_cast<float>(r);
    e.ret += r;
    e.last_action = a;
    const bool end_of_clip = e.frame >= c.source->clip.frames() - 1;
    e.timeout = !e.terminal && (end_of_clip || e.length >= options_.max_episode_frames);
    if (e.terminal || e.timeout) {
      e.ended.push_back({e.ret, e.length * s.control_dt(), e.terminal ? 1.0 : 0.0});
      Reset(e);
    }
  }

  policy::MlpPolicy& policy_;
  PpoOptions options_;
  sim::FallDetector fall_;
  int fixed_start_ = -1;
  std::vector<PreparedClip> clips_;
  std::vector<Env> envs_;
};

}  // namespace

PolicyReturn EvaluateReturn(const policy::MlpPolicy& policy, const TrainingClip& clip,
                            const PpoOptions& options, int start_frame) {
  PpoOptions o = options;
  o.envs = 1;
  o.threads = 1;
  o.box_mass_scale_min = o.box_mass_scale_max = 1;
  o.box_friction_scale_min = o.box_friction_scale_max = 1;
  o.foot_friction_min = o.foot_friction_max = 0;
  o.push_interval_s = 0;
  o.max_episode_frames = clip.clip.frames();
  o.seed = options.seed + static_cast<uint64_t>(start_frame);
  policy::MlpPolicy copy = policy;
  if (start_frame < 0 || start_frame >= clip.clip.frames() - 1) {
    Fail("ppo: start frame {} outside the clip's {} frames", start_frame, clip.clip.frames());
  }
  Trainer trainer(copy, {clip}, o, start_frame);
  Env& e = trainer.envs()[0];
  std::vector<float> action(kJoints);
  while (e.ended.empty()) {
    trainer.Observe();
    copy.Act(e.obs, action);
    trainer.Act(action.data());
  }
  PolicyReturn r;
  r.total = e.ended[0][0];
  r.tracked_s = e.ended[0][1];
  r.fell = e.ended[0][2] > 0.5;
  return r;
}

int CriticObservationSize() {
  return policy::ObservationSize(policy::ObservationSet::kBeyondMimic) + kCriticExtra;
}

PpoOptions PpoOptions::FromConfig(const Config& s) {
  PpoOptions o;
  auto i = [&](const char* key, int& v, double lo, double hi) {
    v = static_cast<int>(s.GetInt(key, v, Range::Between(lo, hi)));
  };
  auto d = [&](const char* key, double& v, double lo, double hi) {
    v = s.GetDouble(key, v, Range::Between(lo, hi));
  };
  i("iterations", o.iterations, 1, 1e7);
  i("envs", o.envs, 1, 1e5);
  i("steps", o.steps, 1, 1e5);
  i("max_episode_frames", o.max_episode_frames, 2, 1e6);
  d("gamma", o.gamma, 0, 1);
  d("lambda", o.lambda, 0, 1);
  d("clip", o.clip, 0.01, 1);
  i("epochs", o.epochs, 1, 1000);
  i("minibatches", o.minibatches, 1, 1e5);
  d("lr", o.lr, 1e-7, 1);
  d("desired_kl", o.desired_kl, 0, 1);
  d("value_coef", o.value_coef, 0, 100);
  d("entropy_coef", o.entropy_coef, 0, 1);
  d("max_grad_norm", o.max_grad_norm, 0, 1e3);
  d("init_std", o.init_std, 1e-3, 10);
  if (s.Has("critic_hidden")) {
    o.critic_hidden.clear();
    for (double h : s.GetDoubles("critic_hidden", std::nullopt, Range::Between(1, 8192))) {
      if (h != std::floor(h)) Fail("{}: critic_hidden: {} is not a whole number", s.file(), h);
      o.critic_hidden.push_back(static_cast<int>(h));
    }
  }
  i("critic_pretrain_iterations", o.critic_pretrain_iterations, 0, 1e6);
  d("box_mass_scale_min", o.box_mass_scale_min, 0.1, 10);
  d("box_mass_scale_max", o.box_mass_scale_max, 0.1, 10);
  d("box_friction_scale_min", o.box_friction_scale_min, 0.1, 10);
  d("box_friction_scale_max", o.box_friction_scale_max, 0.1, 10);
  d("foot_friction_min", o.foot_friction_min, 0.01, 5);
  d("foot_friction_max", o.foot_friction_max, 0.01, 5);
  d("push_interval_s", o.push_interval_s, 0, 1e4);
  d("push_velocity", o.push_velocity, 0, 10);
  i("threads", o.threads, 1, 1024);
  o.seed = static_cast<uint64_t>(
      s.GetInt("seed", static_cast<int64_t>(o.seed), Range::Between(0, 1e15)));
  s.CheckNoUnknownKeys();
  return o;
}

std::vector<PpoIteration> TrainPpo(policy::MlpPolicy& policy,
                                   const std::vector<TrainingClip>& clips,
                                   const PpoOptions& options,
                                   const std::filesystem::path& state_file,
                                   const PpoObserver& observer) {
  if (clips.empty()) Fail("ppo: no training clips");
  torch::manual_seed(options.seed);
  at::set_num_threads(std::max(1, options.threads));
  Trainer trainer(policy, clips, options);
  const int n_envs = options.envs, n_obs = policy.observation_size();
  const int n_critic = CriticObservationSize();
  ActorNet actor(policy);
  CriticNet critic(n_critic, options.critic_hidden);
  torch::Tensor log_std =
      torch::full({kJoints}, std::log(options.init_std), torch::requires_grad());
  policy::Normalizer critic_norm;
  critic_norm.Reset(n_critic);
  // A resumed critic knows its returns already: no pre-training then.
  const bool resumed = !state_file.empty() && std::filesystem::exists(state_file);
  if (resumed) {
    torch::serialize::InputArchive in;
    in.load_from(state_file.string());
    critic.load(in);
    in.read("log_std", log_std);
    torch::Tensor mean, var, count;
    in.read("critic_mean", mean);
    in.read("critic_var", var);
    in.read("critic_count", count);
    if (mean.numel() != n_critic) Fail("ppo {}: critic of another size", state_file.string());
    std::copy_n(mean.data_ptr<float>(), n_critic, critic_norm.mean.data());
    std::copy_n(var.data_ptr<float>(), n_critic, critic_norm.var.data());
    critic_norm.count = count.item<double>();
  }
  std::vector<torch::Tensor> actor_params = actor.parameters();
  actor_params.push_back(log_std);
  torch::optim::Adam actor_opt(actor_params, torch::optim::AdamOptions(options.lr));
  torch::optim::Adam critic_opt(critic.parameters(), torch::optim::AdamOptions(options.lr));
  double lr = options.lr;
  const torch::Tensor obs_mean = torch::from_blob(policy.normalizer().mean.data(), {n_obs}).clone();
  const torch::Tensor obs_std =
      torch::from_blob(policy.normalizer().var.data(), {n_obs}).clone().sqrt() +
      policy::kNormalizerEps;

  std::vector<PpoIteration> rows;
  const int64_t first = policy.iterations;
  const int T = options.steps;
  for (int it = 0; it < options.iterations; ++it) {
    const auto t0 = Clock::now();
    PpoIteration row;
    row.iteration = static_cast<int>(first + it);
    row.critic_only = !resumed && it < options.critic_pretrain_iterations;
    std::vector<float> obs_buf(static_cast<size_t>(T * n_envs * n_obs));
    std::vector<float> critic_buf(static_cast<size_t>(T * n_envs * n_critic));
    torch::Tensor actions = torch::zeros({T, n_envs, kJoints});
    torch::Tensor logps = torch::zeros({T, n_envs});
    torch::Tensor values = torch::zeros({T + 1, n_envs});
    torch::Tensor rewards = torch::zeros({T, n_envs});
    torch::Tensor dones = torch::zeros({T, n_envs});
    for (Env& e : trainer.envs()) e.ended.clear();
    double physics = 0, network = 0;
    auto critic_input = [&](const float* raw, int64_t n) {
      const torch::Tensor m = torch::from_blob(critic_norm.mean.data(), {n_critic}).clone();
      const torch::Tensor sd = torch::from_blob(critic_norm.var.data(), {n_critic}).clone().sqrt() +
                               policy::kNormalizerEps;
      return (torch::from_blob(const_cast<float*>(raw), {n, n_critic}).clone() - m) / sd;
    };
    for (int t = 0; t <= T; ++t) {
      auto p0 = Clock::now();
      trainer.Observe();
      physics += Seconds(p0, Clock::now());
      std::vector<float> c_now(static_cast<size_t>(n_envs * n_critic));
      std::vector<float> o_now(static_cast<size_t>(n_envs * n_obs));
      for (int i = 0; i < n_envs; ++i) {
        const Env& e = trainer.envs()[static_cast<size_t>(i)];
        std::copy(e.obs.begin(), e.obs.end(), o_now.begin() + i * n_obs);
        std::copy(e.critic_obs.begin(), e.critic_obs.end(), c_now.begin() + i * n_critic);
      }
      if (t == T) {
        torch::NoGradGuard g;
        values[T] = critic.forward(critic_input(c_now.data(), n_envs));
        break;
      }
      critic_norm.Update(c_now, n_envs);
      std::copy(o_now.begin(), o_now.end(), obs_buf.begin() + t * n_envs * n_obs);
      std::copy(c_now.begin(), c_now.end(), critic_buf.begin() + t * n_envs * n_critic);
      p0 = Clock::now();
      torch::Tensor a;
      {
        torch::NoGradGuard g;
        const torch::Tensor x =
            (torch::from_blob(o_now.data(), {n_envs, n_obs}).clone() - obs_mean) / obs_std;
        const torch::Tensor mu = actor.forward(x);
        const torch::Tensor sd = log_std.exp();
        a = mu + sd * torch::randn_like(mu);
        logps[t] = (-0.5 * ((a - mu) / sd).pow(2) - log_std - 0.5 * std::log(2 * M_PI)).sum(-1);
        values[t] = critic.forward(critic_input(c_now.data(), n_envs));
        actions[t] = a;
      }
      network += Seconds(p0, Clock::now());
      p0 = Clock::now();
      const torch::Tensor ac = a.contiguous();
      trainer.Act(ac.data_ptr<float>());
      physics += Seconds(p0, Clock::now());
      for (int i = 0; i < n_envs; ++i) {
        const Env& e = trainer.envs()[static_cast<size_t>(i)];
        float r = e.reward;
        // Time-outs bootstrap: gamma V(s) stands for the value after the cut (rsl_rl).
        if (e.timeout) r += static_cast<float>(options.gamma) * values[t][i].item<float>();
        rewards[t][i] = r;
        dones[t][i] = (e.terminal || e.timeout) ? 1.0f : 0.0f;
        row.mean_reward += e.reward;
      }
    }
    row.mean_reward /= static_cast<double>(T * n_envs);
    double ret = 0, len = 0;
    for (const Env& e : trainer.envs()) {
      for (const auto& x : e.ended) {
        ret += x[0];
        len += x[1];
        row.falls += x[2] > 0.5;
        ++row.episodes;
      }
    }
    if (row.episodes > 0) {
      row.mean_return = ret / row.episodes;
      row.mean_episode_s = len / row.episodes;
    }
    // GAE.
    torch::Tensor adv = torch::zeros({T, n_envs});
    {
      torch::Tensor last = torch::zeros({n_envs});
      for (int t = T - 1; t >= 0; --t) {
        const torch::Tensor not_done = 1.0 - dones[t];
        const torch::Tensor delta =
            rewards[t] + options.gamma * values[t + 1] * not_done - values[t];
        last = delta + options.gamma * options.lambda * not_done * last;
        adv[t] = last;
      }
    }
    const torch::Tensor returns = (adv + values.slice(0, 0, T)).reshape({-1});
    const int64_t n = static_cast<int64_t>(T) * n_envs;
    torch::Tensor flat_adv = adv.reshape({-1});
    flat_adv = (flat_adv - flat_adv.mean()) / (flat_adv.std() + 1e-8);
    const torch::Tensor x_actor =
        (torch::from_blob(obs_buf.data(), {n, n_obs}).clone() - obs_mean) / obs_std;
    const torch::Tensor x_critic = critic_input(critic_buf.data(), n);
    const torch::Tensor old_logp = logps.reshape({-1});
    const torch::Tensor old_values = values.slice(0, 0, T).reshape({-1});
    const torch::Tensor acts = actions.reshape({n, kJoints});
    const auto u0 = Clock::now();
    double vsum = 0, ssum = 0, esum = 0, ksum = 0;
    int batches = 0;
    const int64_t mb = std::max<int64_t>(1, n / options.minibatches);
    for (int epoch = 0; epoch < options.epochs; ++epoch) {
      const torch::Tensor order = torch::randperm(n, torch::kLong);
      for (int64_t b = 0; b + mb <= n; b += mb) {
        const torch::Tensor idx = order.slice(0, b, b + mb);
        const torch::Tensor v = critic.forward(x_critic.index_select(0, idx));
        const torch::Tensor ret_b = returns.index_select(0, idx);
        const torch::Tensor v_old = old_values.index_select(0, idx);
        const torch::Tensor v_clipped = v_old + (v - v_old).clamp(-options.clip, options.clip);
        const torch::Tensor value_loss =
            torch::max((v - ret_b).pow(2), (v_clipped - ret_b).pow(2)).mean();
        torch::Tensor loss = options.value_coef * value_loss;
        torch::Tensor surrogate = torch::zeros({});
        torch::Tensor entropy = torch::zeros({});
        torch::Tensor kl = torch::zeros({});
        if (!row.critic_only) {
          const torch::Tensor mu = actor.forward(x_actor.index_select(0, idx));
          const torch::Tensor a_b = acts.index_select(0, idx);
          const torch::Tensor sd = log_std.exp();
          const torch::Tensor logp =
              (-0.5 * ((a_b - mu) / sd).pow(2) - log_std - 0.5 * std::log(2 * M_PI)).sum(-1);
          const torch::Tensor ratio = (logp - old_logp.index_select(0, idx)).exp();
          const torch::Tensor adv_b = flat_adv.index_select(0, idx);
          surrogate =
              -torch::min(ratio * adv_b, ratio.clamp(1 - options.clip, 1 + options.clip) * adv_b)
                   .mean();
          entropy = (log_std + 0.5 * std::log(2 * M_PI * M_E)).sum();
          kl = (old_logp.index_select(0, idx) - logp).mean();
          loss = loss + surrogate - options.entropy_coef * entropy;
        }
        actor_opt.zero_grad();
        critic_opt.zero_grad();
        loss.backward();
        nn::utils::clip_grad_norm_(critic.parameters(), options.max_grad_norm);
        critic_opt.step();
        if (!row.critic_only) {
          nn::utils::clip_grad_norm_(actor_params, options.max_grad_norm);
          actor_opt.step();
          const double k = kl.item<double>();
          if (options.desired_kl > 0) {
            if (k > 2 * options.desired_kl) lr = std::max(1e-5, lr / 1.5);
            if (k < options.desired_kl / 2 && k >= 0) lr = std::min(1e-2, lr * 1.5);
            for (auto& g : actor_opt.param_groups()) {
              static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
            }
            for (auto& g : critic_opt.param_groups()) {
              static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
            }
          }
        }
        vsum += value_loss.item<double>();
        ssum += surrogate.item<double>();
        esum += entropy.item<double>();
        ksum += kl.item<double>();
        ++batches;
      }
    }
    row.value_loss = vsum / std::max(1, batches);
    row.surrogate = ssum / std::max(1, batches);
    row.entropy = esum / std::max(1, batches);
    row.kl = ksum / std::max(1, batches);
    row.lr = lr;
    row.std = log_std.exp().mean().item<double>();
    row.update_s = Seconds(u0, Clock::now());
    row.physics_s = physics;
    row.network_s = network;
    if (!row.critic_only) actor.CopyTo(policy);
    policy.stage = "ppo";
    policy.iterations = row.iteration + 1;
    if (!state_file.empty()) {
      torch::serialize::OutputArchive out;
      critic.save(out);
      out.write("log_std", log_std.detach());
      out.write("critic_mean", torch::from_blob(critic_norm.mean.data(), {n_critic}).clone());
      out.write("critic_var", torch::from_blob(critic_norm.var.data(), {n_critic}).clone());
      out.write("critic_count", torch::tensor(critic_norm.count));
      out.save_to(state_file.string());
    }
    row.wall_s = Seconds(t0, Clock::now());
    rows.push_back(row);
    if (observer) observer(row, policy);
  }
  return rows;
}

}  // namespace dart::policy_train
