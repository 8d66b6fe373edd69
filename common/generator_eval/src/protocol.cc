// The Table II protocol: every variant trained on the same clips, evaluated on the same goals.
#include "dart/generator_eval/protocol.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/features.h"

namespace dart::generator_eval {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The end of a variant (trained or loaded, its reported goals evaluated): the tuning goals
// evaluated, its clips written, the observer told, the result kept.
void FinishVariant(const generator::Generator& gen, const tasks::Task& task,
                   const robot::RobotModel& robot, const ProtocolOptions& options,
                   const ProtocolObserver& observer, VariantResult v, ProtocolResult& result) {
  if (options.tune_seed) {
    if (observer.on_stage) observer.on_stage(v.name, "evaluating on the tuning goals");
    v.tune =
        EvaluateGenerator(gen, task, robot, result.tune_goals, *options.tune_seed, options.eval);
  }
  if (!options.output.empty()) {
    const std::filesystem::path dir = options.output / v.name;
    std::filesystem::create_directories(dir);
    for (size_t i = 0; i < v.report.clips.size(); ++i) {
      motion::WriteClipNpz(v.report.clips[i], dir / fmt::format("goal_{:02d}.npz", i));
    }
  }
  if (observer.on_variant) observer.on_variant(v);
  result.variants.push_back(std::move(v));
}

}  // namespace

ProtocolResult RunProtocol(const std::vector<motion::Clip>& clips, const tasks::Task& task,
                           const robot::RobotModel& robot, const generator::GeneratorOptions& base,
                           const ProtocolOptions& options, const ProtocolObserver& observer) {
  if (!task.has_box()) {
    Fail("generator protocol: task {} has no box; the Table II metrics need one", task.name());
  }
  if (clips.empty()) Fail("generator protocol: no training clips");
  if (options.variants.empty()) Fail("generator protocol: no variants to run");
  if (options.eval_every < 0) {
    Fail("generator protocol: eval_every must be >= 0 steps, got {}", options.eval_every);
  }
  for (const std::string& v : options.variants) VariantOptions(v, base);  // names checked first
  for (const std::string& v : options.curve_variants) VariantOptions(v, base);
  base.Validate();

  ProtocolResult result;
  result.task = task.name();
  result.training_clips = static_cast<int>(clips.size());
  result.base = base;
  result.options = options;
  result.region = MakeGoalRegion(task, options.goal_set,
                                 options.span_goals ? *options.span_goals : SeedGoals(task, clips));
  result.goals = ProtocolGoals(task, result.region, options.goals, options.seed);
  if (options.tune_seed) {
    result.tune_goals = ProtocolGoals(task, result.region, options.goals, *options.tune_seed);
  }
  const auto stage = [&](const std::string& variant, const std::string& what) {
    if (observer.on_stage) observer.on_stage(variant, what);
  };
  if (!options.output.empty()) std::filesystem::create_directories(options.output);

  if (options.evaluate_seeds) {
    stage("seeds", "evaluating the training clips");
    result.seeds = EvaluateClips(clips, task, robot, options.eval);
  }

  for (const std::string& name : options.variants) {
    VariantResult v;
    v.name = name;
    const generator::GeneratorOptions vo = VariantOptions(name, base);
    generator::Generator gen(vo, motion::FrameFeatures::FromJointTable(robot.joints(), true), task);
    v.parameters = gen.parameter_count();
    v.steps = vo.train.steps;
    const bool curve = options.eval_every > 0 && Contains(options.curve_variants, name);
    double eval_s = 0.0;
    const auto t0 = Clock::now();
    stage(name, fmt::format("training {} steps", v.steps));
    v.train = gen.Train(clips, task, [&](int step, double) {
      if (observer.on_train_step) observer.on_train_step(name, step, v.steps);
      if (!curve || step % options.eval_every != 0 || step >= v.steps) return;
      const auto e0 = Clock::now();
      const double train_s = Seconds(t0) - eval_s;
      stage(name, fmt::format("evaluating the checkpoint at step {}", step));
      EvalSet set = EvaluateGenerator(gen, task, robot, result.goals, options.seed, options.eval);
      v.curve.push_back({step, train_s, set.summary});
      if (!options.output.empty()) {
        gen.Save(options.output / fmt::format("{}_step{:06d}.pt", name, step));
      }
      eval_s += Seconds(e0);
      stage(name, fmt::format("step {}: G.Err {:.3f} m, success {:.2f}, tracked {:.2f}", step,
                              set.summary.kinematic.goal_error, set.summary.kinematic.success,
                              set.summary.tracked_share));
    });
    v.train_s = Seconds(t0) - eval_s;
    if (!options.output.empty()) gen.Save(options.output / (name + ".pt"));
    stage(name, "evaluating on the reported goals");
    v.report = EvaluateGenerator(gen, task, robot, result.goals, options.seed, options.eval);
    if (curve) v.curve.push_back({v.steps, v.train_s, v.report.summary});
    FinishVariant(gen, task, robot, options, observer, std::move(v), result);
  }
  return result;
}

ProtocolResult EvaluateTrained(const generator::Generator& gen, const std::string& name,
                               const std::vector<motion::Clip>& seeds, const tasks::Task& task,
                               const robot::RobotModel& robot, const ProtocolOptions& options,
                               const ProtocolObserver& observer) {
  if (!task.has_box()) {
    Fail("generator protocol: task {} has no box; the Table II metrics need one", task.name());
  }
  if (gen.task_name() != task.name()) {
    Fail("generator protocol: the generator was trained for task {}, not {}", gen.task_name(),
         task.name());
  }
  const auto stage = [&](const std::string& variant, const std::string& what) {
    if (observer.on_stage) observer.on_stage(variant, what);
  };
  ProtocolResult result;
  result.task = task.name();
  result.training_clips = static_cast<int>(gen.start_frames().size());
  result.base = gen.options();
  result.options = options;
  result.options.variants = {name};
  result.options.eval_every = 0;
  if (options.goal_set == GoalSet::kSeedSpan && seeds.empty() && !options.span_goals) {
    Fail(
        "generator protocol: the goal set seed_span is the region the seed clips span; give the "
        "seed clips (dart generator evaluate --clips) or use the goal set seed_range");
  }
  result.region = MakeGoalRegion(task, options.goal_set,
                                 options.span_goals ? *options.span_goals : SeedGoals(task, seeds));
  result.goals = ProtocolGoals(task, result.region, options.goals, options.seed);
  if (options.tune_seed) {
    result.tune_goals = ProtocolGoals(task, result.region, options.goals, *options.tune_seed);
  }
  if (!seeds.empty() && options.evaluate_seeds) {
    stage("seeds", "evaluating the seed clips");
    result.seeds = EvaluateClips(seeds, task, robot, options.eval);
  }
  VariantResult v;
  v.name = name;
  v.parameters = gen.parameter_count();
  v.steps = gen.trained_steps();
  stage(name, "evaluating on the reported goals");
  v.report = EvaluateGenerator(gen, task, robot, result.goals, options.seed, options.eval);
  FinishVariant(gen, task, robot, options, observer, std::move(v), result);
  return result;
}

}  // namespace dart::generator_eval
