#include "dart/generator/tokens.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dart/core/error.h"

namespace dart::generator {

TokenLayout::TokenLayout(const motion::FeatureLayout& layout, int rows_in)
    : rows(rows_in), groups(static_cast<int>(layout.groups().size())) {
  if (rows <= 0) Fail("generator tokens: window rows must be >= 1, got {}", rows);
  group_of_dim.assign(layout.dim(), 0);
  for (int g = 0; g < groups; ++g) {
    const motion::GroupSpan& span = layout.groups()[g];
    (span.stream == motion::FeatureStream::kGlobal ? global_groups : local_groups).push_back(g);
    for (int d = 0; d < span.size; ++d) group_of_dim[span.offset + d] = g;
  }
}

NoisePlan SampleNoisePlan(const TokenLayout& tokens, int history, int train_steps,
                          const DiffusionOptions& options, std::mt19937_64& rng) {
  if (history < 0 || history >= tokens.rows) {
    Fail("generator noise plan: history {} must be in [0, {})", history, tokens.rows);
  }
  NoisePlan plan;
  plan.level = Eigen::MatrixXi::Zero(tokens.rows, tokens.groups);
  plan.revealed = Eigen::MatrixXi::Zero(tokens.rows, tokens.groups);
  plan.main_level = std::uniform_int_distribution<int>(1, train_steps)(rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool unmask = u(rng) < options.unmask_prob;
  for (int r = history; r < tokens.rows; ++r) {
    for (int g = 0; g < tokens.groups; ++g) {
      plan.level(r, g) = plan.main_level;
      if (unmask && u(rng) < options.unmask_fraction) {
        plan.revealed(r, g) = 1;
        plan.level(r, g) = std::uniform_int_distribution<int>(0, plan.main_level - 1)(rng);
      }
    }
  }
  plan.drop_goal = u(rng) < options.goal_drop_prob;
  return plan;
}

std::vector<double> CosineAlphaBar(int train_steps) {
  if (train_steps < 1) Fail("generator: diffusion train_steps must be >= 1, got {}", train_steps);
  constexpr double kS = 0.008;
  auto f = [](double s) {
    const double c = std::cos((s + kS) / (1.0 + kS) * std::numbers::pi / 2.0);
    return c * c;
  };
  std::vector<double> ab(train_steps + 1);
  for (int k = 0; k <= train_steps; ++k) {
    ab[k] = std::clamp(f(static_cast<double>(k) / train_steps) / f(0.0), 0.0, 1.0);
  }
  ab[0] = 1.0;
  return ab;
}

std::vector<int> DdimLevels(int train_steps, int steps) {
  if (steps < 1 || steps > train_steps) {
    Fail("generator: ddim_steps must be in [1, train_steps = {}], got {}", train_steps, steps);
  }
  std::vector<int> levels(steps + 1);
  for (int i = 0; i <= steps; ++i) {
    levels[i] = static_cast<int>(std::lround(train_steps * (1.0 - static_cast<double>(i) / steps)));
  }
  return levels;
}

}  // namespace dart::generator
