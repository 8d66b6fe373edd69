// Options of the motion generator (configs/generator/default.yaml documents every key): network
// sizes, diffusion, training, sampling and the windows it learns on. Plain structs, no torch.
#pragma once

#include <cstdint>
#include <map>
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

enum class LrSchedule {
  kConstant,  // lr throughout (after the warm-up)
  kCosine,    // from lr down to lr_final_fraction * lr along a half cosine over the call's steps
};

struct TrainOptions {
  int steps = 20000;
  int batch = 64;
  double lr = 2e-4;
  LrSchedule lr_schedule = LrSchedule::kConstant;
  int warmup_steps = 0;            // linear warm-up from 0 over the first steps of a Train call
  double lr_final_fraction = 0.1;  // kCosine: the last step's lr / lr
  double weight_decay = 0.0;
  double ema = 0.99;      // EMA decay of the sampling weights
  int window_stride = 4;  // frames between training window anchors
  int64_t seed = 1;
  int log_every = 50;  // loss curve point every N steps
  // Also train on the left-right mirror image of every clip (dart/motion/mirror.h; the G1 is
  // symmetric), labelled with its own achieved goal: twice the clips, goals mirrored in y.
  bool mirror = false;
  // Feature group (dart/motion/features.h names: root_xy, object_pos, ...) -> the weight of its
  // dimensions in the denoising loss; groups not named weigh 1. The loss stays a weighted mean
  // (divided by the sum of the weights).
  std::map<std::string, double> loss_weights;
};

// The learning rate of step `s` (0-based) of a Train call of `train.steps` steps: the warm-up,
// then the schedule.
double ScheduledLr(const TrainOptions& train, int s);

// How a stitched clip ends, besides the length limit.
enum class StopRule {
  // Once |achieved goal - goal| <= goal_tolerance (after min_segments segments).
  kGoal,
  // Once the object, having moved (rest_motion), comes to rest: its speed stays below
  // rest_speed for rest_time, and (rest_on_floor) it is within 3 cm of its start height. The clip
  // is cut at the end of that rest: a pick-and-place ends at the set-down wherever that is, a
  // push or a kick once the box stops, a hand-off (rest_on_floor false) once it is presented.
  kRest,
};

struct SampleOptions {
  int max_frames = 1500;  // length limit of a stitched clip
  // > 0: a clip also ends at length_factor x the longest training clip (frames; the
  // checkpoint keeps that length), so a task's clips stay about as long as its training clips:
  // a kick or a hand-off whose box never comes to rest ends near the seeds' duration instead of
  // at max_frames. 0: max_frames alone (and for checkpoints written before the length was kept).
  double length_factor = 0.0;
  StopRule stop = StopRule::kGoal;
  double goal_tolerance = 0.1;  // kGoal: stop once |achieved - goal| (task units) is below this
  int min_segments = 1;
  double rest_motion = 0.3;   // kRest: m, the object's largest distance from its start so far
  double rest_speed = 0.1;    // kRest: m/s
  double rest_time = 0.5;     // kRest: s
  bool rest_on_floor = true;  // kRest: the rest counts only near the object's start height
  // Gaussian low-pass filter of the finished clip (frames; 0: none), dart/motion/smooth.h.
  double smooth_sigma = 0.0;
  // The contact clean-up of the finished (smoothed) clip, dart/motion/ground.h: each frame's root
  // moved vertically so that the lower sole is on the floor. It needs the robot model, so the
  // callers that have one apply it (generator_eval::EvaluateGenerator, `dart generate`) with
  // generator::GroundGenerated (generator.h).
  bool ground = false;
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
  // Append to each window's condition what remains of a planar goal (tasks::PlanarGoal) in the
  // anchor's heading frame (x forward, y left): the same offset whichever way the robot faces,
  // and a different one in every window along a clip, where the goal itself is one per clip.
  bool remaining_goal = false;
  std::string device = "cpu";  // cpu | cuda | auto (cuda when available)
  // On the CPU: threads of training and sampling (0: OMP_NUM_THREADS when set, else the
  // machine's cores). Each cuts its batch into one shard per thread and runs every shard with
  // single-threaded BLAS and torch ops (dart/generator/cpu_shards.h).
  int threads = 0;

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
