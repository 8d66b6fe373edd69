#include "dart/generator/options.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "dart/core/error.h"

namespace dart::generator {

double ScheduledLr(const TrainOptions& to, int s) {
  double lr = to.lr;
  if (to.warmup_steps > 0 && s < to.warmup_steps) lr *= (s + 1.0) / to.warmup_steps;
  if (to.lr_schedule == LrSchedule::kCosine && to.steps > 1) {
    const double f = static_cast<double>(s) / (to.steps - 1);
    lr *= to.lr_final_fraction +
          (1.0 - to.lr_final_fraction) * 0.5 * (1.0 + std::cos(std::numbers::pi * f));
  }
  return lr;
}

GeneratorOptions GeneratorOptions::FromConfig(const Config& config) {
  GeneratorOptions o;
  const Config model = config.Section("model", /*optional=*/true);
  const std::string arch = model.GetEnum("architecture", {"dual", "flat"}, "dual");
  o.model.architecture = arch == "flat" ? Architecture::kFlat : Architecture::kDual;
  o.model.width = static_cast<int>(model.GetInt("width", o.model.width, Range::Between(8, 4096)));
  o.model.heads = static_cast<int>(model.GetInt("heads", o.model.heads, Range::Between(1, 64)));
  o.model.global_layers =
      static_cast<int>(model.GetInt("global_layers", o.model.global_layers, Range::Between(1, 64)));
  o.model.local_layers =
      static_cast<int>(model.GetInt("local_layers", o.model.local_layers, Range::Between(1, 64)));
  o.model.flat_layers =
      static_cast<int>(model.GetInt("flat_layers", o.model.flat_layers, Range::Between(1, 128)));
  o.model.mlp_ratio = model.GetDouble("mlp_ratio", o.model.mlp_ratio, Range::Between(0.5, 16));
  o.model.dropout = model.GetDouble("dropout", o.model.dropout, Range::Between(0, 0.9));

  const Config diff = config.Section("diffusion", true);
  o.diffusion.train_steps = static_cast<int>(
      diff.GetInt("train_steps", o.diffusion.train_steps, Range::Between(1, 100000)));
  o.diffusion.ddim_steps =
      static_cast<int>(diff.GetInt("ddim_steps", o.diffusion.ddim_steps, Range::Between(1, 10000)));
  o.diffusion.unmask_prob =
      diff.GetDouble("unmask_prob", o.diffusion.unmask_prob, Range::Between(0, 1));
  o.diffusion.unmask_fraction =
      diff.GetDouble("unmask_fraction", o.diffusion.unmask_fraction, Range::Between(0, 1));
  o.diffusion.goal_drop_prob =
      diff.GetDouble("goal_drop_prob", o.diffusion.goal_drop_prob, Range::Between(0, 1));
  o.diffusion.guidance = diff.GetDouble("guidance", o.diffusion.guidance, Range::Between(0, 100));

  const Config train = config.Section("train", true);
  o.train.steps = static_cast<int>(train.GetInt("steps", o.train.steps, Range::Between(0, 1e9)));
  o.train.batch = static_cast<int>(train.GetInt("batch", o.train.batch, Range::Between(1, 1e6)));
  o.train.lr = train.GetDouble("lr", o.train.lr, Range::Between(0, 1));
  o.train.lr_schedule = train.GetEnum("lr_schedule", {"constant", "cosine"}, "constant") == "cosine"
                            ? LrSchedule::kCosine
                            : LrSchedule::kConstant;
  o.train.warmup_steps =
      static_cast<int>(train.GetInt("warmup_steps", o.train.warmup_steps, Range::Between(0, 1e9)));
  o.train.lr_final_fraction =
      train.GetDouble("lr_final_fraction", o.train.lr_final_fraction, Range::Between(0, 1));
  o.train.weight_decay =
      train.GetDouble("weight_decay", o.train.weight_decay, Range::Between(0, 1));
  o.train.ema = train.GetDouble("ema", o.train.ema, Range::Between(0, 1));
  o.train.window_stride = static_cast<int>(
      train.GetInt("window_stride", o.train.window_stride, Range::Between(1, 10000)));
  o.train.seed = train.GetInt("seed", o.train.seed, Range::AtLeast(0));
  o.train.log_every =
      static_cast<int>(train.GetInt("log_every", o.train.log_every, Range::Between(1, 1e9)));
  o.train.mirror = train.GetBool("mirror", o.train.mirror);
  if (train.Has("loss_weights")) {
    const Config weights = train.Section("loss_weights");
    const motion::FeatureLayout layout(/*with_object=*/true);
    o.train.loss_weights.clear();
    for (const std::string& group : weights.Keys()) {
      layout.Get(std::string_view(group));  // throws naming the nearest group
      o.train.loss_weights[group] = weights.GetDouble(group, Range::Between(0, 1000));
    }
  }

  const Config sample = config.Section("sample", true);
  o.sample.max_frames =
      static_cast<int>(sample.GetInt("max_frames", o.sample.max_frames, Range::Between(2, 1e7)));
  o.sample.length_factor =
      sample.GetDouble("length_factor", o.sample.length_factor, Range::Between(0, 100));
  o.sample.stop = sample.GetEnum("stop", {"goal", "rest"}, "goal") == "rest" ? StopRule::kRest
                                                                             : StopRule::kGoal;
  o.sample.rest_motion =
      sample.GetDouble("rest_motion", o.sample.rest_motion, Range::Between(0, 100));
  o.sample.rest_speed = sample.GetDouble("rest_speed", o.sample.rest_speed, Range::Between(0, 100));
  o.sample.rest_time = sample.GetDouble("rest_time", o.sample.rest_time, Range::Between(0, 100));
  o.sample.rest_on_floor = sample.GetBool("rest_on_floor", o.sample.rest_on_floor);
  o.sample.smooth_sigma =
      sample.GetDouble("smooth_sigma", o.sample.smooth_sigma, Range::Between(0, 100));
  o.sample.ground = sample.GetBool("ground", o.sample.ground);
  o.sample.goal_tolerance =
      sample.GetDouble("goal_tolerance", o.sample.goal_tolerance, Range::AtLeast(0));
  o.sample.min_segments = static_cast<int>(
      sample.GetInt("min_segments", o.sample.min_segments, Range::Between(1, 1e6)));
  o.sample.max_batch =
      static_cast<int>(sample.GetInt("max_batch", o.sample.max_batch, Range::Between(1, 1e5)));

  const Config window = config.Section("window", true);
  o.history = static_cast<int>(window.GetInt("history", o.history, Range::Between(1, 10000)));
  o.horizon = static_cast<int>(window.GetInt("horizon", o.horizon, Range::Between(1, 10000)));
  o.remaining_goal = window.GetBool("remaining_goal", o.remaining_goal);

  o.device = config.GetEnum("device", {"cpu", "cuda", "auto"}, o.device);
  o.threads = static_cast<int>(config.GetInt("threads", o.threads, Range::Between(0, 1024)));
  config.CheckNoUnknownKeys();
  o.Validate();
  return o;
}

namespace {
std::string LossWeightsYaml(const std::map<std::string, double>& weights) {
  std::string out;
  for (const auto& [group, w] : weights)
    out += fmt::format("{}{}: {}", out.empty() ? "" : ", ", group, w);
  return out;
}
}  // namespace

std::string GeneratorOptions::ToYaml() const {
  return fmt::format(
      "device: {}\n"
      "threads: {}\n"
      "window: {{history: {}, horizon: {}, remaining_goal: {}}}\n"
      "model: {{architecture: {}, width: {}, heads: {}, global_layers: {}, local_layers: {}, "
      "flat_layers: {}, mlp_ratio: {}, dropout: {}}}\n"
      "diffusion: {{train_steps: {}, ddim_steps: {}, unmask_prob: {}, unmask_fraction: {}, "
      "goal_drop_prob: {}, guidance: {}}}\n"
      "train: {{steps: {}, batch: {}, lr: {}, lr_schedule: {}, warmup_steps: {}, "
      "lr_final_fraction: {}, weight_decay: {}, ema: {}, window_stride: {}, "
      "seed: {}, log_every: {}, mirror: {}, loss_weights: {{{}}}}}\n"
      "sample: {{max_frames: {}, length_factor: {}, stop: {}, goal_tolerance: {}, min_segments: "
      "{}, rest_motion: {}, "
      "rest_speed: {}, rest_time: {}, rest_on_floor: {}, smooth_sigma: {}, ground: {}, max_batch: "
      "{}}}\n",
      device, threads, history, horizon, remaining_goal,
      model.architecture == Architecture::kFlat ? "flat" : "dual", model.width, model.heads,
      model.global_layers, model.local_layers, model.flat_layers, model.mlp_ratio, model.dropout,
      diffusion.train_steps, diffusion.ddim_steps, diffusion.unmask_prob, diffusion.unmask_fraction,
      diffusion.goal_drop_prob, diffusion.guidance, train.steps, train.batch, train.lr,
      train.lr_schedule == LrSchedule::kCosine ? "cosine" : "constant", train.warmup_steps,
      train.lr_final_fraction, train.weight_decay, train.ema, train.window_stride, train.seed,
      train.log_every, train.mirror, LossWeightsYaml(train.loss_weights), sample.max_frames,
      sample.length_factor, sample.stop == StopRule::kRest ? "rest" : "goal", sample.goal_tolerance,
      sample.min_segments, sample.rest_motion, sample.rest_speed, sample.rest_time,
      sample.rest_on_floor, sample.smooth_sigma, sample.ground, sample.max_batch);
}

void GeneratorOptions::Validate() const {
  if (model.width % model.heads != 0) {
    Fail("generator: model.width {} must be a multiple of model.heads {}", model.width,
         model.heads);
  }
  if (diffusion.ddim_steps > diffusion.train_steps) {
    Fail("generator: diffusion.ddim_steps {} must be <= diffusion.train_steps {}",
         diffusion.ddim_steps, diffusion.train_steps);
  }
}

motion::WindowSpec GeneratorOptions::TrainWindows() const {
  return {.history = history, .horizon = horizon, .stride = train.window_stride, .pad = true};
}

motion::WindowSpec GeneratorOptions::SegmentWindows() const {
  return {.history = history, .horizon = horizon, .stride = horizon, .pad = true};
}

}  // namespace dart::generator
