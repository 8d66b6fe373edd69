// dart serve <kind>: runs one service on its own, the same Service class that `dart run` embeds.
// Kinds that exist so far: monitor, heartbeat, echo, probe (demo services of
// dart/dds/demo_services.h). The pipeline services (archive, generator, evaluator, trainer,
// orchestrator) register here as they are written. Exits 0 after SIGINT/SIGTERM once every
// service has published `finalized`.
#include <fmt/format.h>

#include <functional>
#include <map>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/dds/demo_services.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/monitor/monitor_service.h"

namespace dart::cli {

namespace {
struct ServeArgs {
  std::string kind;
  std::string id;
  int domain = -1;
  std::string profile = "default";
  std::string target;
  int period_ms = 200;
  double duration_s = 0;
};

using Factory = std::function<std::unique_ptr<dds::Service>(const ServeArgs&, int domain)>;

// The explicit registry of service kinds.
const std::map<std::string, Factory>& ServiceKinds() {
  static const std::map<std::string, Factory> kinds = {
      {"heartbeat",
       [](const ServeArgs& a, int) {
         return std::make_unique<dds::HeartbeatService>(
             dds::ServiceOptions{.id = a.id, .kind = "heartbeat"});
       }},
      {"echo",
       [](const ServeArgs& a, int) {
         return std::make_unique<dds::EchoService>(dds::ServiceOptions{.id = a.id, .kind = "echo"});
       }},
      {"probe",
       [](const ServeArgs& a, int) {
         return std::make_unique<dds::ProbeService>(
             dds::ServiceOptions{.id = a.id, .kind = "probe"},
             dds::ProbeOptions{.target = a.target,
                               .period = std::chrono::milliseconds(a.period_ms)});
       }},
      {"monitor",
       [](const ServeArgs& a, int domain) {
         return std::make_unique<monitor::MonitorService>(
             dds::ServiceOptions{.id = a.id, .kind = "monitor"},
             monitor::MonitorOptions{.domain_id = domain, .profile = a.profile});
       }},
  };
  return kinds;
}
}  // namespace

void AddServeCommand(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve", "Run one service in this process");
  std::vector<std::string> names;
  for (const auto& [name, factory] : ServiceKinds()) names.push_back(name);
  cmd->add_option("kind", args->kind, "Service kind")->required()->check(CLI::IsMember(names));
  cmd->add_option("--id", args->id, "Service id (default: <kind>-<host>-<pid>)");
  cmd->add_option("--domain", args->domain, "DDS domain id (default: $DART_DOMAIN or 0)")
      ->check(Between(0, dds::kMaxDomainId));
  cmd->add_option("--profile", args->profile,
                  "DDS profile: default, loopback, discovery_server or FILE.xml[#name]")
      ->capture_default_str();
  cmd->add_option("--target", args->target, "probe: the worker id its jobs are addressed to");
  cmd->add_option("--period-ms", args->period_ms, "probe: milliseconds between jobs")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", args->duration_s, "Stop after this many seconds (0: on signal)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    const int domain = args->domain >= 0 ? args->domain : dds::DomainIdFromEnv(0);
    // Before any DDS thread exists, so that the handlers are in place for the whole run.
    dds::ShutdownSignal::Install();
    auto service = ServiceKinds().at(args->kind)(*args, domain);
    dds::ServiceRunner runner(
        {.domain_id = domain,
         .profile = args->profile,
         .name = fmt::format("dart serve {} ({})", args->kind, service->id())});
    runner.Add(std::move(service));
    runner.Run(args->duration_s);
  });
}

}  // namespace dart::cli
