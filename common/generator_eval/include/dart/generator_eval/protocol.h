// The paper's Table II protocol, kinematic and in physics (docs/generator.md, "The Table II
// protocol"): train each generator variant on the same clips with the same options, sample one
// clip per novel goal (drawn from the region the seeds span: goals.h), score the kinematic clips
// (G.Err, success, straightness, path, H-o: dart/generator/ablation.h), track every clip with the
// default tracker in MuJoCo (tracked to the end, the goal reached in physics, fitness), and measure
// the clips' kinematic quality beside the seeds' (quality.h). Checkpoints along the training of a
// variant give the curve of G.Err, success and tracked share against training time.
// `dart generator ablate` and `dart generator evaluate` front it.
//
//   ProtocolOptions o;  o.goals = 20;  o.seed = 2;  o.eval_every = 2000;
//   ProtocolResult r = RunProtocol(seeds, *task, robot, base_options, o);
//   WriteFile(dir / "ablation.md", ProtocolMarkdown(r));
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/fitness/fitness_options.h"
#include "dart/generator/ablation.h"
#include "dart/generator/generator.h"
#include "dart/generator/options.h"
#include "dart/generator_eval/goals.h"
#include "dart/generator_eval/quality.h"
#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task.h"

namespace dart::generator_eval {

// ---- Variants (an explicit registry) ---------------------------------------------------------

// dual (the dual-branch model), dual_no_unmask (unmask_prob 0), flat (single stream).
const std::vector<std::string>& VariantNames();
// `base` with the variant's architecture and unmasking; throws dart::Error naming the nearest
// registered name for an unknown one.
generator::GeneratorOptions VariantOptions(const std::string& name,
                                           const generator::GeneratorOptions& base);

// The paper's Table II rows (humanoid_dart.tex, tab:ablations), quoted for comparison beside
// ours; `variant` is the registry name of the matching variant.
struct PaperRow {
  std::string variant;
  std::string label;
  double goal_error, success, straightness, path_length, hand_object;
};
const std::vector<PaperRow>& PaperTableII();

// ---- Evaluating one generator on a goal set --------------------------------------------------

struct EvalOptions {
  double success_radius = 0.2;  // m (task units): Succ. = share of clips within it
  bool physics = true;          // track every clip in MuJoCo
  std::string tracker = "wbc";
  std::string tracker_config;  // YAML of the tracker's options ("" = its defaults)
  fitness::FitnessOptions fitness;
  bool quality = true;  // the kinematic quality of every clip
  int threads = 1;      // rollouts and quality checks run on this many threads
};

// One generated clip in physics (tracking::EvaluateReference with the tracker above).
struct PhysicsOutcome {
  std::string error;       // "" when evaluated; otherwise why not (the other fields are then empty)
  bool completed = false;  // tracked to the end: no fall, no simulation error
  bool fell = false;
  std::string reason;  // why it ended early
  double tracked_s = 0.0, clip_s = 0.0;
  double fitness = 0.0, product = 0.0;
  bool elite = false;             // gate passed and fitness >= tau_f (the task's)
  Eigen::VectorXd achieved_goal;  // the goal the rollout reached (what the loop relabels with)
  double goal_error = 0.0;        // |achieved_goal - requested goal|; NaN without a goal
  bool success = false;           // completed and goal_error <= success radius
  double box_lift = 0.0;          // m, the box's highest centre above its start in physics
  double wall_s = 0.0;
  nlohmann::json ToJson() const;
};

struct GoalResult {
  Eigen::VectorXd goal;
  int frames = 0;
  double duration_s = 0.0;
  int segments = 0;
  generator::ClipMetrics kinematic;
  std::optional<PhysicsOutcome> physics;
  std::optional<ClipQuality> quality;
  nlohmann::json ToJson() const;
};

struct EvalSummary {
  int clips = 0;
  generator::MetricsSummary kinematic;  // G.Err, Succ., Strt., Path, H-o of the kinematic clips
  double mean_frames = 0.0;
  double mean_duration_s = 0.0;
  bool has_physics = false;
  double tracked_share = 0.0;       // tracked to the end
  double physics_goal_error = 0.0;  // mean over clips whose rollout reached a goal (NaN if none)
  double physics_success = 0.0;     // tracked to the end and within the success radius
  double elite_share = 0.0;
  double mean_fitness = 0.0;
  double mean_tracked_s = 0.0;
  std::optional<ClipQuality> quality;  // means
  // Time (s): sampling the clips (wall), tracking them and measuring their quality (wall time
  // summed over the threads that did it).
  double sample_s = 0.0, physics_s = 0.0, quality_s = 0.0;
  nlohmann::json ToJson() const;
};

struct EvalSet {
  uint64_t seed = 0;  // goals (ProtocolGoals) and samples (clip i: seed + i)
  std::vector<GoalResult> results;
  std::vector<motion::Clip> clips;  // the generated clips, with body poses
  EvalSummary summary;
};

// Samples one clip per goal (GenerateBatch; start: the training clips' first frames in turn,
// seed + i for clip i), computes its body poses, scores it and, as the options say, tracks it
// and measures its quality. `on_clip(done, total)` after each clip's physics and quality.
EvalSet EvaluateGenerator(const generator::Generator& gen, const tasks::Task& task,
                          const robot::RobotModel& robot, const std::vector<Eigen::VectorXd>& goals,
                          uint64_t seed, const EvalOptions& options,
                          const std::function<void(int, int)>& on_clip = {});

// The same measures on clips that were not generated (the seeds: their own goals).
EvalSet EvaluateClips(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                      const robot::RobotModel& robot, const EvalOptions& options);

// ---- The protocol ----------------------------------------------------------------------------

struct ProtocolOptions {
  std::vector<std::string> variants = VariantNames();
  int goals = 20;
  GoalSet goal_set = GoalSet::kSeedSpan;  // where the goals are drawn from (goals.h)
  // seed_span: the goals that span it (RunProtocol's default: the training clips' own, which for
  // physics rollouts differ from the kinematic seeds'; EvaluateTrained's: the seed clips').
  std::optional<std::vector<Eigen::VectorXd>> span_goals;
  uint64_t seed = 2;                  // the goal set reported
  std::optional<uint64_t> tune_seed;  // a second goal set (the one tuned on), also evaluated
  int eval_every = 0;                 // steps between checkpoint evaluations (0: at the end only)
  std::vector<std::string> curve_variants = {"dual"};  // variants evaluated along the training
  EvalOptions eval;
  bool evaluate_seeds = true;  // the same measures on the training clips
  // Checkpoints (<variant>.pt) and clips (<variant>/goal_NN.npz) go here; "" keeps nothing.
  std::filesystem::path output;
};

struct CurvePoint {
  int step = 0;
  double train_s = 0.0;  // training wall time up to this checkpoint (evaluations excluded)
  EvalSummary summary;   // on the reported goal set
};

struct VariantResult {
  std::string name;
  generator::TrainReport train;
  double train_s = 0.0;  // training wall time, evaluations excluded
  int steps = 0;
  int64_t parameters = 0;
  std::vector<CurvePoint> curve;  // with eval_every, for curve_variants (the last: the end)
  EvalSet report;
  std::optional<EvalSet> tune;
};

struct ProtocolResult {
  std::string task;
  int training_clips = 0;
  generator::GeneratorOptions base;
  ProtocolOptions options;
  GoalRegion region;  // where goals and tune_goals were drawn from
  std::vector<Eigen::VectorXd> goals, tune_goals;
  std::optional<EvalSet> seeds;  // the training clips themselves
  std::vector<VariantResult> variants;
};

// What the protocol reports while it runs (all optional).
struct ProtocolObserver {
  std::function<void(const std::string& variant, int step, int steps)> on_train_step;
  std::function<void(const std::string& variant, const std::string& what)> on_stage;
  std::function<void(const VariantResult&)> on_variant;
};

// Trains every variant on `clips` (options `base` with the variant's changes) and evaluates it;
// throws dart::Error for an unknown variant, a task without a box or bad options.
ProtocolResult RunProtocol(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                           const robot::RobotModel& robot, const generator::GeneratorOptions& base,
                           const ProtocolOptions& options, const ProtocolObserver& observer = {});

// A generator trained elsewhere through the same evaluation (the sampler options as the generator
// has them): one variant row named `name`; the seeds' rows when `seeds` is not empty (and
// evaluate_seeds). The seed_span goal set needs `seeds` (their goals define it). The options'
// variants, eval_every and output are not used.
ProtocolResult EvaluateTrained(const generator::Generator& gen, const std::string& name,
                               const std::vector<motion::Clip>& seeds, const tasks::Task& task,
                               const robot::RobotModel& robot, const ProtocolOptions& options,
                               const ProtocolObserver& observer = {});

// ---- Reports ---------------------------------------------------------------------------------

// ablation.md: the setting, the kinematic table with the paper's rows, the physics table, the
// quality table (seeds first), the tuning set's rows, and the curve points.
std::string ProtocolMarkdown(const ProtocolResult& result);
// Everything, per clip included.
nlohmann::json ProtocolJson(const ProtocolResult& result);
// G.Err (m), success and tracked share against training minutes for one variant's curve; throws
// dart::Error when it has no point or the file cannot be written.
void WriteCurvePng(const VariantResult& variant, const std::filesystem::path& path,
                   const std::string& title);

}  // namespace dart::generator_eval
