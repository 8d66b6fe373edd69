// dart run: the main job, Algorithm 1 of the paper as services over DDS (docs/pipeline.md):
// every service embedded in this process (the default) or, with --processes, each as its own
// `dart serve` process on this host. The run directory is runs/<run.name>/ (archive.sqlite,
// checkpoints/, report/, logs/, seeds/); --resume RUN_DIR continues a run from its last
// completed step. The work lives in dart::orchestrator (pipeline_run.h); this is its front.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "bus_options.h"
#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/core/paths.h"
#include "dart/core/version.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/orchestrator/pipeline_run.h"

namespace dart::cli {
namespace fs = std::filesystem;

void AddRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Run the main job: the loop of Algorithm 1 as services (embedded or --processes)");
  struct Args {
    std::string config, task, resume;
    std::vector<std::string> overrides;
    bool processes = false, no_progress = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("-c,--config", args->config,
                  "Pipeline YAML (default configs/pipeline/default.yaml)");
  cmd->add_option("--set", args->overrides, "Override a key, e.g. --set loop.iterations=3")
      ->take_all();
  cmd->add_option("--task", args->task, "The task (overrides the config's task:)");
  cmd->add_option("--resume", args->resume,
                  "Continue the run in RUN_DIR from its last completed step (with the "
                  "configuration it started with)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--processes", args->processes,
                "Each service as its own process on this host (logs/<service>.log)");
  cmd->add_flag("--no-progress", args->no_progress, "No progress display");
  AddDiscoveryServerOption(cmd);
  cmd->get_option("--resume")->excludes("--config")->excludes("--task")->excludes("--set");
  cmd->callback([args] {
    dds::ShutdownSignal::Install();
    std::string config;
    std::vector<std::string> overrides;
    if (!args->resume.empty()) {
      const fs::path dir = fs::absolute(args->resume).lexically_normal();
      auto [file, saved] = orchestrator::ReadRunConfig(dir);
      config = file.string();
      overrides = saved;
      // The run lives where it was found, whatever its configuration said.
      overrides.push_back("run.dir=" + dir.parent_path().string());
      overrides.push_back("run.name=" + dir.filename().string());
    } else {
      config = args->config.empty() ? ConfigPath("pipeline/default.yaml").string() : args->config;
      overrides = args->overrides;
      if (!args->task.empty()) overrides.push_back("task=" + args->task);
    }
    const orchestrator::PipelineOptions options =
        orchestrator::PipelineOptions::Load(config, overrides);
    if (args->resume.empty()) {
      orchestrator::PrepareRunDir(options.run_dir, config, overrides);
      config = (options.run_dir / "config.yaml").string();
    }
    SetupLogging(spdlog::level::to_string_view(spdlog::get_level()).data(),
                 (options.run_dir / "logs" / "run.log").string());
    spdlog::info(
        "{}: run '{}' ({}) in {}, task {}, {} generation(s) x {} iteration(s) x {} "
        "samples, domain {}{}",
        BuildDescription(), options.run_name, args->processes ? "processes" : "embedded",
        options.run_dir.string(), options.task, options.generations, options.iterations,
        options.samples, options.domain, args->resume.empty() ? "" : ", resumed");
    orchestrator::RunOptions run;
    run.processes = args->processes;
    run.progress = !args->no_progress;
    run.config = config;
    run.overrides = overrides;
    std::error_code ec;
    run.dart_binary = fs::read_symlink("/proc/self/exe", ec);
    const orchestrator::RunSummary s = orchestrator::RunPipeline(options, run);
    fmt::print(
        "run '{}' {} in {:.1f} s: {} elites ({} from seeds), coverage {:.3f}% (seeds alone "
        "{:.3f}%), report in {}\n",
        options.run_name, orchestrator::ToString(s.outcome), s.wall_s, s.elites, s.seed_elites,
        100 * s.coverage, 100 * s.seed_coverage, (options.run_dir / "report").string());
    if (s.outcome == orchestrator::Outcome::kFailed) Fail("the run failed: {}", s.failure);
  });
}

}  // namespace dart::cli
