// Tokens of the generator and the per-token noise plan of one training window. A token is one
// Eq. (1) feature group at one frame (the paper's cross-attention analysis: "a single feature
// group of tau_t at one time step"). The dual-branch model puts the global groups (root_xy,
// root_height, root_yaw, object_pos, object_rot6d) in its global stream and the local groups
// (joints, root_tilt6d) in its local stream; the flat model has one stream of all groups.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "dart/generator/options.h"
#include "dart/motion/features.h"

namespace dart::generator {

struct TokenLayout {
  TokenLayout(const motion::FeatureLayout& layout, int rows);

  int rows = 0;                    // frames of a window (h + H)
  int groups = 0;                  // feature groups per frame
  std::vector<int> global_groups;  // indices into layout.groups(), Eq. (1) order
  std::vector<int> local_groups;
  std::vector<int> group_of_dim;  // feature dimension -> group index

  int GlobalTokens() const { return rows * static_cast<int>(global_groups.size()); }
  int LocalTokens() const { return rows * static_cast<int>(local_groups.size()); }
};

// The noise of one training window: per-token level in 0..T (0 = clean) and whether the goal is
// dropped (classifier-free guidance).
struct NoisePlan {
  Eigen::MatrixXi level;     // [rows, groups]
  Eigen::MatrixXi revealed;  // [rows, groups]: 1 where structured unmasking revealed the token
  int main_level = 0;        // level of the (unrevealed) future tokens, 1..T
  bool drop_goal = false;
};

// History rows (the first `history`) are clean. Future tokens share one level k ~ U{1..T};
// with probability unmask_prob the window is partially unmasked: each future token is revealed
// with probability unmask_fraction, i.e. noised to a level drawn from U{0..k-1} instead of k,
// so the model sees some future feature groups more clearly than the rest and learns to infer
// the others from them. The goal is dropped with probability goal_drop_prob.
NoisePlan SampleNoisePlan(const TokenLayout& tokens, int history, int train_steps,
                          const DiffusionOptions& options, std::mt19937_64& rng);

// The cosine schedule (Nichol & Dhariwal): alpha_bar(k) for k = 0..T, alpha_bar(0) = 1,
// decreasing to (about) 0 at T.
std::vector<double> CosineAlphaBar(int train_steps);
// The DDIM level sequence T = k_0 > k_1 > ... > k_S = 0 of `steps` steps.
std::vector<int> DdimLevels(int train_steps, int steps);

}  // namespace dart::generator
