#include "dit.h"

#include <cmath>

namespace dart::generator {

namespace nn = torch::nn;

namespace {

nn::Linear ZeroLinear(int in, int out) {
  nn::Linear l(in, out);
  torch::NoGradGuard guard;
  l->weight.zero_();
  l->bias.zero_();
  return l;
}

nn::Sequential Mlp(int in, int hidden, int out) {
  return nn::Sequential(nn::Linear(in, hidden), nn::SiLU(), nn::Linear(hidden, out));
}

// x * (1 + scale) + shift with [B, W] modulation over [B, N, W] tokens.
torch::Tensor Modulate(const torch::Tensor& x, const torch::Tensor& shift,
                       const torch::Tensor& scale) {
  return x * (1 + scale.unsqueeze(1)) + shift.unsqueeze(1);
}

}  // namespace

torch::Tensor LevelSinusoid(const torch::Tensor& level, int width) {
  const int half = width / 2;
  const auto options = torch::TensorOptions().dtype(torch::kFloat32).device(level.device());
  const torch::Tensor freqs =
      torch::exp(torch::arange(half, options) * (-std::log(10000.0) / std::max(1, half)));
  const torch::Tensor arg = level.to(torch::kFloat32).unsqueeze(-1) * freqs;
  torch::Tensor emb = torch::cat({torch::cos(arg), torch::sin(arg)}, -1);
  if (width % 2 == 1)
    emb = torch::nn::functional::pad(emb, torch::nn::functional::PadFuncOptions({0, 1}));
  return emb;
}

AttentionImpl::AttentionImpl(int width, int heads_in) : heads(heads_in) {
  q = register_module("q", nn::Linear(width, width));
  k = register_module("k", nn::Linear(width, width));
  v = register_module("v", nn::Linear(width, width));
  o = register_module("o", nn::Linear(width, width));
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& query, const torch::Tensor& context,
                                     torch::Tensor* weights) {
  const int64_t b = query.size(0), nq = query.size(1), nk = context.size(1), w = query.size(2);
  const int64_t hd = w / heads;
  auto split = [&](const torch::Tensor& t, int64_t n) {
    return t.view({b, n, heads, hd}).transpose(1, 2);  // [B, H, N, hd]
  };
  const torch::Tensor qh = split(q(query), nq), kh = split(k(context), nk),
                      vh = split(v(context), nk);
  const torch::Tensor att = torch::softmax(
      torch::matmul(qh, kh.transpose(-2, -1)) / std::sqrt(static_cast<double>(hd)), -1);
  if (weights != nullptr) *weights = att.mean(1);
  return o(torch::matmul(att, vh).transpose(1, 2).reshape({b, nq, w}));
}

DitBlockImpl::DitBlockImpl(const ModelOptions& options, bool cross_in) : cross(cross_in) {
  const int w = options.width;
  const auto ln = nn::LayerNormOptions({w}).elementwise_affine(false).eps(1e-6);
  norm1 = register_module("norm1", nn::LayerNorm(ln));
  norm2 = register_module("norm2", nn::LayerNorm(ln));
  self_attn = register_module("self_attn", Attention(w, options.heads));
  if (cross) {
    norm3 = register_module("norm3", nn::LayerNorm(ln));
    context_norm = register_module("context_norm", nn::LayerNorm(nn::LayerNormOptions({w})));
    cross_attn = register_module("cross_attn", Attention(w, options.heads));
  }
  const int hidden = std::max(1, static_cast<int>(std::lround(w * options.mlp_ratio)));
  mlp = register_module("mlp",
                        nn::Sequential(nn::Linear(w, hidden), nn::GELU(), nn::Linear(hidden, w)));
  ada = register_module("ada", ZeroLinear(w, (cross ? 9 : 6) * w));
  dropout = register_module("dropout", nn::Dropout(options.dropout));
}

torch::Tensor DitBlockImpl::forward(torch::Tensor x, const torch::Tensor& c,
                                    const torch::Tensor& context, torch::Tensor* cross_weights) {
  const std::vector<torch::Tensor> m = ada(torch::silu(c)).chunk(cross ? 9 : 6, 1);
  torch::Tensor h = Modulate(norm1(x), m[0], m[1]);
  x = x + m[2].unsqueeze(1) * dropout(self_attn->forward(h, h));
  int i = 3;
  if (cross) {
    h = Modulate(norm3(x), m[3], m[4]);
    x = x +
        m[5].unsqueeze(1) * dropout(cross_attn->forward(h, context_norm(context), cross_weights));
    i = 6;
  }
  h = Modulate(norm2(x), m[i], m[i + 1]);
  return x + m[i + 2].unsqueeze(1) * dropout(mlp->forward(h));
}

DenoiserImpl::DenoiserImpl(DenoiserConfig config_in) : config(std::move(config_in)) {
  const int w = config.model.width;
  const int groups = static_cast<int>(config.group_sizes.size());
  if (config.model.architecture == Architecture::kFlat) {
    // One stream of every group.
    config.global_groups.clear();
    for (int g = 0; g < groups; ++g) config.global_groups.push_back(g);
    config.local_groups.clear();
  }
  group_in = register_module("group_in", nn::ModuleList());
  group_out = register_module("group_out", nn::ModuleList());
  for (int g = 0; g < groups; ++g) {
    group_in->push_back(nn::Linear(config.group_sizes[g], w));
    group_out->push_back(ZeroLinear(w, config.group_sizes[g]));
  }
  group_embedding = register_parameter("group_embedding", torch::randn({groups, w}) * 0.02);
  null_goal = register_parameter("null_goal", torch::zeros({w}));
  // Fixed sinusoidal frame positions.
  frame_position = register_buffer("frame_position",
                                   LevelSinusoid(torch::arange(config.rows, torch::kInt64), w));
  level_mlp = register_module("level_mlp", Mlp(w, w, w));
  time_global = register_module("time_global", Mlp(w, w, w));
  goal_mlp = register_module("goal_mlp", Mlp(config.cond_dim, w, w));
  history_mlp = register_module("history_mlp", Mlp(config.history * config.dim, w, w));
  const ModelOptions& mo = config.model;
  const auto ln = nn::LayerNormOptions({w}).elementwise_affine(false).eps(1e-6);
  global_blocks = register_module("global_blocks", nn::ModuleList());
  const int global_layers =
      mo.architecture == Architecture::kFlat ? mo.flat_layers : mo.global_layers;
  for (int l = 0; l < global_layers; ++l) global_blocks->push_back(DitBlock(mo, false));
  global_final_norm = register_module("global_final_norm", nn::LayerNorm(ln));
  global_final_ada = register_module("global_final_ada", ZeroLinear(w, 2 * w));
  if (mo.architecture == Architecture::kDual) {
    time_local = register_module("time_local", Mlp(w, w, w));
    local_blocks = register_module("local_blocks", nn::ModuleList());
    for (int l = 0; l < mo.local_layers; ++l) local_blocks->push_back(DitBlock(mo, true));
    local_final_norm = register_module("local_final_norm", nn::LayerNorm(ln));
    local_final_ada = register_module("local_final_ada", ZeroLinear(w, 2 * w));
  }
}

torch::Tensor DenoiserImpl::Embed(const torch::Tensor& x, const torch::Tensor& level,
                                  const std::vector<int>& groups) {
  const int64_t b = x.size(0), r = x.size(1);
  const int w = config.model.width;
  std::vector<torch::Tensor> parts;
  for (int g : groups) {
    const torch::Tensor e = group_in[g]->as<nn::Linear>()->forward(
        x.narrow(2, config.group_offsets[g], config.group_sizes[g]));
    parts.push_back(e + group_embedding[g]);
  }
  torch::Tensor tok = torch::stack(parts, 2);  // [B, R, S, W]
  std::vector<int64_t> idx(groups.begin(), groups.end());
  const torch::Tensor lv =
      level.index_select(2, torch::tensor(idx, torch::kInt64).to(level.device()));  // [B, R, S]
  tok = tok + frame_position.view({1, r, 1, w}) + level_mlp->forward(LevelSinusoid(lv, w));
  return tok.reshape({b, r * static_cast<int64_t>(groups.size()), w});
}

void DenoiserImpl::Project(const torch::Tensor& tokens, const torch::Tensor& c, nn::LayerNorm& norm,
                           nn::Linear& ada, const std::vector<int>& groups,
                           std::vector<torch::Tensor>& out) {
  const std::vector<torch::Tensor> m = ada(torch::silu(c)).chunk(2, 1);
  const int64_t b = tokens.size(0);
  const int64_t s = static_cast<int64_t>(groups.size());
  const torch::Tensor h =
      Modulate(norm(tokens), m[0], m[1]).view({b, config.rows, s, config.model.width});
  for (int64_t i = 0; i < s; ++i) {
    const int g = groups[i];
    out[g] = group_out[g]->as<nn::Linear>()->forward(h.select(2, i));
  }
}

torch::Tensor DenoiserImpl::forward(const torch::Tensor& x, const torch::Tensor& level,
                                    const torch::Tensor& main, const torch::Tensor& cond,
                                    const torch::Tensor& drop,
                                    std::vector<torch::Tensor>* cross_weights) {
  const int w = config.model.width;
  const int64_t b = x.size(0);
  const torch::Tensor t = LevelSinusoid(main, w);
  const torch::Tensor goal = torch::where(drop.unsqueeze(1), null_goal.unsqueeze(0).expand({b, w}),
                                          goal_mlp->forward(cond));
  const torch::Tensor history = history_mlp->forward(
      x.narrow(1, 0, config.history).reshape({b, config.history * config.dim}));
  const torch::Tensor c_global = time_global->forward(t) + goal + history;

  torch::Tensor g_tok = Embed(x, level, config.global_groups);
  for (const auto& block : *global_blocks) {
    g_tok = block->as<DitBlock>()->forward(g_tok, c_global, torch::Tensor());
  }
  std::vector<torch::Tensor> out(config.group_sizes.size());
  Project(g_tok, c_global, global_final_norm, global_final_ada, config.global_groups, out);
  if (config.model.architecture == Architecture::kDual) {
    // The local stream: time through AdaLN, the goal and the trajectory only through its
    // cross-attention to the global stream.
    const torch::Tensor c_local = time_local->forward(t);
    torch::Tensor l_tok = Embed(x, level, config.local_groups);
    for (const auto& block : *local_blocks) {
      torch::Tensor weights;
      l_tok = block->as<DitBlock>()->forward(l_tok, c_local, g_tok,
                                             cross_weights != nullptr ? &weights : nullptr);
      if (cross_weights != nullptr) cross_weights->push_back(weights);
    }
    Project(l_tok, c_local, local_final_norm, local_final_ada, config.local_groups, out);
  }
  return torch::cat(out, 2);
}

}  // namespace dart::generator
