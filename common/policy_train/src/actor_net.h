// The actor in libtorch (the MLP of dart/policy/mlp_policy.h), initialised from and copied back
// into the Eigen policy: what DAgger fits and PPO fine-tunes. Private to dart::policy_train.
#pragma once

#include <fmt/format.h>
#include <torch/torch.h>

#include <algorithm>
#include <vector>

#include "dart/policy/mlp_policy.h"

namespace dart::policy_train {

// The actor in libtorch, initialised from and copied back into the Eigen policy.
struct ActorNet : torch::nn::Module {
  explicit ActorNet(const policy::MlpPolicy& p) {
    for (size_t l = 0; l < p.layers().size(); ++l) {
      const auto& layer = p.layers()[l];
      auto linear = register_module(fmt::format("l{}", l),
                                    torch::nn::Linear(static_cast<int64_t>(layer.weight.cols()),
                                                      static_cast<int64_t>(layer.weight.rows())));
      torch::NoGradGuard guard;
      linear->weight.copy_(torch::from_blob(const_cast<float*>(layer.weight.data()),
                                            {layer.weight.rows(), layer.weight.cols()},
                                            torch::kFloat32));
      linear->bias.copy_(torch::from_blob(const_cast<float*>(layer.bias.data()),
                                          {layer.bias.size()}, torch::kFloat32));
      linears.push_back(linear);
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    for (size_t l = 0; l < linears.size(); ++l) {
      x = linears[l]->forward(x);
      if (l + 1 < linears.size()) x = torch::elu(x);
    }
    return x;
  }
  void CopyTo(policy::MlpPolicy& p) const {
    torch::NoGradGuard guard;
    for (size_t l = 0; l < linears.size(); ++l) {
      auto& layer = p.layers()[l];
      const torch::Tensor w = linears[l]->weight.contiguous();
      const torch::Tensor b = linears[l]->bias.contiguous();
      std::copy_n(w.data_ptr<float>(), layer.weight.size(), layer.weight.data());
      std::copy_n(b.data_ptr<float>(), layer.bias.size(), layer.bias.data());
    }
  }
  std::vector<torch::nn::Linear> linears;
};

}  // namespace dart::policy_train
