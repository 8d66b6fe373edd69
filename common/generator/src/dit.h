// The denoiser networks (internal; includes torch): dual-branch DiT1D and the flat DiT. Tokens
// are (frame, feature group) pairs (tokens.h); conditioning through AdaLN-Zero modulation.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "dart/generator/options.h"

namespace dart::generator {

struct DenoiserConfig {
  ModelOptions model;
  int rows = 0;      // h + H
  int history = 0;   // h
  int dim = 0;       // feature dimension
  int cond_dim = 0;  // WindowCondition size
  std::vector<int> group_offsets, group_sizes;
  std::vector<int> global_groups, local_groups;
};

// Multi-head attention that can hand back its weights (averaged over heads).
struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int width, int heads);
  // query [B, Nq, W], context [B, Nk, W]; `weights` (optional) receives [B, Nq, Nk].
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& context,
                        torch::Tensor* weights = nullptr);
  int heads;
  torch::nn::Linear q{nullptr}, k{nullptr}, v{nullptr}, o{nullptr};
};
TORCH_MODULE(Attention);

// DiT block with AdaLN-Zero: self-attention, optional cross-attention to a context, MLP.
struct DitBlockImpl : torch::nn::Module {
  DitBlockImpl(const ModelOptions& options, bool cross);
  torch::Tensor forward(torch::Tensor x, const torch::Tensor& c, const torch::Tensor& context,
                        torch::Tensor* cross_weights = nullptr);
  bool cross;
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr}, context_norm{nullptr};
  Attention self_attn{nullptr}, cross_attn{nullptr};
  torch::nn::Sequential mlp{nullptr};
  torch::nn::Linear ada{nullptr};
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(DitBlock);

struct DenoiserImpl : torch::nn::Module {
  explicit DenoiserImpl(DenoiserConfig config);
  // x [B, R, D] noisy normalised features, level [B, R, G] int64 per-token levels, main [B]
  // int64 level of the future tokens, cond [B, C], drop [B] bool (goal dropped). Returns the
  // predicted clean features [B, R, D]. `cross_weights` (dual only) receives one [B, Nl, Ng]
  // per local layer.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& level,
                        const torch::Tensor& main, const torch::Tensor& cond,
                        const torch::Tensor& drop,
                        std::vector<torch::Tensor>* cross_weights = nullptr);

  DenoiserConfig config;
  torch::nn::ModuleList group_in{nullptr}, group_out{nullptr};
  torch::Tensor group_embedding, null_goal, frame_position;
  torch::nn::Sequential level_mlp{nullptr}, time_global{nullptr}, time_local{nullptr},
      goal_mlp{nullptr}, history_mlp{nullptr};
  torch::nn::ModuleList global_blocks{nullptr}, local_blocks{nullptr};
  torch::nn::LayerNorm global_final_norm{nullptr}, local_final_norm{nullptr};
  torch::nn::Linear global_final_ada{nullptr}, local_final_ada{nullptr};

 private:
  torch::Tensor Embed(const torch::Tensor& x, const torch::Tensor& level,
                      const std::vector<int>& groups);
  void Project(const torch::Tensor& tokens, const torch::Tensor& c, torch::nn::LayerNorm& norm,
               torch::nn::Linear& ada, const std::vector<int>& groups,
               std::vector<torch::Tensor>& out);
};
TORCH_MODULE(Denoiser);

// Sinusoidal embedding [*, width] of integer levels.
torch::Tensor LevelSinusoid(const torch::Tensor& level, int width);

}  // namespace dart::generator
