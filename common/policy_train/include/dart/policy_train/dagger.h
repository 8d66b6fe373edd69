// Stage 1 of the tracking policy's training (issue 21): DAgger from the whole-body controller.
// Each round, episodes run on the training clips (a clip and a start frame drawn uniformly, or
// where the student fell most: start_sampling: adaptive, start_sampler.h), the
// executed command being the teacher's (`wbc`) with probability beta = beta_decay^round and the
// student's otherwise; at every visited state the teacher labels the student's observation with
// the action that gives the teacher's torque at the policy's gains:
//   tau_wbc = kp_w (q*_w - q) + kd_w (dq*_w - dq) + tau_ff        (the teacher's PD law, unclamped)
//   q_label = q + (tau_wbc + kd_p dq) / kp_p,  a_label = (q_label - default_q) / action_scale
// clipped to +-action_clip (the policy's PD has dq* = 0 and no feed-forward). The dataset grows
// every round (the oldest samples dropped past max_samples); the observation normaliser takes
// every new observation; the actor (libtorch, the MLP of mlp_policy.h) is fitted by Adam on the
// mean squared action error, then copied into the Eigen policy. Episodes run on worker threads,
// each with its own scene, teacher and student.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/motion/clip.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy_train/start_sampler.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task.h"

namespace dart::policy_train {

struct DaggerOptions {
  int rounds = 10;
  int episodes = 16;             // per round
  int max_episode_frames = 250;  // 5 s at 50 fps
  double beta_decay = 0.5;       // beta = beta_decay^round: round 0 is the teacher's alone
  // Who executes: kStep (each control step the teacher with probability beta) or kEpisode (a
  // whole episode the teacher's with probability beta, else the student's); key `mixing`.
  enum class Mixing { kStep, kEpisode };
  Mixing mixing = Mixing::kStep;
  int epochs = 20;  // passes over the dataset per round
  int batch = 256;
  double lr = 1e-3;
  int max_samples = 200000;
  double action_clip = 10.0;
  std::vector<int> hidden = {512, 256, 128};
  policy::ObservationSet observation = policy::ObservationSet::kNoStateEstimation;
  std::string teacher = "wbc";
  std::string teacher_config = "";  // YAML of the teacher's options ("" = its defaults)
  int threads = 2;
  uint64_t seed = 1;
  // Where an episode's physics starts (key `start_state`): kTeacher, the teacher's corrected
  // start (wbc's filtered clip: soles flat on the floor), as the teacher is evaluated; or
  // kReference, the reference as given at the start frame, as the evaluator starts the student
  // (`policy` has no corrected start). They differ on raw mocap (the shared demo's first frame:
  // 0.23 rad, 0.15 m), not on the seeds, which are filtered when authored (docs/policy.md).
  enum class StartState { kReference, kTeacher };
  StartState start_state = StartState::kTeacher;
  // Episode starts (start_sampler.h): a Step after each round, so alpha weighs a round's falls.
  StartSamplingOptions start{
      .adaptive = false, .alpha = 0.2, .uniform_ratio = 0.1, .bin_frames = 50};
  // Reads the keys above (the observation set by name) over the defaults; unknown keys named.
  static DaggerOptions FromConfig(const Config& section);
};

struct DaggerRound {
  int round = 0;
  double beta = 1;
  int samples = 0;  // in the dataset after the round
  double loss = 0;  // mean squared action error of the last epoch
  int episodes = 0;
  int to_end = 0;  // episodes tracked to their end
  double mean_tracked_s = 0;
  double start_concentration = 1;  // the likeliest start bin over the uniform one, after it
  double wall_s = 0;
};

// One training reference, the scene it runs in (its box: tracking::ResolveBox) and its task
// (whose tracker_options the teacher takes; null: the teacher's own defaults).
struct TrainingClip {
  std::string name;
  motion::Clip clip;
  sim::SceneOptions scene;
  std::shared_ptr<const tasks::Task> task;
};

// A reference of `task` in the task's scene (tracking::TaskSceneOptions: the box from the task and
// the clip), as `dart tracker train` and the trainer service train on it.
TrainingClip TaskTrainingClip(std::string name, motion::Clip clip,
                              std::shared_ptr<const tasks::Task> task);

// Each clip's frame count, as StartSampler takes them (at least 2).
std::vector<int> FrameCounts(const std::vector<TrainingClip>& clips);

// What a round reports as it ends, with the policy as it is then (to save it).
using DaggerObserver = std::function<void(const DaggerRound&, const policy::MlpPolicy&)>;

// Trains `policy` (fresh or resumed; its stage becomes "dagger" and its iterations count the
// rounds) on `clips` (at the scenes' control rate, checked). Returns one row per round. Throws
// dart::Error for no clips or a clip its scene cannot run.
std::vector<DaggerRound> TrainDagger(policy::MlpPolicy& policy,
                                     const std::vector<TrainingClip>& clips,
                                     const DaggerOptions& options,
                                     const DaggerObserver& observer = {});

// The label of DAgger: the action that makes the policy's PD give the teacher's torque at the
// current state (above).
void TeacherLabel(const sim::PdCommand& teacher, const sim::JointVector& q,
                  const sim::JointVector& dq, const policy::MlpPolicy& policy, double clip,
                  std::span<float> action);

}  // namespace dart::policy_train
