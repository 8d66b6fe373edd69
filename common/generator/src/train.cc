// Training of the diffusion model: windows of the clips and their conditions, normalisation
// statistics, per-token noise levels with structured partial unmasking, the denoising loss, AdamW
// and the EMA; the batch in shards on CPU threads (dart/generator/cpu_shards.h).
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <random>

#include "dart/core/error.h"
#include "dart/generator/cpu_shards.h"
#include "dart/generator/generator.h"
#include "dart/motion/mirror.h"
#include "generator_impl.h"
#include "light_prefix.h"

namespace dart::generator {

namespace {

constexpr double kStdFloor = 1e-2;

// Each parameter's gradient += the shards' gradients (in shard order; a shard that did not use
// a parameter has none).
void AddShardGradients(const std::vector<torch::Tensor>& params,
                       const std::vector<std::vector<torch::Tensor>>& shard_grads) {
  torch::NoGradGuard guard;
  for (size_t p = 0; p < params.size(); ++p) {
    torch::Tensor sum;
    for (const std::vector<torch::Tensor>& grads : shard_grads) {
      if (!grads[p].defined()) continue;
      sum = sum.defined() ? sum + grads[p] : grads[p];
    }
    if (!sum.defined()) continue;
    torch::Tensor& grad = params[p].mutable_grad();
    if (grad.defined()) {
      grad.add_(sum);
    } else {
      grad = sum.clone();  // its own storage (a shard's gradient may be a view), as backward's
    }
  }
}

}  // namespace

TrainReport Generator::Train(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                             const std::function<void(int, double)>& on_step) {
  Impl& m = *impl_;
  if (task.name() != m.task) Fail("generator: trained for task {}, not {}", m.task, task.name());
  if (clips.empty()) Fail("generator: no training clips");
  const motion::WindowSpec spec = m.options.TrainWindows();
  const int rows = spec.rows(), dim = m.codec.layout().dim(), h = m.options.history;

  // Windows and their conditions; each clip is labelled with the goal it achieves.
  std::vector<motion::RowMatrix> feats;
  std::vector<Eigen::VectorXd> conds;
  std::vector<motion::Clip> starts;
  std::vector<motion::Clip> lights;
  m.longest_clip = 0;
  for (const motion::Clip& clip : clips) {
    m.longest_clip = std::max(m.longest_clip, clip.frames());
    lights.push_back(LightPrefix(clip, clip.frames()));
    if (m.options.train.mirror) lights.push_back(motion::MirrorClip(lights.back()));
  }
  for (size_t i = 0; i < lights.size(); ++i) {
    const motion::Clip& light = lights[i];
    if (m.codec.layout().with_object() && !light.has_object()) {
      Fail("generator: training clip {} has no object, but task {} needs one", i, m.task);
    }
    const Eigen::VectorXd goal = task.AchievedGoal(light);
    for (const motion::Window& w : motion::SegmentClip(light, m.codec, spec)) {
      feats.push_back(w.features);
      conds.push_back(WindowCondition(task, goal, light, w.anchor_frame, m.options.remaining_goal));
    }
    starts.push_back(motion::SliceFrames(light, 0, 1));
  }
  const int n = static_cast<int>(feats.size());
  if (!m.has_stats) {
    Eigen::VectorXd s1 = Eigen::VectorXd::Zero(dim), s2 = Eigen::VectorXd::Zero(dim);
    for (const auto& f : feats) {
      s1 += f.colwise().sum().transpose();
      s2 += f.array().square().matrix().colwise().sum().transpose();
    }
    const double count = static_cast<double>(n) * rows;
    m.mean = s1 / count;
    m.std =
        (s2 / count - m.mean.cwiseProduct(m.mean)).cwiseMax(0.0).cwiseSqrt().cwiseMax(kStdFloor);
    const int cd = m.CondDim();
    Eigen::VectorXd c1 = Eigen::VectorXd::Zero(cd), c2 = Eigen::VectorXd::Zero(cd);
    for (const auto& c : conds) {
      c1 += c;
      c2 += c.cwiseProduct(c);
    }
    m.cond_mean = c1 / n;
    m.cond_std = (c2 / n - m.cond_mean.cwiseProduct(m.cond_mean))
                     .cwiseMax(0.0)
                     .cwiseSqrt()
                     .cwiseMax(kStdFloor);
    m.has_stats = true;
    m.starts = starts;
  }
  std::vector<torch::Tensor> xs, cs;
  for (int i = 0; i < n; ++i) {
    xs.push_back(m.NormFeatures(feats[i]));
    cs.push_back(m.NormCond(conds[i]));
  }
  const torch::Tensor data = torch::stack(xs).to(m.device);  // [N, R, D]
  const torch::Tensor data_cond = torch::stack(cs).to(m.device);

  const TrainOptions& to = m.options.train;
  std::mt19937_64 rng(static_cast<uint64_t>(to.seed) * 7919 + static_cast<uint64_t>(m.steps));
  torch::manual_seed(static_cast<uint64_t>(to.seed) + static_cast<uint64_t>(m.steps));
  std::uniform_int_distribution<int> pick(0, n - 1);
  const int b = to.batch, groups = m.tokens.groups;
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  torch::Tensor loss_mask = torch::zeros({1, rows, 1});
  loss_mask.narrow(1, h, rows - h).fill_(1.0);
  loss_mask = loss_mask.to(m.device);
  // Per-dimension weights of the loss (train.loss_weights by feature group, 1 elsewhere).
  torch::Tensor dim_weight = torch::ones({1, 1, dim});
  for (const motion::GroupSpan& span : m.codec.layout().groups()) {
    const auto it = to.loss_weights.find(std::string(span.name));
    if (it != to.loss_weights.end()) dim_weight.narrow(2, span.offset, span.size).fill_(it->second);
  }
  const double weight_sum = dim_weight.sum().item<double>();
  if (weight_sum <= 0.0) Fail("generator: train.loss_weights leave every dimension at weight 0");
  dim_weight = dim_weight.to(m.device);

  const double loss_denominator = loss_mask.sum().item<double>() * b * weight_sum;
  // The batch in shards on CPU threads, each shard's gradient by its own backward pass, summed in
  // shard order (so a run does not depend on which thread finishes first).
  std::optional<SingleThreadedMath> single;
  if (!m.device.is_cuda()) single.emplace();
  const CpuShards shards(m.Threads(), b);
  const std::vector<torch::Tensor> params = m.model->parameters();
  std::vector<torch::Tensor> shard_loss(static_cast<size_t>(shards.count()));
  std::vector<std::vector<torch::Tensor>> shard_grads(static_cast<size_t>(shards.count()));

  TrainReport report;
  report.windows = n;
  const auto t0 = std::chrono::steady_clock::now();
  double acc = 0.0;
  int acc_n = 0;
  m.model->train();
  for (int s = 0; s < to.steps; ++s) {
    std::vector<int64_t> idx(b), main(b);
    std::vector<int64_t> levels(static_cast<size_t>(b) * rows * groups);
    std::vector<uint8_t> drop(b);
    for (int j = 0; j < b; ++j) {
      idx[j] = pick(rng);
      const NoisePlan plan =
          SampleNoisePlan(m.tokens, h, m.options.diffusion.train_steps, m.options.diffusion, rng);
      main[j] = plan.main_level;
      drop[j] = plan.drop_goal ? 1 : 0;
      for (int r = 0; r < rows; ++r) {
        for (int g = 0; g < groups; ++g) {
          levels[(static_cast<size_t>(j) * rows + r) * groups + g] = plan.level(r, g);
        }
      }
    }
    const torch::Tensor ti = torch::tensor(idx, i64).to(m.device);
    const torch::Tensor level = torch::tensor(levels, i64).view({b, rows, groups}).to(m.device);
    const torch::Tensor tmain = torch::tensor(main, i64).to(m.device);
    const torch::Tensor tdrop =
        torch::from_blob(drop.data(), {b}, torch::kUInt8).to(torch::kBool).to(m.device);
    const torch::Tensor x0 = data.index_select(0, ti);
    const torch::Tensor cond = data_cond.index_select(0, ti);
    const torch::Tensor ab = m.AlphaOfLevels(level);
    const torch::Tensor xt = torch::sqrt(ab) * x0 + torch::sqrt(1 - ab) * torch::randn_like(x0);
    shards.Run([&](int k) {
      const auto part = [&](const torch::Tensor& t) {
        return t.narrow(0, shards.begin(k), shards.size(k));
      };
      const torch::Tensor pred =
          m.model->forward(part(xt), part(level), part(tmain), part(cond), part(tdrop));
      const auto i = static_cast<size_t>(k);
      shard_loss[i] =
          ((pred - part(x0)).square() * loss_mask * dim_weight).sum() / loss_denominator;
      shard_grads[i] = torch::autograd::grad({shard_loss[i]}, params, {}, false, false, true);
    });
    const double lr = ScheduledLr(to, s);
    for (auto& group : m.optimizer->param_groups()) {
      static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    }
    m.optimizer->zero_grad();
    torch::Tensor loss = shard_loss[0].detach();
    for (size_t i = 1; i < shard_loss.size(); ++i) loss = loss + shard_loss[i].detach();
    AddShardGradients(params, shard_grads);
    torch::nn::utils::clip_grad_norm_(m.model->parameters(), 1.0);
    m.optimizer->step();
    {
      torch::NoGradGuard guard;
      auto src = m.model->named_parameters();
      for (auto& item : m.ema->named_parameters()) {
        item.value().mul_(to.ema).add_(src[item.key()], 1.0 - to.ema);
      }
    }
    ++m.steps;
    const double l = loss.item<double>();
    acc += l;
    ++acc_n;
    report.tokens += static_cast<int64_t>(b) * rows * groups;
    if (acc_n == to.log_every || s + 1 == to.steps) {
      report.loss_steps.push_back(m.steps);
      report.losses.push_back(acc / acc_n);
      acc = 0.0;
      acc_n = 0;
    }
    if (on_step) on_step(s + 1, l);
  }
  m.model->eval();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!report.losses.empty()) {
    report.first_loss = report.losses.front();
    report.last_loss = report.losses.back();
  }
  return report;
}

}  // namespace dart::generator
