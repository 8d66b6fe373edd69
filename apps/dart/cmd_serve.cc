// dart serve <kind>: runs one service on its own, the same Service class that `dart run` embeds.
// Kinds: the loop's services (archive, trainer, generator, evaluator, orchestrator: built from a
// pipeline configuration, dart/orchestrator/pipeline_services.h), the monitor, and the stand-ins
// of services/demo (heartbeat, echo, probe). Exits 0 after SIGINT/SIGTERM once every service has
// published `finalized`; the orchestrator exits by itself when its run ends (0 done or stopped,
// 1 failed).
#include <fmt/format.h>

#include <functional>
#include <map>

#include "bus_options.h"
#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/demo/demo_services.h"
#include "dart/monitor/monitor_service.h"
#include "dart/orchestrator/orchestrator_service.h"
#include "dart/orchestrator/pipeline_services.h"

namespace dart::cli {

namespace {
struct ServeArgs {
  std::string kind;
  std::string id;
  int domain = -1;
  std::string profile;  // "" = the pipeline's (loop services) or "default"
  std::string target;
  int period_ms = 200;
  double duration_s = 0;
  std::string config;  // pipeline configuration of the loop's services
  std::vector<std::string> overrides;
  int workers = 0;
  int index = 0;
};

// What `dart serve` runs: the service and where.
struct Served {
  std::unique_ptr<dds::Service> service;
  int domain = 0;
  std::string profile;
};

using Factory = std::function<Served(const ServeArgs&)>;

int Domain(const ServeArgs& a) { return a.domain >= 0 ? a.domain : dds::DomainIdFromEnv(0); }
std::string Profile(const ServeArgs& a) { return a.profile.empty() ? "default" : a.profile; }

// A service of the loop, from the pipeline configuration.
Factory PipelineFactory(const std::string& name) {
  return [name](const ServeArgs& a) {
    orchestrator::PipelineOptions o = orchestrator::PipelineOptions::Load(
        a.config.empty() ? ConfigPath("pipeline/default.yaml").string() : a.config, a.overrides);
    if (a.workers > 0) o.workers = a.workers;
    if (a.domain >= 0) o.domain = a.domain;
    if (!a.profile.empty()) o.profile = a.profile;
    return Served{orchestrator::MakePipelineService(o, name, a.index, a.id), o.domain, o.profile};
  };
}

// The explicit registry of service kinds.
const std::map<std::string, Factory>& ServiceKinds() {
  static const std::map<std::string, Factory> kinds = [] {
    std::map<std::string, Factory> k = {
        {"heartbeat",
         [](const ServeArgs& a) {
           return Served{std::make_unique<demo::HeartbeatService>(
                             dds::ServiceOptions{.id = a.id, .kind = "heartbeat"}),
                         Domain(a), Profile(a)};
         }},
        {"echo",
         [](const ServeArgs& a) {
           return Served{
               std::make_unique<demo::EchoService>(dds::ServiceOptions{.id = a.id, .kind = "echo"}),
               Domain(a), Profile(a)};
         }},
        {"probe",
         [](const ServeArgs& a) {
           return Served{std::make_unique<demo::ProbeService>(
                             dds::ServiceOptions{.id = a.id, .kind = "probe"},
                             demo::ProbeOptions{.target = a.target,
                                                .period = std::chrono::milliseconds(a.period_ms)}),
                         Domain(a), Profile(a)};
         }},
        {"monitor",
         [](const ServeArgs& a) {
           return Served{
               std::make_unique<monitor::MonitorService>(
                   dds::ServiceOptions{.id = a.id, .kind = "monitor"},
                   monitor::MonitorOptions{.domain_id = Domain(a), .profile = Profile(a)}),
               Domain(a), Profile(a)};
         }},
    };
    for (const std::string& name : orchestrator::PipelineServiceNames()) {
      k.emplace(name, PipelineFactory(name));
    }
    return k;
  }();
  return kinds;
}
}  // namespace

void AddServeCommand(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve", "Run one service in this process");
  std::vector<std::string> names;
  for (const auto& [name, factory] : ServiceKinds()) names.push_back(name);
  cmd->add_option("kind", args->kind, "Service kind")->required()->check(CLI::IsMember(names));
  cmd->add_option("--id", args->id,
                  "Service id (default: <kind>-<host>-<pid>; loop services "
                  "<run>/<kind>)");
  cmd->add_option("--domain", args->domain,
                  "DDS domain id (default: the pipeline's, $DART_DOMAIN or 0)")
      ->check(Between(0, dds::kMaxDomainId));
  cmd->add_option("--profile", args->profile,
                  "DDS profile: default, loopback, discovery_server or FILE.xml[#name] (default: "
                  "the pipeline's, else default)");
  AddDiscoveryServerOption(cmd);
  cmd->add_option("-c,--config", args->config,
                  "Loop services: the pipeline YAML (default configs/pipeline/default.yaml)");
  cmd->add_option("--set", args->overrides, "Loop services: override a pipeline key")->take_all();
  cmd->add_option("--workers", args->workers, "evaluator: worker threads (default: cores)")
      ->check(Between(1, 1024));
  cmd->add_option("--index", args->index, "evaluator: its number in the run's ids")
      ->capture_default_str()
      ->check(Between(0, 100000));
  cmd->add_option("--target", args->target, "probe: the worker id its jobs are addressed to");
  cmd->add_option("--period-ms", args->period_ms, "probe: milliseconds between jobs")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", args->duration_s, "Stop after this many seconds (0: on signal)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    // Before any DDS thread exists, so that the handlers are in place for the whole run.
    dds::ShutdownSignal::Install();
    Served served = ServiceKinds().at(args->kind)(*args);
    dds::ServiceRunner runner(
        {.domain_id = served.domain,
         .profile = served.profile,
         .name = fmt::format("dart serve {} ({})", args->kind, served.service->id())});
    auto* orchestrator = dynamic_cast<orchestrator::OrchestratorService*>(served.service.get());
    runner.Add(std::move(served.service));
    if (orchestrator == nullptr) {
      runner.Run(args->duration_s);
      return;
    }
    // The orchestrator ends with its run.
    runner.Start();
    const auto start = std::chrono::steady_clock::now();
    orchestrator::Outcome outcome = orchestrator::Outcome::kRunning;
    while (outcome == orchestrator::Outcome::kRunning && !dds::ShutdownSignal::Requested()) {
      outcome = orchestrator->WaitUntilFinished(std::chrono::milliseconds(200));
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (args->duration_s > 0 && s >= args->duration_s) break;
    }
    const std::string failure = orchestrator->failure();
    runner.Stop();
    if (outcome == orchestrator::Outcome::kFailed) Fail("the run failed: {}", failure);
  });
}

}  // namespace dart::cli
