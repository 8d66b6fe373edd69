// dart launch HOSTS.yaml: starts the loop's services on every host of a hosts file (this host as
// processes, others through their remote prefix: `ssh HOST`, `ip netns exec NS`), shows their
// status as they come up and stops them all when the run ends or on Ctrl-C / SIGTERM. --host
// starts one host's share only (an evaluator host joining a run). The work lives in
// dart::launch (services/launch); this is its front.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "bus_options.h"
#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/dds/discovery.h"
#include "dart/dds/initial_peers.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/launch/hosts_config.h"
#include "dart/launch/launch_plan.h"
#include "dart/launch/launcher.h"

namespace dart::cli {
namespace fs = std::filesystem;

void AddLaunchCommand(CLI::App& app) {
  struct Args {
    std::string file;
    std::vector<std::string> hosts, overrides;
    std::string log_dir = "logs/launch";
    double duration_s = 0, grace_s = 20;
    bool dry_run = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "launch", "Start the loop's services on the hosts of a hosts file (configs/hosts/)");
  cmd->add_option("hosts_file", args->file, "The hosts YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--host", args->hosts, "Start only this host's share (repeatable)");
  cmd->add_option("--set", args->overrides, "Override a pipeline key on every host")->take_all();
  cmd->add_option("--logs", args->log_dir, "Where each process's output goes (on this host)")
      ->capture_default_str();
  cmd->add_option("--duration", args->duration_s,
                  "Stop everything after this many seconds (0: when the run ends or on signal)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--grace", args->grace_s, "Seconds between SIGTERM and SIGKILL when stopping")
      ->capture_default_str()
      ->check(Between(0, 3600, "s"));
  AddDiscoveryServerOption(cmd);
  cmd->add_flag("--dry-run", args->dry_run, "Print every host's command lines and exit");
  cmd->callback([args] {
    dds::ShutdownSignal::Install();
    const launch::HostsConfig config = launch::HostsConfig::Load(args->file);
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const launch::LaunchPlan plan =
        launch::PlanLaunch(config, {.hosts = args->hosts,
                                    .overrides = args->overrides,
                                    .dart = self.string(),
                                    .discovery_servers = dds::DiscoveryServersFlag(),
                                    .initial_peers = dds::ProcessInitialPeers()});
    if (args->dry_run) {
      for (const auto& p : plan.processes) {
        std::string line;
        for (const auto& w : p.argv) {
          if (!line.empty()) line += ' ';
          line += launch::ShellQuote(w);
        }
        fmt::print("{} {}: {}\n", p.host, p.name, line);
      }
      return;
    }
    launch::Launcher launcher(
        plan,
        {.log_dir = args->log_dir, .stop_grace_s = args->grace_s, .duration_s = args->duration_s});
    const int code = launcher.Run();
    if (code != 0) Fail("the orchestrator exited with {}", code);
  });
}

}  // namespace dart::cli
