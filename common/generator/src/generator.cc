// The diffusion model around the denoiser: options and accessors, DDIM sampling with history
// inpainting and CFG, autoregressive stitching (training: train.cc; the checkpoint:
// checkpoint.cc; the state: generator_impl.h).
#include "dart/generator/generator.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "dart/core/error.h"
#include "dart/generator/cpu_shards.h"
#include "dart/motion/smooth.h"
#include "dit.h"
#include "generator_impl.h"
#include "light_prefix.h"

namespace dart::generator {

Generator::Generator(GeneratorOptions options, motion::FrameFeatures codec,
                     const tasks::Task& task) {
  if (codec.layout().with_object() != task.has_box()) {
    Fail("generator: task {} {} a box, but the feature layout {} object groups", task.name(),
         task.has_box() ? "has" : "has no", codec.layout().with_object() ? "has" : "lacks");
  }
  impl_ = std::make_unique<Impl>(std::move(options), std::move(codec), task.name(), task.dims());
}
Generator::Generator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Generator::~Generator() = default;
Generator::Generator(Generator&&) noexcept = default;
Generator& Generator::operator=(Generator&&) noexcept = default;

const GeneratorOptions& Generator::options() const { return impl_->options; }
const motion::FrameFeatures& Generator::codec() const { return impl_->codec; }
const std::string& Generator::task_name() const { return impl_->task; }
int Generator::goal_dims() const { return impl_->goal_dims; }
std::string Generator::device() const { return impl_->device.is_cuda() ? "cuda" : "cpu"; }
int Generator::trained_steps() const { return impl_->steps; }
void Generator::SetSampleOptions(const SampleOptions& sample) { impl_->options.sample = sample; }
void Generator::SetSamplingOptions(const GeneratorOptions& options) {
  GeneratorOptions o = impl_->options;
  o.sample = options.sample;
  o.diffusion.guidance = options.diffusion.guidance;
  o.diffusion.ddim_steps = options.diffusion.ddim_steps;
  o.threads = options.threads;
  o.Validate();
  impl_->options = o;
}
bool Generator::IsSamplingOverride(const std::string& override_text) {
  return override_text.rfind("sample.", 0) == 0 ||
         override_text.rfind("diffusion.guidance=", 0) == 0 ||
         override_text.rfind("diffusion.ddim_steps=", 0) == 0 ||
         override_text.rfind("threads=", 0) == 0;
}
void Generator::SetTrainSteps(int steps) {
  if (steps < 0) Fail("generator: training steps must be >= 0, got {}", steps);
  impl_->options.train.steps = steps;
}
Eigen::VectorXd Generator::feature_mean() const { return impl_->mean; }
Eigen::VectorXd Generator::feature_std() const { return impl_->std; }
const std::vector<motion::Clip>& Generator::start_frames() const { return impl_->starts; }

int Generator::longest_training_clip() const { return impl_->longest_clip; }

int Generator::FrameLimit() const {
  const SampleOptions& so = impl_->options.sample;
  if (so.length_factor <= 0.0 || impl_->longest_clip <= 0) return so.max_frames;
  return std::clamp(static_cast<int>(std::lround(so.length_factor * impl_->longest_clip)), 2,
                    so.max_frames);
}

int64_t Generator::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->model->parameters()) n += p.numel();
  return n;
}

double Generator::ForwardFlopsPerWindow() const {
  const Impl& m = *impl_;
  const ModelOptions& mo = m.options.model;
  const double w = mo.width, hidden = std::max(1L, std::lround(mo.width * mo.mlp_ratio));
  const double rows = m.tokens.rows;
  const bool dual = mo.architecture == Architecture::kDual;
  const double ng = dual ? m.tokens.GlobalTokens() : rows * m.tokens.groups;
  const double nl = dual ? m.tokens.LocalTokens() : 0.0;
  const double block = 4 * w * w + 2 * w * hidden;  // q k v o + MLP, per token
  double macs = 0.0;
  // Embeddings and output heads: group in/out maps, level MLP.
  for (const motion::GroupSpan& g : m.codec.layout().groups()) macs += rows * 2 * g.size * w;
  macs += (ng + nl) * 2 * w * w;
  const int global_layers = dual ? mo.global_layers : mo.flat_layers;
  macs += global_layers * (ng * block + 2 * ng * ng * w);
  if (dual) {
    // self-attention + MLP, cross-attention q/o on local tokens, k/v on global tokens.
    macs += mo.local_layers *
            (nl * block + 2 * nl * nl * w + 2 * nl * w * w + 2 * ng * w * w + 2 * nl * ng * w);
  }
  return 2.0 * macs;
}

motion::RowMatrix Generator::SampleWindow(const motion::RowMatrix& history,
                                          const Eigen::VectorXd& condition, uint64_t seed,
                                          std::optional<double> guidance,
                                          bool unconditional) const {
  return SampleWindows({history}, {condition}, {seed}, guidance, unconditional).front();
}

std::vector<motion::RowMatrix> Generator::SampleWindows(
    const std::vector<motion::RowMatrix>& histories, const std::vector<Eigen::VectorXd>& conditions,
    const std::vector<uint64_t>& seeds, std::optional<double> guidance, bool unconditional) const {
  Impl& m = *impl_;
  const int h = m.options.history, rows = m.tokens.rows, dim = m.codec.layout().dim();
  const auto n = static_cast<int64_t>(histories.size());
  if (n == 0) return {};
  if (conditions.size() != histories.size() || seeds.size() != histories.size()) {
    Fail(
        "generator: SampleWindows needs one condition and one seed per history ({} histories, "
        "{} conditions, {} seeds)",
        histories.size(), conditions.size(), seeds.size());
  }
  for (size_t b = 0; b < histories.size(); ++b) {
    if (histories[b].rows() != h || histories[b].cols() != dim) {
      Fail("generator: history must be [{}, {}] features, got [{}, {}] (window {})", h, dim,
           histories[b].rows(), histories[b].cols(), b);
    }
  }
  // The denoiser's batches in shards on CPU threads (Impl::ShardedForward).
  std::optional<SingleThreadedMath> single;
  if (!m.device.is_cuda()) single.emplace();
  const auto chunk = static_cast<size_t>(m.options.sample.max_batch);
  if (histories.size() > chunk) {
    // In runs of max_batch windows (each window's sample depends only on its own inputs).
    std::vector<motion::RowMatrix> out;
    out.reserve(histories.size());
    for (size_t first = 0; first < histories.size(); first += chunk) {
      const size_t last = std::min(histories.size(), first + chunk);
      const auto part = [&](const auto& v) {
        return std::vector<typename std::decay_t<decltype(v)>::value_type>(
            v.begin() + static_cast<std::ptrdiff_t>(first),
            v.begin() + static_cast<std::ptrdiff_t>(last));
      };
      for (motion::RowMatrix& o :
           SampleWindows(part(histories), part(conditions), part(seeds), guidance, unconditional)) {
        out.push_back(std::move(o));
      }
    }
    return out;
  }
  torch::NoGradGuard guard;
  const double w = guidance.value_or(m.options.diffusion.guidance);
  std::vector<torch::Tensor> hs, cs;
  // The initial noise of each window comes from its own seed (std::mt19937_64): a window's
  // sample does not depend on the others in the batch.
  std::vector<float> noise(static_cast<size_t>(n) * (rows - h) * dim);
  for (int64_t b = 0; b < n; ++b) {
    hs.push_back(m.NormFeatures(histories[static_cast<size_t>(b)]));
    cs.push_back(m.NormCond(conditions[static_cast<size_t>(b)]));
    std::mt19937_64 rng(seeds[static_cast<size_t>(b)]);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    float* v = noise.data() + static_cast<size_t>(b) * (rows - h) * dim;
    for (int i = 0; i < (rows - h) * dim; ++i) v[i] = normal(rng);
  }
  const torch::Tensor hist = torch::stack(hs).to(m.device);
  torch::Tensor x = torch::cat(
      {hist, torch::from_blob(noise.data(), {n, rows - h, dim}, torch::kFloat32).to(m.device)}, 1);
  const torch::Tensor cond = torch::stack(cs).to(m.device);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64).device(m.device);
  const std::vector<int> ks =
      DdimLevels(m.options.diffusion.train_steps, m.options.diffusion.ddim_steps);
  for (size_t i = 0; i + 1 < ks.size(); ++i) {
    torch::Tensor level = torch::full({n, rows, m.tokens.groups}, ks[i], i64);
    level.narrow(1, 0, h).zero_();
    const torch::Tensor main = torch::full({n}, ks[i], i64);
    const torch::Tensor x0 = m.GuidedX0(x, level, main, cond, w, unconditional);
    const double a = m.alpha_bar[ks[i]], an = m.alpha_bar[ks[i + 1]];
    const torch::Tensor eps = (x - std::sqrt(a) * x0) / std::sqrt(std::max(1.0 - a, 1e-12));
    x = std::sqrt(an) * x0 + std::sqrt(1.0 - an) * eps;
    x.narrow(1, 0, h).copy_(hist);  // inpainting: the history is given at every step
  }
  const torch::Tensor x_cpu = x.to(torch::kCPU);
  std::vector<motion::RowMatrix> out;
  out.reserve(histories.size());
  for (int64_t b = 0; b < n; ++b) {
    motion::RowMatrix o = ToRowMatrix(x_cpu[b]);
    for (int r = 0; r < rows; ++r) {
      o.row(r) = o.row(r).cwiseProduct(m.std.transpose()) + m.mean.transpose();
    }
    o.topRows(h) = histories[static_cast<size_t>(b)];  // exactly the given history
    out.push_back(std::move(o));
  }
  return out;
}

Eigen::MatrixXf Generator::Denoise(const Eigen::MatrixXf& noisy, const Eigen::MatrixXi& level,
                                   const Eigen::VectorXd& condition, bool drop_goal,
                                   bool ema) const {
  Impl& m = *impl_;
  const int rows = m.tokens.rows, dim = m.codec.layout().dim(), groups = m.tokens.groups;
  if (noisy.rows() != rows || noisy.cols() != dim || level.rows() != rows ||
      level.cols() != groups) {
    Fail("generator: Denoise wants [{}, {}] features and [{}, {}] levels", rows, dim, rows, groups);
  }
  torch::NoGradGuard guard;
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> xr = noisy;
  const Eigen::Matrix<int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> lr =
      level.cast<int64_t>();
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(xr.data()), {1, rows, dim}, torch::kFloat32)
          .clone()
          .to(m.device);
  const torch::Tensor lv =
      torch::from_blob(const_cast<int64_t*>(lr.data()), {1, rows, groups}, torch::kInt64)
          .clone()
          .to(m.device);
  const torch::Tensor main = std::get<0>(lv.view({1, -1}).max(1));
  const torch::Tensor drop =
      torch::full({1}, drop_goal, torch::TensorOptions().dtype(torch::kBool).device(m.device));
  Denoiser& net = ema ? m.ema : m.model;
  const bool was_training = net->is_training();
  net->eval();
  const torch::Tensor out =
      net->forward(x, lv, main, m.NormCond(condition).unsqueeze(0).to(m.device), drop)
          .squeeze(0)
          .to(torch::kCPU)
          .contiguous();
  if (was_training) net->train();
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> res =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          out.data_ptr<float>(), rows, dim);
  return res;
}

Eigen::MatrixXd Generator::GroupCrossAttention(const motion::RowMatrix& window,
                                               const Eigen::VectorXd& condition) const {
  Impl& m = *impl_;
  if (m.options.model.architecture != Architecture::kDual) {
    Fail("generator: cross-attention exists only in the dual-branch model");
  }
  const int rows = m.tokens.rows;
  if (window.rows() != rows || window.cols() != m.codec.layout().dim()) {
    Fail("generator: the window must be [{}, {}] features", rows, m.codec.layout().dim());
  }
  torch::NoGradGuard guard;
  const torch::Tensor x = m.NormFeatures(window).unsqueeze(0).to(m.device);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64).device(m.device);
  const torch::Tensor level = torch::zeros({1, rows, m.tokens.groups}, i64);
  std::vector<torch::Tensor> weights;
  m.ema->forward(x, level, torch::zeros({1}, i64), m.NormCond(condition).unsqueeze(0).to(m.device),
                 torch::zeros({1}, torch::TensorOptions().dtype(torch::kBool).device(m.device)),
                 &weights);
  const int nl = static_cast<int>(m.tokens.local_groups.size());
  const int ng = static_cast<int>(m.tokens.global_groups.size());
  // [layers, 1, R * nl, R * ng] -> mean over layers -> [R, nl, R, ng] -> mean over query frames,
  // sum over key frames.
  const torch::Tensor avg = torch::stack(weights).mean(0).squeeze(0).view({rows, nl, rows, ng});
  const torch::Tensor groups = avg.sum(2).mean(0).to(torch::kCPU, torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      groups.data_ptr<double>(), nl, ng);
}

motion::Clip Generator::Generate(const tasks::Task& task, const Eigen::VectorXd& goal,
                                 const motion::Clip& start, uint64_t seed,
                                 std::optional<double> guidance) const {
  return GenerateBatch(task, {goal}, {start}, {seed}, guidance).front();
}

std::vector<motion::Clip> Generator::GenerateBatch(const tasks::Task& task,
                                                   const std::vector<Eigen::VectorXd>& goals,
                                                   const std::vector<motion::Clip>& starts,
                                                   const std::vector<uint64_t>& seeds,
                                                   std::optional<double> guidance) const {
  Impl& m = *impl_;
  if (task.name() != m.task) Fail("generator: trained for task {}, not {}", m.task, task.name());
  if (starts.size() != goals.size() || seeds.size() != goals.size()) {
    Fail(
        "generator: GenerateBatch needs one start clip and one seed per goal ({} goals, {} "
        "starts, {} seeds)",
        goals.size(), starts.size(), seeds.size());
  }
  const bool with_object = m.codec.layout().with_object();
  const int h = m.options.history;
  const size_t n = goals.size();
  const int max_frames = FrameLimit();
  std::vector<motion::Clip> outs(n);
  std::vector<int> prefix(n), segments(n, 0);
  std::vector<bool> done(n, false);
  for (size_t b = 0; b < n; ++b) {
    const motion::Clip& start = starts[b];
    if (start.frames() < 1) Fail("generator: start clip {} has no frames", b);
    if (with_object && !start.has_object()) {
      Fail("generator: task {} needs start clips with the object pose (start {} has none)", m.task,
           b);
    }
    if (goals[b].size() != m.goal_dims) {
      Fail("generator: goal {} has {} values, but task {} has {} goal dims", b, goals[b].size(),
           m.task, m.goal_dims);
    }
    motion::Clip& out = outs[b];
    out = LightPrefix(start, start.frames());
    if (!with_object) {
      out.object_pos.resize(0, 3);
      out.object_quat.resize(0, 4);
    }
    out.contacts.resize(out.frames(), 0);
    out.contact_names.clear();
    prefix[b] = out.frames();
  }
  // Every unfinished clip gets its next segment from one batched DDIM run.
  while (true) {
    std::vector<size_t> active;
    std::vector<motion::RowMatrix> histories;
    std::vector<Eigen::VectorXd> conds;
    std::vector<uint64_t> window_seeds;
    std::vector<motion::AnchorPose> anchors;
    for (size_t b = 0; b < n; ++b) {
      if (done[b]) continue;
      const motion::Clip& out = outs[b];
      const int last = out.frames() - 1;
      std::vector<int> frames(h);
      for (int i = 0; i < h; ++i) frames[i] = std::max(0, last - (h - 1) + i);
      anchors.push_back(motion::AnchorAt(out, last));
      histories.push_back(m.codec.Encode(out, frames, anchors.back(), h - 1));
      conds.push_back(WindowCondition(task, goals[b], out, last, m.options.remaining_goal));
      window_seeds.push_back(seeds[b] * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(segments[b]));
      active.push_back(b);
    }
    if (active.empty()) break;
    const std::vector<motion::RowMatrix> windows =
        SampleWindows(histories, conds, window_seeds, guidance);
    for (size_t a = 0; a < active.size(); ++a) {
      const size_t b = active[a];
      motion::Clip& out = outs[b];
      const motion::Clip decoded = m.codec.Decode(windows[a], anchors[a], out.fps, with_object);
      const int add = std::min(m.options.horizon, max_frames - out.frames());
      const int t0 = out.frames();
      const int total = t0 + add;
      out.root_pos.conservativeResize(total, 3);
      out.root_quat.conservativeResize(total, 4);
      out.joint_pos.conservativeResize(total, Eigen::NoChange);
      if (with_object) {
        out.object_pos.conservativeResize(total, 3);
        out.object_quat.conservativeResize(total, 4);
      }
      for (int i = 0; i < add; ++i) {
        const int r = h + i, t = t0 + i;
        out.root_pos.row(t) = decoded.root_pos.row(r);
        out.root_quat.row(t) = decoded.root_quat.row(r);
        if (out.root_quat.row(t).dot(out.root_quat.row(t - 1)) < 0) out.root_quat.row(t) *= -1.0;
        out.joint_pos.row(t) = decoded.joint_pos.row(r);
        if (with_object) {
          out.object_pos.row(t) = decoded.object_pos.row(r);
          out.object_quat.row(t) = decoded.object_quat.row(r);
          if (out.object_quat.row(t).dot(out.object_quat.row(t - 1)) < 0) {
            out.object_quat.row(t) *= -1.0;
          }
        }
      }
      out.contacts.resize(total, 0);
      ++segments[b];
      const SampleOptions& so = m.options.sample;
      const int rest_end = so.stop == StopRule::kRest ? ObjectRestEnd(out, so) : 0;
      if (rest_end > 0) {
        // Cut at the end of the object's rest (the set-down).
        out.root_pos.conservativeResize(rest_end, 3);
        out.root_quat.conservativeResize(rest_end, 4);
        out.joint_pos.conservativeResize(rest_end, Eigen::NoChange);
        out.object_pos.conservativeResize(rest_end, 3);
        out.object_quat.conservativeResize(rest_end, 4);
        out.contacts.resize(rest_end, 0);
        done[b] = true;
      } else if (out.frames() >= max_frames || add <= 0) {
        done[b] = true;
      } else if (so.stop == StopRule::kGoal && segments[b] >= so.min_segments) {
        const Eigen::VectorXd achieved = task.AchievedGoal(out);
        if ((achieved - goals[b]).norm() <= m.options.sample.goal_tolerance) done[b] = true;
      }
    }
  }
  for (size_t b = 0; b < n; ++b) {
    motion::Clip& out = outs[b];
    if (m.options.sample.smooth_sigma > 0.0) {
      out = motion::SmoothClip(out, m.options.sample.smooth_sigma);
      out.metadata["generator_smooth_sigma"] = fmt::format("{}", m.options.sample.smooth_sigma);
    }
    out.metadata["task"] = m.task;
    std::string g;
    for (int i = 0; i < goals[b].size(); ++i) g += fmt::format("{}{}", i ? "," : "", goals[b](i));
    out.metadata["goal"] = g;
    out.metadata["generator"] =
        m.options.model.architecture == Architecture::kDual ? "dual_dit" : "flat_dit";
    out.metadata["generator_seed"] = std::to_string(seeds[b]);
    out.metadata["generator_segments"] = std::to_string(segments[b]);
    out.metadata["generator_start_frames"] = std::to_string(prefix[b]);
    out.metadata["source"] = "dart generate";
  }
  return outs;
}

double MeasureMatmulGflops(int size, double seconds, const std::string& device_name) {
  if (size < 1) Fail("matmul benchmark: size must be >= 1, got {}", size);
  const torch::Device device = PickDevice(device_name);
  torch::NoGradGuard guard;
  const torch::Tensor a = torch::randn({size, size}).to(device);
  const torch::Tensor b = torch::randn({size, size}).to(device);
  torch::Tensor c = torch::matmul(a, b);  // warm-up
  auto sync = [&] {
    if (device.is_cuda()) c.cpu();
  };
  sync();
  int64_t count = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds || count == 0) {
    for (int i = 0; i < 4; ++i) c = torch::matmul(a, b);
    count += 4;
    sync();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return 2.0 * size * size * static_cast<double>(size) * static_cast<double>(count) / elapsed / 1e9;
}

}  // namespace dart::generator
