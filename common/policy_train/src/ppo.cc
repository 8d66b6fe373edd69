#include "dart/policy_train/ppo.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>

#include "actor_net.h"
#include "dart/core/blas_check.h"
#include "dart/core/error.h"
#include "ppo_envs.h"

namespace dart::policy_train {
namespace {

namespace nn = torch::nn;
using Clock = std::chrono::steady_clock;
using ppo_detail::Env;
using ppo_detail::kJoints;
using ppo_detail::VecEnvs;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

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

}  // namespace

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
  d("reward_leg_weight", o.reward_leg_weight, 0, 100);
  d("reward_leg_sigma", o.reward_leg_sigma, 1e-3, 10);
  d("anchor_weight", o.anchor_weight, 0, 1e6);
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
  o.start = StartSamplingOptions::FromConfig(s, o.start.alpha);
  s.CheckNoUnknownKeys();
  return o;
}

namespace {

// The actor (the policy's MLP and a learned log std), the critic and its normaliser, their
// optimisers: what an iteration updates and the state file keeps.
class Learner {
 public:
  Learner(const policy::MlpPolicy& policy, const PpoOptions& o)
      : o_(o),
        n_obs_(policy.observation_size()),
        n_critic_(CriticObservationSize()),
        actor_(policy),
        anchor_(policy),
        critic_(n_critic_, o.critic_hidden),
        log_std_(torch::full({kJoints}, std::log(o.init_std), torch::requires_grad())),
        obs_mean_(torch::from_blob(const_cast<float*>(policy.normalizer().mean.data()), {n_obs_})
                      .clone()),
        obs_std_(torch::from_blob(const_cast<float*>(policy.normalizer().var.data()), {n_obs_})
                     .clone()
                     .sqrt() +
                 policy::kNormalizerEps),
        lr_(o.lr) {
    critic_norm_.Reset(n_critic_);
  }

  void Load(const std::filesystem::path& file) {
    torch::serialize::InputArchive in;
    in.load_from(file.string());
    critic_.load(in);
    in.read("log_std", log_std_);
    torch::Tensor mean, var, count;
    in.read("critic_mean", mean);
    in.read("critic_var", var);
    in.read("critic_count", count);
    if (mean.numel() != n_critic_) Fail("ppo {}: a critic of another size", file.string());
    std::copy_n(mean.data_ptr<float>(), n_critic_, critic_norm_.mean.data());
    std::copy_n(var.data_ptr<float>(), n_critic_, critic_norm_.var.data());
    critic_norm_.count = count.item<double>();
  }
  void Save(const std::filesystem::path& file) {
    torch::serialize::OutputArchive out;
    critic_.save(out);
    out.write("log_std", log_std_.detach());
    out.write("critic_mean", torch::from_blob(critic_norm_.mean.data(), {n_critic_}).clone());
    out.write("critic_var", torch::from_blob(critic_norm_.var.data(), {n_critic_}).clone());
    out.write("critic_count", torch::tensor(critic_norm_.count));
    out.save_to(file.string());
  }
  void Optimise() {
    actor_params_ = actor_.parameters();
    actor_params_.push_back(log_std_);
    actor_opt_ =
        std::make_unique<torch::optim::Adam>(actor_params_, torch::optim::AdamOptions(o_.lr));
    critic_opt_ = std::make_unique<torch::optim::Adam>(critic_.parameters(),
                                                       torch::optim::AdamOptions(o_.lr));
  }

  // Samples actions for the envs' observations (n x n_obs, n x n_critic); values and log probs.
  torch::Tensor Act(std::vector<float>& obs, std::vector<float>& critic_obs, int n,
                    torch::Tensor& logp, torch::Tensor& value) {
    torch::NoGradGuard g;
    const torch::Tensor mu = actor_.forward(ActorInput(obs.data(), n));
    torch::Tensor a = mu + log_std_.exp() * torch::randn_like(mu);
    logp = LogProb(a, mu);
    value = critic_.forward(CriticInput(critic_obs.data(), n));
    return a;
  }
  torch::Tensor Value(std::vector<float>& critic_obs, int n) {
    torch::NoGradGuard g;
    return critic_.forward(CriticInput(critic_obs.data(), n));
  }
  void ObserveCritic(const std::vector<float>& critic_obs, int n) {
    critic_norm_.Update(critic_obs, n);
  }

  // One PPO update on an iteration's samples; fills the row's losses.
  void Update(std::vector<float>& obs, std::vector<float>& critic_obs, const torch::Tensor& acts,
              const torch::Tensor& old_logp, const torch::Tensor& old_values,
              const torch::Tensor& returns, torch::Tensor adv, PpoIteration& row) {
    const int64_t n = acts.size(0);
    adv = (adv - adv.mean()) / (adv.std() + 1e-8);
    const torch::Tensor x_actor = ActorInput(obs.data(), n);
    const torch::Tensor x_critic = CriticInput(critic_obs.data(), n);
    // The start actor's mean actions on these states (fixed during the update).
    torch::Tensor mu_start;
    if (o_.anchor_weight > 0 && !row.critic_only) {
      torch::NoGradGuard g;
      mu_start = anchor_.forward(x_actor);
    }
    double vsum = 0, ssum = 0, esum = 0, ksum = 0, asum = 0;
    int batches = 0;
    const int64_t mb = std::max<int64_t>(1, n / o_.minibatches);
    for (int epoch = 0; epoch < o_.epochs; ++epoch) {
      const torch::Tensor order = torch::randperm(n, torch::kLong);
      for (int64_t b = 0; b + mb <= n; b += mb) {
        const torch::Tensor idx = order.slice(0, b, b + mb);
        const torch::Tensor v = critic_.forward(x_critic.index_select(0, idx));
        const torch::Tensor ret = returns.index_select(0, idx);
        const torch::Tensor v_old = old_values.index_select(0, idx);
        const torch::Tensor v_clipped = v_old + (v - v_old).clamp(-o_.clip, o_.clip);
        const torch::Tensor value_loss =
            torch::max((v - ret).pow(2), (v_clipped - ret).pow(2)).mean();
        torch::Tensor loss = o_.value_coef * value_loss;
        torch::Tensor surrogate = torch::zeros({}), entropy = torch::zeros({}),
                      kl = torch::zeros({}), anchor = torch::zeros({});
        if (!row.critic_only) {
          const torch::Tensor mu = actor_.forward(x_actor.index_select(0, idx));
          const torch::Tensor logp = LogProb(acts.index_select(0, idx), mu);
          const torch::Tensor old = old_logp.index_select(0, idx);
          const torch::Tensor ratio = (logp - old).exp();
          const torch::Tensor a = adv.index_select(0, idx);
          surrogate = -torch::min(ratio * a, ratio.clamp(1 - o_.clip, 1 + o_.clip) * a).mean();
          entropy = (log_std_ + 0.5 * std::log(2 * M_PI * M_E)).sum();
          kl = (old - logp).mean();
          loss = loss + surrogate - o_.entropy_coef * entropy;
          if (mu_start.defined()) {
            anchor = (mu - mu_start.index_select(0, idx)).pow(2).mean();
            loss = loss + o_.anchor_weight * anchor;
          }
        }
        actor_opt_->zero_grad();
        critic_opt_->zero_grad();
        loss.backward();
        nn::utils::clip_grad_norm_(critic_.parameters(), o_.max_grad_norm);
        critic_opt_->step();
        if (!row.critic_only) {
          nn::utils::clip_grad_norm_(actor_params_, o_.max_grad_norm);
          actor_opt_->step();
          AdaptRate(kl.item<double>());
        }
        vsum += value_loss.item<double>();
        ssum += surrogate.item<double>();
        esum += entropy.item<double>();
        ksum += kl.item<double>();
        asum += anchor.item<double>();
        ++batches;
      }
    }
    const double nb = std::max(1, batches);
    row.value_loss = vsum / nb;
    row.surrogate = ssum / nb;
    row.entropy = esum / nb;
    row.kl = ksum / nb;
    row.anchor = asum / nb;
    row.lr = lr_;
    row.std = log_std_.exp().mean().item<double>();
  }

  void CopyActorTo(policy::MlpPolicy& policy) const { actor_.CopyTo(policy); }

 private:
  torch::Tensor ActorInput(float* raw, int64_t n) const {
    return (torch::from_blob(raw, {n, n_obs_}).clone() - obs_mean_) / obs_std_;
  }
  torch::Tensor CriticInput(float* raw, int64_t n) {
    const torch::Tensor m = torch::from_blob(critic_norm_.mean.data(), {n_critic_}).clone();
    const torch::Tensor sd = torch::from_blob(critic_norm_.var.data(), {n_critic_}).clone().sqrt() +
                             policy::kNormalizerEps;
    return (torch::from_blob(raw, {n, n_critic_}).clone() - m) / sd;
  }
  torch::Tensor LogProb(const torch::Tensor& a, const torch::Tensor& mu) const {
    return (-0.5 * ((a - mu) / log_std_.exp()).pow(2) - log_std_ - 0.5 * std::log(2 * M_PI))
        .sum(-1);
  }
  // rsl_rl's schedule when desired_kl > 0: / 1.5 above twice the target, x 1.5 below half.
  void AdaptRate(double kl) {
    if (o_.desired_kl <= 0) return;
    if (kl > 2 * o_.desired_kl) lr_ = std::max(1e-5, lr_ / 1.5);
    if (kl < o_.desired_kl / 2 && kl >= 0) lr_ = std::min(1e-2, lr_ * 1.5);
    for (auto* opt : {actor_opt_.get(), critic_opt_.get()}) {
      for (auto& g : opt->param_groups()) {
        static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr_);
      }
    }
  }

  PpoOptions o_;
  int n_obs_, n_critic_;
  mutable ActorNet actor_;
  ActorNet anchor_;  // the actor as the run started (not trained: its parameters not optimised)
  CriticNet critic_;
  torch::Tensor log_std_, obs_mean_, obs_std_;
  policy::Normalizer critic_norm_;
  std::vector<torch::Tensor> actor_params_;
  std::unique_ptr<torch::optim::Adam> actor_opt_, critic_opt_;
  double lr_;
};

// An iteration's samples, time-major (T x envs).
struct Batch {
  std::vector<float> obs, critic_obs;
  torch::Tensor actions, logps, values, rewards, dones;
};

// Steps every env `steps` times with sampled actions; fills the row's reward, episode and time
// figures.
Batch Collect(VecEnvs& envs, Learner& learner, const PpoOptions& o, int n_obs, int n_critic,
              PpoIteration& row) {
  const int T = o.steps, n = o.envs;
  Batch b;
  b.obs.resize(static_cast<size_t>(T) * n * n_obs);
  b.critic_obs.resize(static_cast<size_t>(T) * n * n_critic);
  b.actions = torch::zeros({T, n, kJoints});
  b.logps = torch::zeros({T, n});
  b.values = torch::zeros({T + 1, n});
  b.rewards = torch::zeros({T, n});
  b.dones = torch::zeros({T, n});
  for (Env& e : envs.envs()) e.ended.clear();
  std::vector<float> o_now(static_cast<size_t>(n) * n_obs),
      c_now(static_cast<size_t>(n) * n_critic), r_now(static_cast<size_t>(n)),
      d_now(static_cast<size_t>(n));
  for (int t = 0; t <= T; ++t) {
    auto p0 = Clock::now();
    envs.Observe();
    row.physics_s += Seconds(p0, Clock::now());
    for (int i = 0; i < n; ++i) {
      const Env& e = envs.envs()[static_cast<size_t>(i)];
      std::copy(e.obs.begin(), e.obs.end(), o_now.begin() + static_cast<ptrdiff_t>(i) * n_obs);
      std::copy(e.critic_obs.begin(), e.critic_obs.end(),
                c_now.begin() + static_cast<ptrdiff_t>(i) * n_critic);
    }
    if (t == T) {
      b.values[T] = learner.Value(c_now, n);
      break;
    }
    learner.ObserveCritic(c_now, n);
    std::copy(o_now.begin(), o_now.end(), b.obs.begin() + static_cast<ptrdiff_t>(t) * n * n_obs);
    std::copy(c_now.begin(), c_now.end(),
              b.critic_obs.begin() + static_cast<ptrdiff_t>(t) * n * n_critic);
    p0 = Clock::now();
    torch::Tensor logp, value;
    const torch::Tensor a = learner.Act(o_now, c_now, n, logp, value).contiguous();
    b.actions[t] = a;
    b.logps[t] = logp;
    b.values[t] = value;
    row.network_s += Seconds(p0, Clock::now());
    p0 = Clock::now();
    envs.Act(a.data_ptr<float>());
    row.physics_s += Seconds(p0, Clock::now());
    // One row of rewards and dones per step (not a tensor write per env).
    const torch::Tensor v = value.contiguous();
    const float* v_data = v.data_ptr<float>();
    for (int i = 0; i < n; ++i) {
      const Env& e = envs.envs()[static_cast<size_t>(i)];
      float r = e.reward;
      // Time-outs bootstrap: gamma V(s) stands for the value after the cut (rsl_rl).
      if (e.timeout) r += static_cast<float>(o.gamma) * v_data[i];
      r_now[static_cast<size_t>(i)] = r;
      d_now[static_cast<size_t>(i)] = (e.terminal || e.timeout) ? 1.0f : 0.0f;
      row.mean_reward += e.reward;
    }
    b.rewards[t] = torch::from_blob(r_now.data(), {n});
    b.dones[t] = torch::from_blob(d_now.data(), {n});
  }
  row.mean_reward /= static_cast<double>(T) * n;
  row.start_concentration = envs.starts().Concentration();
  double ret = 0, len = 0;
  for (const Env& e : envs.envs()) {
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
  return b;
}

// GAE over the batch: the advantages (T x envs).
torch::Tensor Advantages(const Batch& b, const PpoOptions& o) {
  const int T = static_cast<int>(b.rewards.size(0));
  torch::Tensor adv = torch::zeros_like(b.rewards);
  torch::Tensor last = torch::zeros({b.rewards.size(1)});
  for (int t = T - 1; t >= 0; --t) {
    const torch::Tensor not_done = 1.0 - b.dones[t];
    const torch::Tensor delta = b.rewards[t] + o.gamma * b.values[t + 1] * not_done - b.values[t];
    last = delta + o.gamma * o.lambda * not_done * last;
    adv[t] = last;
  }
  return adv;
}

}  // namespace

std::vector<PpoIteration> TrainPpo(policy::MlpPolicy& policy,
                                   const std::vector<TrainingClip>& clips,
                                   const PpoOptions& options,
                                   const std::filesystem::path& state_file,
                                   const PpoObserver& observer) {
  if (clips.empty()) Fail("ppo: no training clips");
  torch::manual_seed(options.seed);
  // The networks on one thread, libtorch's and OpenBLAS's: with more, their spinning workers took
  // the cores the physics workers need (policy_train_bench: PPO at 2 threads ran at 0.5x of 1
  // with both, 1.0x with libtorch's alone, DAgger 0.87x).
  at::set_num_threads(1);
  const ScopedBlasThreads one_blas_thread(1);
  VecEnvs envs(policy, clips, options);
  const int n_obs = policy.observation_size(), n_critic = CriticObservationSize();
  Learner learner(policy, options);
  // A resumed critic knows its returns already: no pre-training then.
  const bool resumed = !state_file.empty() && std::filesystem::exists(state_file);
  if (resumed) learner.Load(state_file);
  learner.Optimise();
  std::vector<PpoIteration> rows;
  const int64_t first = policy.iterations;
  const int T = options.steps;
  for (int it = 0; it < options.iterations; ++it) {
    const auto t0 = Clock::now();
    PpoIteration row;
    row.iteration = static_cast<int>(first + it);
    row.critic_only = !resumed && it < options.critic_pretrain_iterations;
    Batch b = Collect(envs, learner, options, n_obs, n_critic, row);
    const torch::Tensor adv = Advantages(b, options);
    const int64_t n = static_cast<int64_t>(T) * options.envs;
    const auto u0 = Clock::now();
    learner.Update(b.obs, b.critic_obs, b.actions.reshape({n, kJoints}), b.logps.reshape({-1}),
                   b.values.slice(0, 0, T).reshape({-1}),
                   (adv + b.values.slice(0, 0, T)).reshape({-1}), adv.reshape({-1}), row);
    row.update_s = Seconds(u0, Clock::now());
    if (!row.critic_only) learner.CopyActorTo(policy);
    policy.stage = "ppo";
    policy.iterations = row.iteration + 1;
    if (!state_file.empty()) learner.Save(state_file);
    row.wall_s = Seconds(t0, Clock::now());
    rows.push_back(row);
    if (observer) observer(row, policy);
  }
  return rows;
}

}  // namespace dart::policy_train
