// The loop's configuration (configs/pipeline/<file>.yaml, docs/configuration.md has every key):
// a typed, validated reader. Every service of the loop is built from it (pipeline_services.h),
// whether embedded in `dart run` or alone as `dart serve <service> --config FILE`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/dispatch/dispatcher.h"
#include "dart/generator/options.h"
#include "dart/motion/resample.h"
#include "dart/policy_train/dagger.h"
#include "dart/trainer/training_set.h"

namespace dart::orchestrator {

// Algorithm 1's two seed branches.
enum class Feasibility {
  kKinematic,  // KF: rolled out in physics first; its rollout enters the archive when F >= tau_f
  kDynamic,    // DF: enters the archive as it is (its own rollout)
};
const char* ToString(Feasibility f);  // "kinematic", "dynamic"

struct SeedFile {
  std::filesystem::path file;  // absolute (relative names are under shared/)
  Feasibility feasible = Feasibility::kKinematic;
  motion::ImportOptions import;
  std::string tracker_config;  // YAML of tracker option overrides for this seed ("" none)
};

struct PipelineOptions {
  std::string config_file;  // where it was read from
  std::string run_name;
  std::filesystem::path run_dir;  // <run.dir>/<run.name>
  std::string task;

  // Seeds (Algorithm 1, lines 1-7).
  bool authored_seeds = true;        // the task's default seed set (dart seeds make), KF
  std::string seeds_config;          // its options, under configs/
  std::vector<SeedFile> seed_files;  // more seeds, each kinematic or dynamic

  // The loop (lines 9-17).
  int generations = 1;
  int iterations = 2;  // per generation
  int samples = 8;     // N_sampled per iteration
  uint64_t seed = 1;   // goal draws and candidate noise

  // Generator and trainer.
  generator::GeneratorOptions generator;
  int pretrain_steps = 200;
  int train_steps = 50;     // per iteration, warm started; 0: no retraining (the baseline)
  int generator_batch = 8;  // candidates per batched generation
  int max_per_bin = 4;      // training set balancing
  // Which clip of each elite the generator learns from: its rollout (the paper) or its reference.
  trainer::ClipSource generator_clips = trainer::ClipSource::kRollout;
  // The tracker step of each generation with the `policy` tracker (trainer.policy): DAgger
  // rounds warm started from the latest policy, on the training set's rollouts.
  policy_train::DaggerOptions policy_training;

  // Evaluation.
  std::string tracker = "wbc";
  std::string tracker_config;     // YAML of the tracker's option overrides for generated clips
  std::string fitness_config;     // path
  double tau_f = 1e-3;            // the task's threshold from the fitness config
  std::string curriculum_config;  // path ("" = the default)
  int evaluators = 1;             // evaluator services `dart run` starts
  int workers = 0;                // worker threads each (0 = cores / evaluators)

  dispatch::DispatcherOptions dispatch;
  double goal_timeout_s = 60;        // a goal request unanswered this long is sent again
  double train_timeout_s = 3600;     // a training request unanswered this long fails the run
  double candidate_timeout_s = 900;  // candidates missing this long after the goals are failed
  bool deterministic = false;        // archives identical however the services are spread

  int domain = 0;
  std::string profile = "loopback";

  // Reads and checks every key; unknown keys are errors naming the nearest one. $DART_DOMAIN
  // overrides dds.domain.
  static PipelineOptions FromConfig(const Config& cfg);
  static PipelineOptions Load(const std::string& path, const std::vector<std::string>& overrides);
};

}  // namespace dart::orchestrator
