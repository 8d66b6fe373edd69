// Internal to dart_generator: the Generator's state (Generator::Impl) and the tensor helpers that
// generator.cc (training, sampling) and checkpoint.cc (Save, Load) share.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "dart/core/error.h"
#include "dart/generator/cpu_shards.h"
#include "dart/generator/generator.h"
#include "dit.h"

namespace dart::generator {

inline torch::Device PickDevice(const std::string& name) {
  if (name == "cuda" || name == "auto") {
    if (torch::cuda::is_available()) return torch::Device(torch::kCUDA, 0);
    if (name == "cuda") {
      Fail("generator: device 'cuda' asked for, but this libtorch has no CUDA device (use cpu)");
    }
  }
  return torch::Device(torch::kCPU);
}

inline torch::Tensor ToTensor(const Eigen::VectorXd& v) {
  return torch::from_blob(const_cast<double*>(v.data()), {v.size()}, torch::kFloat64).clone();
}
inline Eigen::VectorXd ToVector(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kCPU, torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.numel());
}
inline torch::Tensor ToTensor(const motion::RowMatrix& m) {
  return torch::from_blob(const_cast<double*>(m.data()), {m.rows(), m.cols()}, torch::kFloat64)
      .clone();
}
inline motion::RowMatrix ToRowMatrix(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kCPU, torch::kFloat64).contiguous();
  return Eigen::Map<const motion::RowMatrix>(c.data_ptr<double>(), c.size(0), c.size(1));
}

inline void CopyParameters(torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard guard;
  auto src = from.named_parameters();
  auto dst = to.named_parameters();
  for (auto& item : dst) item.value().copy_(src[item.key()]);
  auto bsrc = from.named_buffers();
  for (auto& item : to.named_buffers()) item.value().copy_(bsrc[item.key()]);
}

struct Generator::Impl {
  GeneratorOptions options;
  motion::FrameFeatures codec;
  std::string task;
  int goal_dims = 0;
  TokenLayout tokens;
  torch::Device device{torch::kCPU};
  Denoiser model{nullptr};
  Denoiser ema{nullptr};
  std::unique_ptr<torch::optim::AdamW> optimizer;
  Eigen::VectorXd mean, std, cond_mean, cond_std;
  bool has_stats = false;
  int steps = 0;
  std::vector<motion::Clip> starts;
  int longest_clip = 0;  // frames of the longest clip of the last Train call (sample.length_factor)
  std::vector<double> alpha_bar;
  torch::Tensor alpha_table;   // [T + 1] float on device
  torch::Tensor group_of_dim;  // [D] int64 on device

  Impl(GeneratorOptions o, motion::FrameFeatures c, std::string task_name, int dims)
      : options(std::move(o)),
        codec(std::move(c)),
        task(std::move(task_name)),
        goal_dims(dims),
        tokens(codec.layout(), options.history + options.horizon) {
    options.Validate();
    device = PickDevice(options.device);
    const int d = codec.layout().dim();
    mean = Eigen::VectorXd::Zero(d);
    std = Eigen::VectorXd::Ones(d);
    cond_mean = Eigen::VectorXd::Zero(CondDim());
    cond_std = Eigen::VectorXd::Ones(CondDim());
    DenoiserConfig cfg;
    cfg.model = options.model;
    cfg.rows = tokens.rows;
    cfg.history = options.history;
    cfg.dim = d;
    cfg.cond_dim = CondDim();
    for (const motion::GroupSpan& g : codec.layout().groups()) {
      cfg.group_offsets.push_back(g.offset);
      cfg.group_sizes.push_back(g.size);
    }
    cfg.global_groups = tokens.global_groups;
    cfg.local_groups = tokens.local_groups;
    torch::manual_seed(static_cast<uint64_t>(options.train.seed));
    model = Denoiser(cfg);
    ema = Denoiser(cfg);
    CopyParameters(*model, *ema);
    model->to(device);
    ema->to(device);
    ema->eval();
    for (auto& p : ema->parameters()) p.set_requires_grad(false);
    optimizer = std::make_unique<torch::optim::AdamW>(
        model->parameters(),
        torch::optim::AdamWOptions(options.train.lr).weight_decay(options.train.weight_decay));
    alpha_bar = CosineAlphaBar(options.diffusion.train_steps);
    alpha_table = torch::tensor(alpha_bar, torch::kFloat64).to(torch::kFloat32).to(device);
    std::vector<int64_t> god(tokens.group_of_dim.begin(), tokens.group_of_dim.end());
    group_of_dim = torch::tensor(god, torch::kInt64).to(device);
  }

  int CondDim() const { return 2 * goal_dims + 4 + (options.remaining_goal ? 2 : 0); }

  torch::Tensor NormFeatures(const motion::RowMatrix& raw) const {
    motion::RowMatrix n = raw;
    for (int r = 0; r < n.rows(); ++r) {
      n.row(r) = (raw.row(r) - mean.transpose()).cwiseQuotient(std.transpose());
    }
    return ToTensor(n).to(torch::kFloat32);
  }
  torch::Tensor NormCond(const Eigen::VectorXd& c) const {
    if (c.size() != CondDim()) {
      Fail(
          "generator: condition has {} values, the model expects {} (2 x goal dims + 4, + 2 "
          "with window.remaining_goal)",
          c.size(), CondDim());
    }
    return ToTensor(Eigen::VectorXd((c - cond_mean).cwiseQuotient(cond_std))).to(torch::kFloat32);
  }

  // Per-dimension alpha_bar of per-token levels [B, R, G].
  torch::Tensor AlphaOfLevels(const torch::Tensor& level) const {
    const torch::Tensor per_dim = level.index_select(2, group_of_dim);  // [B, R, D]
    return alpha_table.index_select(0, per_dim.flatten()).view(per_dim.sizes());
  }

  // Threads of the batch's shards (options.threads; one on a GPU).
  int Threads() const { return device.is_cuda() ? 1 : ResolveThreads(options.threads); }

  // net's forward over the batch in shards on Threads() threads (in the caller's autograd
  // mode), concatenated.
  torch::Tensor ShardedForward(DenoiserImpl& net, const torch::Tensor& x,
                               const torch::Tensor& level, const torch::Tensor& main,
                               const torch::Tensor& cond, const torch::Tensor& drop) const {
    const CpuShards shards(Threads(), x.size(0));
    if (shards.count() == 1) return net.forward(x, level, main, cond, drop);
    std::vector<torch::Tensor> parts(static_cast<size_t>(shards.count()));
    shards.Run([&](int s) {
      const auto part = [&](const torch::Tensor& t) {
        return t.narrow(0, shards.begin(s), shards.size(s));
      };
      parts[static_cast<size_t>(s)] =
          net.forward(part(x), part(level), part(main), part(cond), part(drop));
    });
    return torch::cat(parts, 0);
  }

  // x0 of the EMA model, guided: x0_u + w (x0_c - x0_u).
  torch::Tensor GuidedX0(const torch::Tensor& x, const torch::Tensor& level,
                         const torch::Tensor& main, const torch::Tensor& cond, double w,
                         bool unconditional) {
    const auto bool_opts = torch::TensorOptions().dtype(torch::kBool).device(device);
    if (unconditional) {
      return ShardedForward(*ema, x, level, main, cond, torch::ones({x.size(0)}, bool_opts));
    }
    const int64_t b = x.size(0);
    const torch::Tensor drop =
        torch::cat({torch::zeros({b}, bool_opts), torch::ones({b}, bool_opts)});
    const torch::Tensor out =
        ShardedForward(*ema, torch::cat({x, x}), torch::cat({level, level}),
                       torch::cat({main, main}), torch::cat({cond, cond}), drop);
    const torch::Tensor xc = out.narrow(0, 0, b), xu = out.narrow(0, b, b);
    return xu + w * (xc - xu);
  }
};

}  // namespace dart::generator
