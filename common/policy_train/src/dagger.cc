#include "dart/policy_train/dagger.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "actor_net.h"
#include "dart/core/blas_check.h"
#include "dart/core/error.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/tracking/rollout.h"
#include "dart/tracking/tracker.h"

namespace dart::policy_train {
namespace {

namespace nn = torch::nn;
constexpr int kJoints = sim::kNumJoints;

// The executed command is the teacher's with probability beta, else the student's; every state
// is labelled by the teacher (TeacherLabel) and recorded with the student's observation.
class DaggerTracker : public tracking::Tracker {
 public:
  DaggerTracker(tracking::Tracker& teacher, tracking::PolicyTracker& student, double beta,
                bool teacher_start, uint64_t seed, double clip, std::vector<float>& obs,
                std::vector<float>& labels)
      : teacher_(teacher),
        student_(student),
        beta_(beta),
        teacher_start_(teacher_start),
        rng_(seed),
        clip_(clip),
        obs_(obs),
        labels_(labels) {}
  std::string name() const override { return "dagger"; }
  void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) override {
    teacher_.Reset(reference, start_frame, scene);
    student_.Reset(reference, start_frame, scene);
  }
  // The teacher's corrected start, or the reference as given (as the student is evaluated).
  const motion::Clip* StartReference() const override {
    return teacher_start_ ? teacher_.StartReference() : nullptr;
  }
  sim::PdCommand Act(const sim::Scene& scene, int frame) override {
    const sim::PdCommand teacher = teacher_.Act(scene, frame);
    const sim::PdCommand student = student_.Act(scene, frame);
    const sim::JointVector q = scene.pd().JointPositions(scene.data());
    const sim::JointVector dq = scene.pd().JointVelocities(scene.data());
    std::array<float, kJoints> label{};
    TeacherLabel(teacher, q, dq, student_.policy(), clip_, label);
    const std::vector<float>& o = student_.last_observation();
    // A state that blew up (the steps before a simulation error: velocities of 1e35 were seen,
    // which wreck the normaliser) teaches nothing: not recorded. |value| < 1e4 holds for every
    // observation of a robot within the scene's limits (max_qvel 1e3).
    const auto sane = [](float v) { return std::isfinite(v) && std::abs(v) < 1e4f; };
    if (std::all_of(o.begin(), o.end(), sane) && std::all_of(label.begin(), label.end(), sane)) {
      obs_.insert(obs_.end(), o.begin(), o.end());
      labels_.insert(labels_.end(), label.begin(), label.end());
    }
    return std::uniform_real_distribution<double>(0, 1)(rng_) < beta_ ? teacher : student;
  }

 private:
  tracking::Tracker& teacher_;
  tracking::PolicyTracker& student_;
  double beta_;
  bool teacher_start_;
  std::mt19937_64 rng_;
  double clip_;
  std::vector<float>& obs_;
  std::vector<float>& labels_;
};

struct EpisodeResult {
  std::vector<float> obs, labels;
  bool completed = false;
  double tracked_s = 0;
};

// Runs one round's episodes on `threads` workers.
std::vector<EpisodeResult> RunEpisodes(const policy::MlpPolicy& policy,
                                       const std::vector<TrainingClip>& clips,
                                       const DaggerOptions& options, double beta, uint64_t seed,
                                       StartSampler& starts) {
  std::vector<EpisodeResult> results(static_cast<size_t>(options.episodes));
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::string error;
  auto worker = [&](int w) {
    // One teacher per task: each task's references are tracked with its tracker_options.
    std::map<const tasks::Task*, std::unique_ptr<tracking::Tracker>> teachers;
    const std::optional<Config> teacher_overrides =
        options.teacher_config.empty()
            ? std::nullopt
            : std::optional<Config>(Config::Parse(options.teacher_config, "dagger teacher_config"));
    auto teacher_for = [&](const TrainingClip& c) -> tracking::Tracker& {
      auto& t = teachers[c.task.get()];
      if (!t) {
        t = c.task ? tracking::MakeTracker(options.teacher, *c.task, teacher_overrides)
                   : tracking::MakeTracker(options.teacher,
                                           teacher_overrides.value_or(Config::Parse(
                                               "{}", "<defaults of the dagger teacher>")));
      }
      return *t;
    };
    tracking::PolicyTracker student(policy);
    for (int i = next++; i < options.episodes; i = next++) {
      std::mt19937_64 rng(seed * 1000003ULL + static_cast<uint64_t>(i));
      const EpisodeStart start = starts.Sample(rng);
      const TrainingClip& c = clips[static_cast<size_t>(start.clip)];
      tracking::RolloutOptions ro;
      ro.start_frame = start.frame;
      ro.max_frames = options.max_episode_frames;
      EpisodeResult& r = results[static_cast<size_t>(i)];
      // Per episode: the whole episode is the teacher's (beta 1) or the student's (beta 0).
      const double step_beta =
          options.mixing == DaggerOptions::Mixing::kEpisode
              ? (std::uniform_real_distribution<double>(0, 1)(rng) < beta ? 1.0 : 0.0)
              : beta;
      try {
        sim::Scene scene(c.scene);
        DaggerTracker dagger(teacher_for(c), student, step_beta,
                             options.start_state == DaggerOptions::StartState::kTeacher, rng(),
                             options.action_clip, r.obs, r.labels);
        const tracking::RolloutResult out = tracking::RunRollout(scene, dagger, c.clip, ro);
        r.completed = out.completed;
        r.tracked_s = out.tracked_duration;
        // A fall (not the episode's length running out) counts where it happened.
        if (out.fell) starts.RecordFailure(start.clip, out.start_frame + out.frames - 1);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = fmt::format("{}: {}", c.name, e.what());
        return;
      }
    }
    (void)w;
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::max(1, options.threads); ++w) pool.emplace_back(worker, w);
  for (auto& t : pool) t.join();
  if (!error.empty()) Fail("dagger: {}", error);
  return results;
}

}  // namespace

DaggerOptions DaggerOptions::FromConfig(const Config& s) {
  DaggerOptions o;
  o.rounds = static_cast<int>(s.GetInt("rounds", o.rounds, Range::Between(1, 100000)));
  o.episodes = static_cast<int>(s.GetInt("episodes", o.episodes, Range::Between(1, 1000000)));
  o.max_episode_frames = static_cast<int>(
      s.GetInt("max_episode_frames", o.max_episode_frames, Range::Between(2, 100000)));
  o.beta_decay = s.GetDouble("beta_decay", o.beta_decay, Range::Between(0, 1));
  o.mixing = s.GetEnum("mixing", {"step", "episode"}, "step") == "episode"
                 ? DaggerOptions::Mixing::kEpisode
                 : DaggerOptions::Mixing::kStep;
  o.epochs = static_cast<int>(s.GetInt("epochs", o.epochs, Range::Between(1, 100000)));
  o.batch = static_cast<int>(s.GetInt("batch", o.batch, Range::Between(1, 1 << 20)));
  o.lr = s.GetDouble("lr", o.lr, Range::Between(1e-7, 1));
  o.max_samples =
      static_cast<int>(s.GetInt("max_samples", o.max_samples, Range::Between(1, 1 << 28)));
  o.action_clip = s.GetDouble("action_clip", o.action_clip, Range::Between(0.1, 1000));
  if (s.Has("hidden")) {
    o.hidden.clear();
    for (double h : s.GetDoubles("hidden", std::nullopt, Range::Between(1, 8192))) {
      if (h != std::floor(h)) Fail("{}: hidden: {} is not a whole number", s.file(), h);
      o.hidden.push_back(static_cast<int>(h));
    }
  }
  o.observation = policy::ParseObservationSet(
      s.GetString("observation", policy::ToString(o.observation)), s.file() + ": observation");
  o.teacher = s.GetString("teacher", o.teacher);
  o.teacher_config = s.GetString("teacher_config", o.teacher_config);
  o.threads = static_cast<int>(s.GetInt("threads", o.threads, Range::Between(1, 1024)));
  o.seed = static_cast<uint64_t>(
      s.GetInt("seed", static_cast<int64_t>(o.seed), Range::Between(0, 1e15)));
  o.start_state = s.GetEnum("start_state", {"teacher", "reference"}, "teacher") == "reference"
                      ? DaggerOptions::StartState::kReference
                      : DaggerOptions::StartState::kTeacher;
  o.start = StartSamplingOptions::FromConfig(s, o.start.alpha);
  s.CheckNoUnknownKeys();
  return o;
}

TrainingClip TaskTrainingClip(std::string name, motion::Clip clip,
                              std::shared_ptr<const tasks::Task> task) {
  TrainingClip c;
  c.name = std::move(name);
  c.clip = std::move(clip);
  c.scene = tracking::TaskSceneOptions(*task, c.clip);
  c.task = std::move(task);
  return c;
}

std::vector<int> FrameCounts(const std::vector<TrainingClip>& clips) {
  std::vector<int> frames;
  frames.reserve(clips.size());
  for (const TrainingClip& c : clips) frames.push_back(std::max(2, c.clip.frames()));
  return frames;
}

void TeacherLabel(const sim::PdCommand& teacher, const sim::JointVector& q,
                  const sim::JointVector& dq, const policy::MlpPolicy& policy, double clip,
                  std::span<float> action) {
  for (int j = 0; j < kJoints; ++j) {
    const double tau = teacher.kp[j] * (teacher.q[j] - q[j]) +
                       teacher.kd[j] * (teacher.dq[j] - dq[j]) + teacher.tau[j];
    const double q_label = q[j] + (tau + policy.kd()[j] * dq[j]) / policy.kp()[j];
    const double a = (q_label - policy.default_q()[j]) / policy.action_scale()[j];
    action[static_cast<size_t>(j)] = static_cast<float>(std::clamp(a, -clip, clip));
  }
}

std::vector<DaggerRound> TrainDagger(policy::MlpPolicy& policy,
                                     const std::vector<TrainingClip>& clips,
                                     const DaggerOptions& options, const DaggerObserver& observer) {
  if (clips.empty()) Fail("dagger: no training clips");
  torch::manual_seed(options.seed);
  // The networks on one thread, libtorch's and OpenBLAS's: with more, their spinning workers took
  // the cores the physics workers need (policy_train_bench: PPO at 2 threads ran at 0.5x of 1
  // with both, 1.0x with libtorch's alone, DAgger 0.87x).
  at::set_num_threads(1);
  const ScopedBlasThreads one_blas_thread(1);
  const int n_obs = policy.observation_size();
  std::vector<float> data_obs, data_labels;  // the aggregated dataset, row-major
  ActorNet net(policy);
  torch::optim::Adam optim(net.parameters(), torch::optim::AdamOptions(options.lr));
  std::vector<DaggerRound> rows;
  const int first_round = static_cast<int>(policy.iterations);
  StartSampler starts(FrameCounts(clips), options.start);
  for (int k = 0; k < options.rounds; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    DaggerRound row;
    row.round = first_round + k;
    row.beta = std::pow(options.beta_decay, row.round);
    const std::vector<EpisodeResult> episodes =
        RunEpisodes(policy, clips, options, row.beta,
                    options.seed * 7919ULL + static_cast<uint64_t>(row.round), starts);
    starts.Step();
    row.start_concentration = starts.Concentration();
    std::vector<float> new_obs;
    double tracked = 0;
    for (const EpisodeResult& e : episodes) {
      new_obs.insert(new_obs.end(), e.obs.begin(), e.obs.end());
      data_obs.insert(data_obs.end(), e.obs.begin(), e.obs.end());
      data_labels.insert(data_labels.end(), e.labels.begin(), e.labels.end());
      row.to_end += e.completed;
      tracked += e.tracked_s;
    }
    row.episodes = static_cast<int>(episodes.size());
    row.mean_tracked_s = tracked / std::max(1, row.episodes);
    policy.normalizer().Update(new_obs, static_cast<int>(new_obs.size() / n_obs));
    // The oldest samples leave past max_samples.
    const int64_t samples = static_cast<int64_t>(data_labels.size() / kJoints);
    if (samples > options.max_samples) {
      const int64_t drop = samples - options.max_samples;
      data_obs.erase(data_obs.begin(), data_obs.begin() + drop * n_obs);
      data_labels.erase(data_labels.begin(), data_labels.begin() + drop * kJoints);
    }
    const int64_t n = static_cast<int64_t>(data_labels.size() / kJoints);
    row.samples = static_cast<int>(n);
    if (n > 0) {
      const torch::Tensor mean = torch::from_blob(policy.normalizer().mean.data(), {n_obs}).clone();
      const torch::Tensor std =
          torch::from_blob(policy.normalizer().var.data(), {n_obs}).clone().sqrt() +
          policy::kNormalizerEps;
      const torch::Tensor x =
          (torch::from_blob(data_obs.data(), {n, n_obs}, torch::kFloat32) - mean) / std;
      const torch::Tensor y = torch::from_blob(data_labels.data(), {n, kJoints}, torch::kFloat32);
      double epoch_loss = 0;
      for (int epoch = 0; epoch < options.epochs; ++epoch) {
        const torch::Tensor order = torch::randperm(n, torch::kLong);
        double sum = 0;
        int64_t seen = 0;
        for (int64_t b = 0; b < n; b += options.batch) {
          const torch::Tensor idx = order.slice(0, b, std::min(n, b + options.batch));
          const torch::Tensor loss =
              torch::mse_loss(net.forward(x.index_select(0, idx)), y.index_select(0, idx));
          optim.zero_grad();
          loss.backward();
          optim.step();
          sum += loss.item<double>() * static_cast<double>(idx.size(0));
          seen += idx.size(0);
        }
        epoch_loss = sum / static_cast<double>(std::max<int64_t>(1, seen));
      }
      row.loss = epoch_loss;
      net.CopyTo(policy);
    }
    policy.stage = "dagger";
    policy.iterations = row.round + 1;
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(row);
    if (observer) observer(row, policy);
  }
  return rows;
}

}  // namespace dart::policy_train
