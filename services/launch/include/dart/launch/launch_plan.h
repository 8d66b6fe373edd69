// What `dart launch` starts: one command line per process on every host, from the hosts file and
// the loop's configuration. Discovery Servers first, then the loop's services in their start
// order (archive, trainer, generator, evaluators, orchestrator) across the hosts, then monitors.
// Evaluators are numbered across the whole file in host order, so that a host started on its own
// later (`dart launch FILE --host NAME`) gets the same, unique, indices.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dart/dds/security.h"
#include "dart/launch/hosts_config.h"

namespace dart::launch {

struct PlannedProcess {
  std::string host;
  std::string name;                  // "archive", "evaluator-2", "discovery-0"
  std::string kind;                  // the `dart serve` kind, or "discovery"
  std::string service_id;            // its id on dart/status ("" for a Discovery Server)
  std::vector<std::string> command;  // the dart command line as run on the host
  std::vector<std::string> argv;     // what this host runs: remote prefix + workdir + command
};

struct PlanOptions {
  std::vector<std::string> hosts = {};      // only these hosts ({} = all)
  std::vector<std::string> overrides = {};  // more `--set` for every loop service
  std::string dart = "";                    // the dart program when neither file nor host names one
  // Discovery Servers instead of the file's (the launcher's --discovery-server).
  std::optional<dds::DiscoveryServers> discovery_servers = std::nullopt;
  // Initial peers instead of the file's (the launcher's --initial-peers).
  std::optional<dds::InitialPeers> initial_peers = std::nullopt;
};

struct LaunchPlan {
  std::vector<PlannedProcess> processes;  // in start order
  // The bus every process joins (and the launcher, to follow them).
  int domain = 0;
  std::string profile;
  std::optional<dds::DiscoveryServers> discovery_servers = std::nullopt;
  std::optional<dds::InitialPeers> initial_peers = std::nullopt;
  // The launcher's own identity when the hosts file has dds.security (every process's
  // --security/--identity are in its command).
  std::optional<dds::SecurityIdentity> security = std::nullopt;
};

// Throws dart::Error for a host name not in the file, or a bad loop configuration.
LaunchPlan PlanLaunch(const HostsConfig& config, const PlanOptions& options);

// A word quoted for a POSIX shell ('...' with ' escaped), unchanged when it needs no quotes.
std::string ShellQuote(const std::string& word);

}  // namespace dart::launch
