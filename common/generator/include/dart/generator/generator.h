// The goal-conditioned motion generator (paper, "Kinematic Motion Generator"): a diffusion model
// over windows of Eq. (1) frame features, h history frames + H predicted frames, with a
// dual-branch (or flat) DiT1D denoiser, per-token noise levels, structured partial unmasking,
// classifier-free guidance, 10-step DDIM with RePaint-style history inpainting, and long clips by
// autoregressive stitching of segments. docs/generator.md describes it in full.
//
//   dart::generator::Generator gen(options, codec, *task);
//   gen.Train(clips, progress_callback);
//   gen.Save("gen.pt");
//   auto gen2 = dart::generator::Generator::Load("gen.pt");
//   dart::motion::Clip clip = gen2.Generate(goal, start_clip, /*seed=*/7);
//
// Torch stays behind the pimpl: this header includes no torch header.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dart/generator/options.h"
#include "dart/generator/tokens.h"
#include "dart/motion/clip.h"
#include "dart/motion/features.h"
#include "dart/motion/ground.h"
#include "dart/tasks/task.h"

namespace dart::generator {

struct TrainReport {
  std::vector<int> loss_steps;  // step of each loss point
  std::vector<double> losses;   // mean training loss over the log_every steps before it
  double first_loss = 0.0;      // mean loss over the first log interval
  double last_loss = 0.0;       // mean loss over the last log interval
  double seconds = 0.0;
  int64_t tokens = 0;  // feature-group tokens processed (forward + backward)
  int windows = 0;     // training windows
};

// The conditioning of a window: the goal, the task metric achieved so far (the clip up to and
// including the anchor frame) and the anchor heading, relative to the clip start and in the
// world, as cos/sin. Size 2 * goal_dims + 4; with `remaining_goal` (GeneratorOptions) 2 more:
// goal minus achieved of a planar goal in the anchor's heading frame (zeros for a task whose goal
// is not planar).
Eigen::VectorXd WindowCondition(const tasks::Task& task, const Eigen::VectorXd& goal,
                                const motion::Clip& clip, int anchor_frame,
                                bool remaining_goal = false);

// StopRule::kRest: the frame count at which a clip ends (the end of the first rest of its object
// after the object moved more than sample.rest_motion from its start), or 0 when it has not
// come to rest yet (or has no object).
int ObjectRestEnd(const motion::Clip& clip, const SampleOptions& sample);

// sample.ground on a finished clip of GenerateBatch (dart/motion/ground.h with the robot model
// `model`; metadata generator_ground = 1); nothing when sample.ground is off.
void GroundGenerated(const SampleOptions& sample, const mjModel* model, motion::Clip& clip);

class Generator {
 public:
  // A fresh, untrained generator for `task` (its goal dims; its box decides whether the
  // features have object groups, which `codec` must match). Weights are initialised from
  // options.train.seed.
  Generator(GeneratorOptions options, motion::FrameFeatures codec, const tasks::Task& task);
  ~Generator();
  Generator(Generator&&) noexcept;
  Generator& operator=(Generator&&) noexcept;

  const GeneratorOptions& options() const;
  const motion::FrameFeatures& codec() const;
  const std::string& task_name() const;
  int goal_dims() const;
  int64_t parameter_count() const;
  // Multiply-add FLOPs (x2) of one denoiser forward pass over one window: the linear maps of
  // every token (embeddings, attention projections, MLPs, output heads) and the attention
  // products; the per-window conditioning (AdaLN, goal and history MLPs) is left out. Training
  // costs about 3x this per window, one DDIM step with CFG 2x.
  double ForwardFlopsPerWindow() const;
  std::string device() const;  // "cpu" or "cuda"
  int trained_steps() const;   // optimiser steps so far (over all Train calls)
  // Length limit and goal test of Generate (the rest of the options are fixed by the weights).
  void SetSampleOptions(const SampleOptions& sample);
  // Everything of `options` that acts only at sampling time: sample.*, diffusion.guidance and
  // diffusion.ddim_steps (the number of DDIM steps, within the trained noise levels), and the
  // machine's side: threads.
  void SetSamplingOptions(const GeneratorOptions& options);
  // Whether a `key=value` override names one of those keys (what a trained checkpoint can change).
  static bool IsSamplingOverride(const std::string& override_text);
  // Steps of the next Train calls (e.g. continuing a loaded checkpoint).
  void SetTrainSteps(int steps);

  // Trains on clips, each labelled with the goal it achieves (task.AchievedGoal); the first
  // call fixes the normalisation statistics. `on_step(step, loss)` is called after every step.
  TrainReport Train(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                    const std::function<void(int, double)>& on_step = {});

  // One window, DDIM with the EMA weights: `history` [h, dim] raw features (rows of a window
  // whose anchor is its last row) and `condition` (WindowCondition) give [h + H, dim] raw
  // features whose first h rows equal `history` exactly. `guidance` w: x0 = x0_u + w (x0_c -
  // x0_u); nullopt = options().diffusion.guidance. `unconditional`: the goal-dropped model only.
  // The initial noise comes from `seed` alone (std::mt19937_64), so a seed gives one sample.
  motion::RowMatrix SampleWindow(const motion::RowMatrix& history, const Eigen::VectorXd& condition,
                                 uint64_t seed, std::optional<double> guidance = {},
                                 bool unconditional = false) const;

  // A batch of windows in one DDIM run (the batch dimension through every denoiser call): window
  // b from histories[b], conditions[b] and seeds[b], as SampleWindow gives it alone (up to
  // float rounding of the batched products). Throws unless the three have the same size.
  std::vector<motion::RowMatrix> SampleWindows(const std::vector<motion::RowMatrix>& histories,
                                               const std::vector<Eigen::VectorXd>& conditions,
                                               const std::vector<uint64_t>& seeds,
                                               std::optional<double> guidance = {},
                                               bool unconditional = false) const;

  // A whole clip for `goal`, autoregressively: the first segment's history repeats the first
  // frame of `start` (or `start`'s last h frames when it has at least h: the clip continues it),
  // each next segment is conditioned on the last h frames so far, until |achieved - goal| <=
  // sample.goal_tolerance (after min_segments) or FrameLimit() frames. The clip keeps `start`'s
  // object when the task has a box; metadata: task, goal, generator, seed, segments.
  motion::Clip Generate(const tasks::Task& task, const Eigen::VectorXd& goal,
                        const motion::Clip& start, uint64_t seed,
                        std::optional<double> guidance = {}) const;
  // Clips for several goals at once (clip b: goals[b], starts[b], seeds[b], as Generate gives
  // it): each stitching round samples the next segment of every unfinished clip in one batched
  // DDIM run (SampleWindows).
  std::vector<motion::Clip> GenerateBatch(const tasks::Task& task,
                                          const std::vector<Eigen::VectorXd>& goals,
                                          const std::vector<motion::Clip>& starts,
                                          const std::vector<uint64_t>& seeds,
                                          std::optional<double> guidance = {}) const;

  // The denoiser on one window (training weights unless `ema`): noisy normalised features
  // [rows, dim], per-token levels [rows, groups], the condition; returns x0 [rows, dim].
  // For tests and analysis.
  Eigen::MatrixXf Denoise(const Eigen::MatrixXf& noisy, const Eigen::MatrixXi& level,
                          const Eigen::VectorXd& condition, bool drop_goal, bool ema) const;
  // The local-to-global cross-attention of the dual model on one clean window of raw features
  // [rows, dim]: [local groups, global groups], each row a distribution (sums to 1) averaged over
  // heads, layers, query frames and summed over key frames. Throws for the flat model.
  Eigen::MatrixXd GroupCrossAttention(const motion::RowMatrix& window,
                                      const Eigen::VectorXd& condition) const;

  // Normalisation (fixed by the first Train, or identity before).
  Eigen::VectorXd feature_mean() const;
  Eigen::VectorXd feature_std() const;

  // One file: options (YAML), codec default pose and layout, task, normalisation, model, EMA
  // weights, optimiser state, start frames of the training clips and the step count.
  void Save(const std::filesystem::path& path) const;
  static Generator Load(const std::filesystem::path& path);

  // First frames of the training clips (for Generate without a given start); empty before Train.
  const std::vector<motion::Clip>& start_frames() const;
  // Frames of the longest clip of the last Train call (kept in the checkpoint; 0 before Train
  // and for checkpoints written before it was kept).
  int longest_training_clip() const;
  // The length limit of a generated clip: sample.max_frames, or sample.length_factor x
  // longest_training_clip() where that is smaller (and both are set).
  int FrameLimit() const;

 private:
  struct Impl;
  explicit Generator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The libtorch float32 matmul rate of this machine (GFLOP/s): square [size, size] products on
// `device` (cpu | cuda | auto) for about `seconds` — the yardstick of the generator benchmarks.
double MeasureMatmulGflops(int size, double seconds, const std::string& device = "cpu");

// Writes the loss curve (log scale) as a PNG; throws dart::Error if it cannot be written.
void WriteLossCurvePng(const TrainReport& report, const std::filesystem::path& path,
                       const std::string& title);

// Writes a heatmap of `attention` (e.g. GroupCrossAttention) with row and column names.
void WriteAttentionPng(const Eigen::MatrixXd& attention, const std::vector<std::string>& rows,
                       const std::vector<std::string>& cols, const std::filesystem::path& path,
                       const std::string& title);

}  // namespace dart::generator
