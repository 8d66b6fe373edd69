#include "dart/policy/mlp_policy.h"

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "dart/core/error.h"
#include "dart/motion/npz.h"
#include "dart/robot/joint_table.h"

namespace dart::policy {
namespace {

using motion::NpyArray;
using motion::NpzEntries;

float Elu(float x) { return x > 0 ? x : std::expm1(x); }

NpyArray Vector(const sim::JointVector& v) {
  return NpyArray::FromDoubles({static_cast<int64_t>(v.size())},
                               std::span<const double>(v.data(), static_cast<size_t>(v.size())));
}

NpyArray Floats(const float* data, std::vector<int64_t> shape) {
  int64_t n = 1;
  for (int64_t s : shape) n *= s;
  return NpyArray::FromFloats(std::move(shape),
                              std::span<const float>(data, static_cast<size_t>(n)));
}

}  // namespace

void Normalizer::Reset(int size) {
  mean = Eigen::VectorXf::Zero(size);
  var = Eigen::VectorXf::Ones(size);
  count = 0;
}

void Normalizer::Update(std::span<const float> samples, int n) {
  const int size = static_cast<int>(mean.size());
  if (n <= 0) return;
  if (static_cast<int>(samples.size()) != n * size) {
    Fail("policy normaliser: {} values for {} samples of {}", samples.size(), n, size);
  }
  const Eigen::Map<const MatrixXf> x(samples.data(), n, size);
  const Eigen::VectorXd batch_mean = x.cast<double>().colwise().mean().transpose();
  const Eigen::VectorXd batch_var =
      (x.cast<double>().rowwise() - batch_mean.transpose()).array().square().colwise().mean();
  const double total = count + n;
  const Eigen::VectorXd m = mean.cast<double>(), v = var.cast<double>();
  const Eigen::VectorXd delta = batch_mean - m;
  const Eigen::VectorXd new_mean = m + delta * (n / total);
  // Chan et al.: the combined second moment of the two groups.
  const Eigen::VectorXd m2 =
      v * count + batch_var * n + delta.array().square().matrix() * (count * n / total);
  mean = new_mean.cast<float>();
  var = (m2 / total).cast<float>();
  count = total;
}

MlpPolicy MlpPolicy::Init(ObservationSet set, const std::vector<int>& hidden,
                          const robot::JointTable& joints, uint64_t seed) {
  if (hidden.empty()) Fail("policy: at least one hidden layer");
  for (int h : hidden) {
    if (h <= 0 || h > 8192) Fail("policy: hidden size {}: expected 1..8192", h);
  }
  MlpPolicy p;
  p.set_ = set;
  p.hidden_ = hidden;
  std::mt19937_64 rng(seed);
  int in = p.observation_size();
  std::vector<int> outs = hidden;
  outs.push_back(sim::kNumJoints);
  for (int out : outs) {
    DenseLayer layer;
    layer.weight.resize(out, in);
    layer.bias.resize(out);
    const float bound = 1.0f / std::sqrt(static_cast<float>(in));
    std::uniform_real_distribution<float> u(-bound, bound);
    for (Eigen::Index i = 0; i < layer.weight.size(); ++i) layer.weight.data()[i] = u(rng);
    for (Eigen::Index i = 0; i < layer.bias.size(); ++i) layer.bias[i] = u(rng);
    p.layers_.push_back(std::move(layer));
    in = out;
  }
  p.normalizer_.Reset(p.observation_size());
  for (int j = 0; j < sim::kNumJoints; ++j) {
    p.default_q_[j] = joints[j].default_q;
    p.action_scale_[j] = joints[j].ActionScale();
    p.kp_[j] = joints[j].kp;
    p.kd_[j] = joints[j].kd;
  }
  return p;
}

void MlpPolicy::Act(std::span<const float> obs, std::span<float> action) const {
  const int n_obs = observation_size();
  if (static_cast<int>(obs.size()) != n_obs || static_cast<int>(action.size()) != action_size()) {
    Fail("policy: observation of {} (expected {}), action of {} (expected {})", obs.size(), n_obs,
         action.size(), action_size());
  }
  scratch_.resize(layers_.size() + 1);
  Eigen::VectorXf& x = scratch_[0];
  x = (Eigen::Map<const Eigen::VectorXf>(obs.data(), n_obs) - normalizer_.mean).array() /
      (normalizer_.var.array().sqrt() + kNormalizerEps);
  for (size_t l = 0; l < layers_.size(); ++l) {
    Eigen::VectorXf& y = scratch_[l + 1];
    y.noalias() = layers_[l].weight * scratch_[l];
    y += layers_[l].bias;
    if (l + 1 < layers_.size()) y = y.unaryExpr(&Elu);
  }
  Eigen::Map<Eigen::VectorXf>(action.data(), action_size()) = scratch_.back();
}

sim::PdCommand MlpPolicy::Command(std::span<const float> action) const {
  if (static_cast<int>(action.size()) != action_size()) {
    Fail("policy: action of {} values, expected {}", action.size(), action_size());
  }
  sim::PdCommand cmd;
  for (int j = 0; j < sim::kNumJoints; ++j) {
    cmd.q[j] = default_q_[j] + action_scale_[j] * action[static_cast<size_t>(j)];
  }
  cmd.kp = kp_;
  cmd.kd = kd_;
  return cmd;
}

void MlpPolicy::ActionFor(const sim::JointVector& q, std::span<float> action) const {
  for (int j = 0; j < sim::kNumJoints; ++j) {
    action[static_cast<size_t>(j)] = static_cast<float>((q[j] - default_q_[j]) / action_scale_[j]);
  }
}

void MlpPolicy::Save(const std::filesystem::path& path) const {
  NpzEntries e;
  const int64_t format = kPolicyFormat;
  e["format"] = NpyArray::FromInt64s({1}, std::span<const int64_t>(&format, 1));
  e["observation"] = NpyArray::FromStrings({1}, {ToString(set_)});
  std::vector<std::string> names;
  for (const auto& t : ObservationTerms(set_)) names.push_back(t.name);
  e["observation_names"] = NpyArray::FromStrings({static_cast<int64_t>(names.size())}, names);
  std::vector<int64_t> hidden(hidden_.begin(), hidden_.end());
  e["hidden"] = NpyArray::FromInt64s({static_cast<int64_t>(hidden.size())}, hidden);
  std::vector<std::string> joint_names(robot::kJointNames.begin(), robot::kJointNames.end());
  e["joint_names"] = NpyArray::FromStrings({static_cast<int64_t>(joint_names.size())}, joint_names);
  e["default_q"] = Vector(default_q_);
  e["action_scale"] = Vector(action_scale_);
  e["kp"] = Vector(kp_);
  e["kd"] = Vector(kd_);
  const int n = observation_size();
  e["obs_mean"] = Floats(normalizer_.mean.data(), {n});
  e["obs_var"] = Floats(normalizer_.var.data(), {n});
  e["obs_count"] = NpyArray::FromDoubles({1}, std::span<const double>(&normalizer_.count, 1));
  for (size_t l = 0; l < layers_.size(); ++l) {
    const DenseLayer& layer = layers_[l];
    e[fmt::format("W{}", l)] =
        Floats(layer.weight.data(), {layer.weight.rows(), layer.weight.cols()});
    e[fmt::format("b{}", l)] = Floats(layer.bias.data(), {layer.bias.size()});
  }
  e["stage"] = NpyArray::FromStrings({1}, {stage});
  e["iterations"] = NpyArray::FromInt64s({1}, std::span<const int64_t>(&iterations, 1));
  motion::WriteNpz(path, e);
}

MlpPolicy MlpPolicy::Load(const std::filesystem::path& path) {
  const NpzEntries e = motion::ReadNpz(path);
  const std::string file = path.string();
  auto get = [&](const std::string& key) -> const NpyArray& {
    const auto it = e.find(key);
    if (it == e.end()) Fail("policy {}: no entry '{}' (not a policy checkpoint?)", file, key);
    return it->second;
  };
  const int64_t format = get("format").ToInt64s().at(0);
  if (format != kPolicyFormat) {
    Fail("policy {}: format {}, expected {}", file, format, kPolicyFormat);
  }
  MlpPolicy p;
  p.set_ = ParseObservationSet(get("observation").ToStrings().at(0), file);
  for (int64_t h : get("hidden").ToInt64s()) p.hidden_.push_back(static_cast<int>(h));
  const std::vector<std::string> joint_names = get("joint_names").ToStrings();
  const std::vector<std::string> g1(robot::kJointNames.begin(), robot::kJointNames.end());
  if (joint_names != g1) Fail("policy {}: joint_names are not the G1's 29 joints in order", file);
  auto joint_vector = [&](const std::string& key) {
    const std::vector<double> v = get(key).ToDoubles();
    if (static_cast<int>(v.size()) != sim::kNumJoints) {
      Fail("policy {}: '{}' has {} values, expected {}", file, key, v.size(), sim::kNumJoints);
    }
    sim::JointVector out;
    for (int j = 0; j < sim::kNumJoints; ++j) out[j] = v[static_cast<size_t>(j)];
    return out;
  };
  p.default_q_ = joint_vector("default_q");
  p.action_scale_ = joint_vector("action_scale");
  p.kp_ = joint_vector("kp");
  p.kd_ = joint_vector("kd");
  const int n = p.observation_size();
  auto floats = [&](const std::string& key, int64_t rows, int64_t cols) {
    const NpyArray& a = get(key);
    const std::vector<int64_t> want =
        cols < 0 ? std::vector<int64_t>{rows} : std::vector<int64_t>{rows, cols};
    if (a.shape != want) {
      Fail("policy {}: '{}' has shape {}, expected ({}{})", file, key, a.ShapeString(), rows,
           cols < 0 ? std::string(",") : fmt::format(", {}", cols));
    }
    return a.ToFloats();
  };
  const std::vector<float> mean = floats("obs_mean", n, -1), var = floats("obs_var", n, -1);
  p.normalizer_.mean = Eigen::Map<const Eigen::VectorXf>(mean.data(), n);
  p.normalizer_.var = Eigen::Map<const Eigen::VectorXf>(var.data(), n);
  p.normalizer_.count = get("obs_count").ToDoubles().at(0);
  int in = n;
  std::vector<int> outs = p.hidden_;
  outs.push_back(sim::kNumJoints);
  for (size_t l = 0; l < outs.size(); ++l) {
    DenseLayer layer;
    const std::vector<float> w = floats(fmt::format("W{}", l), outs[l], in);
    const std::vector<float> b = floats(fmt::format("b{}", l), outs[l], -1);
    layer.weight = Eigen::Map<const MatrixXf>(w.data(), outs[l], in);
    layer.bias = Eigen::Map<const Eigen::VectorXf>(b.data(), outs[l]);
    p.layers_.push_back(std::move(layer));
    in = outs[l];
  }
  p.stage = get("stage").ToStrings().at(0);
  p.iterations = get("iterations").ToInt64s().at(0);
  return p;
}

}  // namespace dart::policy
