// The tracking policy's actor as it runs (issue 21): the observation normaliser (rsl_rl's
// EmpiricalNormalization: (x - mean) / (std + 0.01), mean and variance kept over every sample
// seen in training), then an MLP with ELU activations (BeyondMimic's actor: 512, 256, 128 hidden
// units), giving one action per joint; the joint targets are q* = default_q + action_scale * a
// (action_scale = 0.25 effort / kp, BeyondMimic's), held with the joint table's kp / kd, no
// feed-forward, dq* = 0. Plain Eigen in float: no libtorch at run time, so an evaluator or the
// deploy runs it on its own thread next to the physics.
//
// A checkpoint is an .npz (numpy reads it): format, observation (set name), observation_names,
// hidden, joint_names, default_q, action_scale, kp, kd, obs_mean, obs_var, obs_count, W0, b0,
// W1, b1, ... (float32, W as out x in), stage, iterations (docs/policy.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "dart/policy/observation.h"
#include "dart/robot/joint_table.h"
#include "dart/sim/pd_control.h"

namespace dart::policy {

inline constexpr int64_t kPolicyFormat = 1;
inline constexpr float kNormalizerEps = 0.01f;

using MatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct DenseLayer {
  MatrixXf weight;       // out x in
  Eigen::VectorXf bias;  // out
};

// Running mean and variance of the observations (Welford over batches).
struct Normalizer {
  Eigen::VectorXf mean, var;
  double count = 0;
  void Reset(int size);
  // Adds n samples, row-major n x size.
  void Update(std::span<const float> samples, int n);
};

class MlpPolicy {
 public:
  // Fresh weights as torch.nn.Linear initialises them (uniform in +-1/sqrt(fan_in)), from `seed`;
  // the gains, default pose and action scale from `joints`. Throws dart::Error for an empty or
  // non-positive hidden size.
  static MlpPolicy Init(ObservationSet set, const std::vector<int>& hidden,
                        const robot::JointTable& joints, uint64_t seed);
  // Throws dart::Error naming the file and what is wrong (missing entry, shape, joint names
  // other than the G1's, format version).
  static MlpPolicy Load(const std::filesystem::path& path);
  void Save(const std::filesystem::path& path) const;

  ObservationSet observation_set() const { return set_; }
  int observation_size() const { return ObservationSize(set_); }
  int action_size() const { return sim::kNumJoints; }
  const std::vector<int>& hidden() const { return hidden_; }

  // a = MLP(normalise(obs)). Not thread-safe (scratch buffers): one policy per thread.
  void Act(std::span<const float> obs, std::span<float> action) const;
  // The PD command of an action.
  sim::PdCommand Command(std::span<const float> action) const;
  // The action that commands joint targets q (the inverse of Command's q).
  void ActionFor(const sim::JointVector& q, std::span<float> action) const;

  Normalizer& normalizer() { return normalizer_; }
  const Normalizer& normalizer() const { return normalizer_; }
  std::vector<DenseLayer>& layers() { return layers_; }
  const std::vector<DenseLayer>& layers() const { return layers_; }
  const sim::JointVector& default_q() const { return default_q_; }
  const sim::JointVector& action_scale() const { return action_scale_; }
  const sim::JointVector& kp() const { return kp_; }
  const sim::JointVector& kd() const { return kd_; }

  // What training wrote: "init", "dagger", "ppo", and the iterations behind it.
  std::string stage = "init";
  int64_t iterations = 0;

 private:
  ObservationSet set_ = ObservationSet::kBeyondMimic;
  std::vector<int> hidden_;
  std::vector<DenseLayer> layers_;
  Normalizer normalizer_;
  sim::JointVector default_q_, action_scale_, kp_, kd_;
  mutable std::vector<Eigen::VectorXf> scratch_;
};

}  // namespace dart::policy
