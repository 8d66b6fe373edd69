// Where training episodes start (issue 21): uniform over the clips and their start frames, or
// BeyondMimic's adaptive sampling (facts.md), which draws more starts where the policy fails.
// Adaptive: each clip is cut into bins of `bin_frames` frames (frames / bin_frames + 1 of them);
// a failure (a termination, not a time-out) is counted in the bin of the frame where it happened;
// every `Step` folds the counts into an EMA per bin, f <- alpha * count + (1 - alpha) * f; a start
// is drawn with probability proportional to
//   w(c, b) = f(c, b) + uniform_ratio / (clips * bins(c)),
// then uniformly inside the bin. With one clip this is BeyondMimic's f(b) + uniform_ratio / bins
// (its kernel of size 1: no smoothing across bins); with no failures it is uniform over clips and
// over each clip's start frames. Sample may run on several threads at once; RecordFailure too (it
// locks); Step alone.
#pragma once

#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "dart/core/config.h"

namespace dart::policy_train {

struct StartSamplingOptions {
  bool adaptive = false;       // key `start_sampling`: uniform | adaptive
  double alpha = 0.001;        // key `adaptive_alpha`: the EMA's weight of each Step's counts
  double uniform_ratio = 0.1;  // key `adaptive_uniform_ratio`
  int bin_frames = 50;         // key `adaptive_bin_frames`: 1 s at 50 fps
  // key `start_first_frame_share`: the probability of a start at frame 0 of a clip drawn
  // uniformly (where the evaluator starts every reference), before either draw above; 0: none.
  double first_frame_share = 0.0;
  // Reads the keys above from a trainer's options file (the caller checks for unknown keys).
  static StartSamplingOptions FromConfig(const Config& section, double default_alpha);
};

struct EpisodeStart {
  int clip = 0;
  int frame = 0;
};

class StartSampler {
 public:
  // `frames`: each clip's frame count (>= 2). Starts lie in [0, frames - 2].
  StartSampler(std::vector<int> frames, StartSamplingOptions options);

  EpisodeStart Sample(std::mt19937_64& rng) const;
  // A failure of an episode of `clip` at `frame` (counted at the next Step).
  void RecordFailure(int clip, int frame);
  // Folds the failures since the last Step into the EMA.
  void Step();

  int bins(int clip) const { return static_cast<int>(ema_[static_cast<size_t>(clip)].size()); }
  int Bin(int clip, int frame) const;
  // The probability of each bin of `clip` (summing over clips and bins to 1).
  std::vector<double> Probabilities(int clip) const;
  // The largest bin probability over the uniform one (1: uniform), for progress lines.
  double Concentration() const;
  const StartSamplingOptions& options() const { return options_; }

 private:
  double Weight(size_t clip, size_t bin) const;

  std::vector<int> frames_;
  StartSamplingOptions options_;
  std::vector<std::vector<double>> ema_, count_;
  mutable std::mutex mutex_;  // count_
};

}  // namespace dart::policy_train
