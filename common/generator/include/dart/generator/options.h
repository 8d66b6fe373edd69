// Options of the motion generator (configs/generator/default.yaml documents every key): network
// sizes, diffusion, training, sampling and the windows it learns on. Plain structs, no torch.
#pragma once

#include <cstdint>
#include <string>

#include "dart/core/config.h"
#include "dart/motion/features.h"

namespace dart::generator {

enum class Architecture { kDual, kFlat };

struct ModelOptions {
  Architecture architecture = Architecture::kDual;  // dual-branch DiT1D or single-branch (flat)
  int width = 128;                                  // token width d_model
  int heads = 4;                                    // attention heads (width % heads == 0)
  int global_layers = 3;  // dual: global-stream blocks (self-attention + MLP, AdaLN)
  int local_layers = 3;   // dual: local-stream blocks (self-attn + cross-attn to global + MLP)
  int flat_layers = 6;    // flat: blocks of the single stream
  double mlp_ratio = 4.0;
  double dropout = 0.0;
};

struct DiffusionOptions {
  int train_steps = 1000;        // discrete noise levels of the cosine schedule
  int ddim_steps = 10;           // deterministic DDIM steps at inference
  double unmask_prob = 0.5;      // per training window: reveal future feature groups at random
  double unmask_fraction = 0.3;  // fraction of future (group, frame) tokens revealed
  double goal_drop_prob = 0.1;   // classifier-free guidance: drop the goal during training
  double guidance = 2.0;         // CFG weight w: x0 = x0_u + w (x0_c - x0_u); 0 = unconditional
};

struct TrainOptions {
  int steps = 20000;
  int batch = 64;
  double lr = 2e-4;
  double weight_decay = 0.0;
  double ema = 0.99;      // EMA decay of the sampling weights
  int window_stride = 4;  // frames between training window anchors
  int64_t seed = 1;
  int log_every = 50;  // loss curve point every N steps
};

struct SampleOptions {
  int max_frames = 1500;        // length limit of a stitched clip
  double goal_tolerance = 0.1;  // stop once |achieved - goal| (task units) is below this
  int min_segments = 1;
  // Windows per batched denoiser call: SampleWindows splits larger batches into runs of this
  // many. On the CPU larger ones are slower per window (glibc maps every big temporary afresh:
  // docs/generator.md "Speed"); a GPU wants far more.
  int max_batch = 8;
};

struct GeneratorOptions {
  ModelOptions model;
  DiffusionOptions diffusion;
  TrainOptions train;
  SampleOptions sample;
  int history = 10;  // h: history frames each segment is conditioned on (t0 is the last one)
  int horizon = 40;  // H: frames each segment predicts
  std::string device = "cpu";  // cpu | cuda | auto (cuda when available)

  // Reads a generator YAML (all keys optional, defaults above); unknown keys are errors.
  static GeneratorOptions FromConfig(const Config& config);
  // The same options as YAML text that FromConfig reads back (stored in checkpoints).
  std::string ToYaml() const;
  // Throws dart::Error naming the bad value.
  void Validate() const;
  // The training windows (stride train.window_stride, padded at the clip start) and the
  // generation segments (stride horizon) over h + H rows.
  motion::WindowSpec TrainWindows() const;
  motion::WindowSpec SegmentWindows() const;
};

}  // namespace dart::generator
