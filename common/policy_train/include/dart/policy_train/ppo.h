// Stage 2 of the tracking policy's training (issue 21): PPO fine-tuning of the (distilled) actor,
// as BeyondMimic trains it (facts.md "BeyondMimic / mjlab tracking"), sized for a CPU:
//
// - vectorised environments: `envs` scenes, each on a training clip from a uniformly drawn start
//   frame (or BeyondMimic's adaptive draw: start_sampling: adaptive, start_sampler.h, a Step per
//   control step); physics on `threads` worker threads, the networks batched on the calling thread;
// - the actor is the policy's MLP (its normaliser frozen: the distilled policy's input stays what
//   it was trained on) with a Gaussian of learned, state-independent log std; the critic is its own
//   MLP on the *privileged* observation (asymmetric): BeyondMimic's 160 actor values, the 14
//   bodies' positions (3) and orientations (6D) in the robot's anchor frame, the box's position
//   and velocity in that frame (6), and the feet's contact forces with the floor (2 x 3); its own
//   running normaliser;
// - rewards, each exp(-err / sigma^2) x weight x dt (dt 0.02): anchor position (sigma 0.3, w 0.5)
//   and orientation (0.4, 0.5), body positions relative to the anchor (0.3, 1.0), body
//   orientations (0.4, 1.0), body linear (1.0, 1.0) and angular velocities (3.14, 1.0); action rate
//   -0.1 |a - a_prev|^2; joint limits -10 (per rad beyond the soft range); plus, for clips with a
//   box, the box position (sigma 0.3, w 1.0) and the hands' contact with it where the task expects
//   it (w 0.5, the fraction of expected hands touching);
// - terminations as the evaluator's fall rule (sim/fall_detector.h) and simulation errors (no
//   bootstrap); time-outs (the clip's end or max_episode_frames) bootstrap gamma V(s) (rsl_rl);
// - GAE (gamma, lambda), the clipped surrogate and clipped value loss, an entropy bonus, Adam
//   with rsl_rl's adaptive learning rate (KL target), gradient-norm clipping;
// - the critic pre-trained alone for `critic_pretrain_iterations` on the returns of the policy as
//   it is (the actor frozen), so that a distilled actor is not wrecked at the start
//   (arXiv 2602.23804, facts.md);
// - domain randomisation per episode: the box's mass and friction scaled, the feet's friction
//   drawn from a range, and pushes (a random pelvis velocity change every push interval);
// - optionally (anchor_weight > 0) a term that keeps the actor near the one it started from:
//   anchor_weight x the mean squared difference of their mean actions on the iteration's states
//   (a KL penalty towards the distilled actor: at a fixed std s, KL = |mu - mu0|^2 / 2 s^2).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy_train/dagger.h"
#include "dart/policy_train/start_sampler.h"

namespace dart::policy_train {

struct PpoOptions {
  int iterations = 100;
  int envs = 16;
  int steps = 24;                // per environment per iteration (BeyondMimic: 24)
  int max_episode_frames = 500;  // 10 s
  double gamma = 0.99, lambda = 0.95;
  double clip = 0.2;
  int epochs = 5, minibatches = 4;
  double lr = 3e-5;         // Adam; adapted by the KL rule within [1e-5, 1e-2] when desired_kl > 0
  double desired_kl = 0.0;  // rsl_rl's adaptive schedule (BeyondMimic 0.01); 0: fixed lr
  double value_coef = 1.0, entropy_coef = 0.005, max_grad_norm = 1.0;
  double init_std = 0.1;  // of the actions (units of the action scale) at the start
  std::vector<int> critic_hidden = {512, 256, 128};
  int critic_pretrain_iterations = 10;
  // A reward term beside BeyondMimic's, for the fitness product's leg term: weight x
  // exp(-mean over the 12 leg joints of (q - q_ref)^2 / sigma^2) per step (0: none). BeyondMimic's
  // terms track bodies, not joints; the fitness's R_leg (sigma 0.04 rad) is what fell most when
  // PPO fine-tuned a distilled student (docs/policy.md).
  double reward_leg_weight = 0.0;
  double reward_leg_sigma = 0.04;  // rad
  // The actor kept near the one this run started from (the distilled actor): + anchor_weight x
  // mean over samples and joints of (mu - mu_start)^2 in the actor's loss (0: none). At CPU batch
  // sizes the policy gradient alone moved a distilled student away from its teacher's behaviour
  // (docs/policy.md).
  double anchor_weight = 0.0;
  // Randomisation (1 / 0 ranges turn a term off).
  double box_mass_scale_min = 0.8, box_mass_scale_max = 1.2;
  double box_friction_scale_min = 0.8, box_friction_scale_max = 1.2;
  double foot_friction_min = 0.3, foot_friction_max = 1.2;  // mjlab's range; max 0: the model's
  double push_interval_s = 0;                               // 0: no pushes
  double push_velocity = 0.5;  // m/s, the largest pelvis velocity change of a push
  int threads = 2;
  uint64_t seed = 1;
  StartSamplingOptions start;  // BeyondMimic's alpha 0.001 per step
  static PpoOptions FromConfig(const Config& section);
};

struct PpoIteration {
  int iteration = 0;
  bool critic_only = false;   // a critic pre-training iteration
  double mean_reward = 0;     // per step, over the iteration's samples
  double mean_return = 0;     // of the episodes that ended in the iteration (0 when none)
  double mean_episode_s = 0;  // their length
  int episodes = 0, falls = 0;
  double value_loss = 0, surrogate = 0, entropy = 0, kl = 0, lr = 0, std = 0;
  double anchor = 0;  // mean squared difference of the mean action from the start actor's
  double physics_s = 0, network_s = 0, update_s = 0, wall_s = 0;  // where the time went
  double start_concentration = 1;  // the likeliest start bin over the uniform one, after it
};

using PpoObserver = std::function<void(const PpoIteration&, const policy::MlpPolicy&)>;

// Fine-tunes `policy` (its stage becomes "ppo"; iterations count on from its own) on `clips`.
// The critic and the log std live in `state_file` when it is not empty (read when it exists, so a
// resumed run continues with them and skips the critic's pre-training; written after every
// iteration). Throws dart::Error for no
// clips or a clip its scene cannot run.
std::vector<PpoIteration> TrainPpo(policy::MlpPolicy& policy,
                                   const std::vector<TrainingClip>& clips,
                                   const PpoOptions& options,
                                   const std::filesystem::path& state_file = {},
                                   const PpoObserver& observer = {});

// The return of the policy's mean action on `clip` from `start_frame` to its end or a fall, with
// the rewards of TrainPpo and no randomisation: what fine-tuning raises.
struct PolicyReturn {
  double total = 0, tracked_s = 0;
  bool fell = false;
};
PolicyReturn EvaluateReturn(const policy::MlpPolicy& policy, const TrainingClip& clip,
                            const PpoOptions& options = {}, int start_frame = 0);

// The critic's privileged observation size (BeyondMimic's 160 + 14 x 9 + 6 + 6).
int CriticObservationSize();

}  // namespace dart::policy_train
