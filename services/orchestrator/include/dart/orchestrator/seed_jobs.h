// Algorithm 1's seeds (lines 1-7) as messages, without DDS: the task's authored seed set and the
// configured seed files, each kinematically feasible one an EvalJob (rolled out like any
// candidate; archived when F >= tau_f) and each dynamically feasible one the EvalResult that
// imports it into the archive as it is. The orchestrator sends them; the pool benchmark
// (benchmarks/pool_bench.cc) evaluates the same jobs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/orchestrator/pipeline_options.h"
#include "eval.h"

namespace dart::orchestrator {

// The EvalJob of a seed clip: the run's task, tracker and tau_f, the clip's own goal, job id
// seed:<task>:<content hash> (archive::ClipJobId: a restarted seeding finds the results it has).
dart::msg::EvalJob SeedJob(const PipelineOptions& options, const motion::Clip& clip,
                           const std::string& tracker_config, uint32_t generator_version);

struct SeedMessages {
  std::vector<dart::msg::EvalJob> kinematic;   // KF: jobs for the dispatcher
  std::vector<dart::msg::EvalResult> dynamic;  // DF: imported records for the archive
  size_t authored = 0;                         // of the kinematic ones, from the authored set
  bool reused = false;                         // the authored set was in the run folder already
};

// The run's seeds: the authored set (written to <run_dir>/seeds once, reused after) and
// options.seed_files. Throws dart::Error for a seed that cannot be read or imported.
SeedMessages LoadSeeds(const PipelineOptions& options, uint32_t generator_version);

}  // namespace dart::orchestrator
