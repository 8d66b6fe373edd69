// The main job: the loop's services started together, embedded in this process (one
// participant, shared memory between them) or each as its own `dart serve` process on this host
// (logs/<service>.log), watched until the orchestrator ends the run, then stopped; the report is
// rebuilt at the end. The run directory (design.md): archive.sqlite, checkpoints/, report/,
// logs/, seeds/, and config.yaml + overrides.txt, what --resume reads again.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dart/orchestrator/orchestrator_service.h"
#include "dart/orchestrator/pipeline_options.h"

namespace dart::orchestrator {

struct RunOptions {
  bool processes = false;              // each service its own process
  std::filesystem::path dart_binary;   // for processes: the `dart` program
  bool progress = true;                // the progress display on stderr
  std::filesystem::path config;        // the configuration the services read (processes)
  std::vector<std::string> overrides;  // and its overrides
};

struct RunSummary {
  Outcome outcome = Outcome::kRunning;
  std::string failure;
  double wall_s = 0;
  nlohmann::json metrics;                  // the report's metrics.json of the task ({} when none)
  double seed_coverage = 0, coverage = 0;  // after the seed elites alone, and at the end
  int64_t seed_elites = 0, elites = 0;
};

// Writes <run_dir>/config.yaml (a copy of `config_file`) and overrides.txt on a new run; throws
// dart::Error when the run directory holds an archive already (use ReadRunConfig + --resume).
void PrepareRunDir(const std::filesystem::path& run_dir, const std::string& config_file,
                   const std::vector<std::string>& overrides);
// The configuration and overrides a run was started with (for --resume).
std::pair<std::filesystem::path, std::vector<std::string>> ReadRunConfig(
    const std::filesystem::path& run_dir);

RunSummary RunPipeline(const PipelineOptions& options, const RunOptions& run);

}  // namespace dart::orchestrator
