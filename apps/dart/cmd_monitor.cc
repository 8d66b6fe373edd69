// dart monitor: lists the live services (from their ServiceStatus) and the DDS graph (from
// discovery) of one domain, with message rates for the topics whose types dart knows; with
// --pipeline, the loop instead (the orchestrator's PipelineState and the archive's ArchiveStats:
// generation, iteration, phase, jobs, coverage, each worker's jobs and the age of its oldest).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "bus_options.h"
#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/dds/participant.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/monitor/graph_monitor.h"
#include "dart/orchestrator/pipeline_watch.h"

namespace dart::cli {

namespace {
struct MonitorArgs {
  int domain = -1;
  std::string profile = "default";
  bool once = false;
  bool watch = false;
  bool json = false;
  double window_s = 2.0;
  double duration_s = 0.0;
  bool pipeline = false;
  std::string run;
};

// The loop's view, printed once after the window or refreshed every second.
void MonitorPipeline(const MonitorArgs& args, int domain) {
  auto participant = dds::Participant::Create(
      {.domain_id = domain, .profile = args.profile, .name = "dart monitor --pipeline"});
  orchestrator::PipelineWatcher watcher(participant, args.run);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto print = [&] {
    const orchestrator::PipelineView view = watcher.View();
    // The run's own elapsed time when the orchestrator says when it started.
    const double run_s =
        view.state && view.state->started_ns() > 0
            ? static_cast<double>(view.state->updated_ns() - view.state->started_ns()) * 1e-9
            : elapsed();
    fmt::print("{}", orchestrator::ProgressText(view, run_s));
    std::fflush(stdout);
  };
  if (args.once) {
    dds::ShutdownSignal::WaitFor(
        std::chrono::milliseconds(static_cast<int64_t>(args.window_s * 1000)));
    print();
    return;
  }
  while (!dds::ShutdownSignal::WaitFor(std::chrono::seconds(1))) {
    fmt::print("\033[2J\033[H");
    print();
    if (args.duration_s > 0 && elapsed() >= args.duration_s) break;
  }
}
}  // namespace

void AddMonitorCommand(CLI::App& app) {
  auto args = std::make_shared<MonitorArgs>();
  auto* cmd = app.add_subcommand("monitor", "Show the live services and the DDS graph of a domain");
  cmd->add_option("--domain", args->domain, "DDS domain id (default: $DART_DOMAIN or 0)")
      ->check(Between(0, dds::kMaxDomainId));
  cmd->add_option("--profile", args->profile,
                  "DDS profile: default, loopback, discovery_server or FILE.xml[#name]")
      ->capture_default_str();
  AddDiscoveryServerOption(cmd);
  auto* once =
      cmd->add_flag("--once", args->once, "Listen for --window seconds, print once and exit");
  cmd->add_flag("--watch", args->watch,
                "Keep a live terminal view, redrawn every second until Ctrl-C or --duration "
                "(what the monitor does without --once)")
      ->excludes(once);
  cmd->add_flag("--json", args->json, "Print one JSON object per refresh");
  cmd->add_option("--window", args->window_s, "Discovery window of --once, seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", args->duration_s,
                  "Without --once: stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--pipeline", args->pipeline,
                "Show the loop (dart run) instead of the graph: generation, iteration, jobs, "
                "coverage, jobs per worker and their age (profile loopback unless --profile)");
  cmd->add_option("--run", args->run, "With --pipeline: only this run (default: any)");
  cmd->callback([args, cmd] {
    const int domain = args->domain >= 0 ? args->domain : dds::DomainIdFromEnv(0);
    dds::ShutdownSignal::Install();
    if (args->pipeline) {
      // The loop's configurations use the loopback profile: so does its monitor unless told.
      if (cmd->count("--profile") == 0) args->profile = "loopback";
      MonitorPipeline(*args, domain);
      return;
    }
    monitor::GraphMonitor graph({.domain_id = domain, .profile = args->profile});
    auto print = [&] {
      const monitor::GraphSnapshot snap = graph.Snapshot();
      if (args->json) {
        fmt::print("{}\n", monitor::ToJson(snap).dump());
      } else {
        fmt::print("{}\n", monitor::ToText(snap));
      }
      std::fflush(stdout);
    };
    if (args->once) {
      dds::ShutdownSignal::WaitFor(
          std::chrono::milliseconds(static_cast<int64_t>(args->window_s * 1000)));
      print();
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    while (!dds::ShutdownSignal::WaitFor(std::chrono::seconds(1))) {
      if (!args->json) fmt::print("\033[2J\033[H");  // clear the terminal between refreshes
      print();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (args->duration_s > 0 && elapsed >= args->duration_s) break;
    }
  });
}

}  // namespace dart::cli
