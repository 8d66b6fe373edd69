#include "dart/policy_train/start_sampler.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"

namespace dart::policy_train {

StartSamplingOptions StartSamplingOptions::FromConfig(const Config& s, double default_alpha) {
  StartSamplingOptions o;
  o.adaptive = s.GetEnum("start_sampling", {"uniform", "adaptive"}, "uniform") == "adaptive";
  o.alpha = s.GetDouble("adaptive_alpha", default_alpha, Range::Between(1e-9, 1));
  o.uniform_ratio =
      s.GetDouble("adaptive_uniform_ratio", o.uniform_ratio, Range::Between(1e-9, 1e9));
  o.bin_frames =
      static_cast<int>(s.GetInt("adaptive_bin_frames", o.bin_frames, Range::Between(1, 1e6)));
  o.first_frame_share =
      s.GetDouble("start_first_frame_share", o.first_frame_share, Range::Between(0, 1));
  return o;
}

StartSampler::StartSampler(std::vector<int> frames, StartSamplingOptions options)
    : frames_(std::move(frames)), options_(options) {
  if (frames_.empty()) Fail("start sampler: no clips");
  for (const int f : frames_) {
    if (f < 2) Fail("start sampler: a clip of {} frames (at least 2)", f);
    const size_t bins = static_cast<size_t>(f / options_.bin_frames + 1);
    ema_.emplace_back(bins, 0.0);
    count_.emplace_back(bins, 0.0);
  }
}

int StartSampler::Bin(int clip, int frame) const {
  const int b = bins(clip);
  const int starts = frames_[static_cast<size_t>(clip)] - 1;  // frames 0 .. frames - 2
  return std::clamp(static_cast<int>(static_cast<int64_t>(std::max(0, frame)) * b / starts), 0,
                    b - 1);
}

double StartSampler::Weight(size_t clip, size_t bin) const {
  return ema_[clip][bin] +
         options_.uniform_ratio / static_cast<double>(frames_.size() * ema_[clip].size());
}

EpisodeStart StartSampler::Sample(std::mt19937_64& rng) const {
  EpisodeStart s;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // (Drawn only when asked for, so that a share of 0 leaves the draws below as they were.)
  if (options_.first_frame_share > 0 && u(rng) < options_.first_frame_share) {
    s.clip = static_cast<int>(std::uniform_int_distribution<size_t>(0, frames_.size() - 1)(rng));
    return s;  // frame 0
  }
  if (!options_.adaptive) {
    // The draws the trainers made before this sampler existed (the same numbers).
    s.clip = static_cast<int>(std::uniform_int_distribution<size_t>(0, frames_.size() - 1)(rng));
    s.frame = std::uniform_int_distribution<int>(0, frames_[static_cast<size_t>(s.clip)] - 2)(rng);
    return s;
  }
  double total = 0;
  for (size_t c = 0; c < ema_.size(); ++c) {
    for (size_t b = 0; b < ema_[c].size(); ++b) total += Weight(c, b);
  }
  double x = u(rng) * total;
  size_t clip = ema_.size() - 1, bin = ema_.back().size() - 1;
  for (size_t c = 0; c < ema_.size() && x >= 0; ++c) {
    for (size_t b = 0; b < ema_[c].size(); ++b) {
      x -= Weight(c, b);
      if (x < 0) {
        clip = c;
        bin = b;
        break;
      }
    }
  }
  // Uniform over the frames whose bin this is (Bin's inverse): f * B / starts in [bin, bin + 1).
  const int64_t starts = frames_[clip] - 1, b = static_cast<int64_t>(bin);
  const int64_t n_bins = static_cast<int64_t>(ema_[clip].size());
  const int64_t lo = (b * starts + n_bins - 1) / n_bins;
  const int64_t hi = std::min(starts - 1, ((b + 1) * starts + n_bins - 1) / n_bins - 1);
  s.clip = static_cast<int>(clip);
  s.frame = static_cast<int>(lo >= hi ? std::min(lo, starts - 1)
                                      : std::uniform_int_distribution<int64_t>(lo, hi)(rng));
  return s;
}

void StartSampler::RecordFailure(int clip, int frame) {
  if (!options_.adaptive) return;
  std::lock_guard<std::mutex> lock(mutex_);
  count_[static_cast<size_t>(clip)][static_cast<size_t>(Bin(clip, frame))] += 1;
}

void StartSampler::Step() {
  if (!options_.adaptive) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t c = 0; c < ema_.size(); ++c) {
    for (size_t b = 0; b < ema_[c].size(); ++b) {
      ema_[c][b] = options_.alpha * count_[c][b] + (1 - options_.alpha) * ema_[c][b];
      count_[c][b] = 0;
    }
  }
}

std::vector<double> StartSampler::Probabilities(int clip) const {
  const size_t c0 = static_cast<size_t>(clip);
  double total = 0;
  for (size_t c = 0; c < ema_.size(); ++c) {
    for (size_t b = 0; b < ema_[c].size(); ++b) {
      total += options_.adaptive ? Weight(c, b) : 1.0 / static_cast<double>(ema_[c].size());
    }
  }
  std::vector<double> p(ema_[c0].size());
  for (size_t b = 0; b < p.size(); ++b) {
    p[b] = (options_.adaptive ? Weight(c0, b) : 1.0 / static_cast<double>(p.size())) / total;
  }
  return p;
}

double StartSampler::Concentration() const {
  double best = 0;
  for (size_t c = 0; c < ema_.size(); ++c) {
    const std::vector<double> p = Probabilities(static_cast<int>(c));
    const double uniform = 1.0 / static_cast<double>(ema_.size() * p.size());
    for (const double v : p) best = std::max(best, v / uniform);
  }
  return best;
}

}  // namespace dart::policy_train
