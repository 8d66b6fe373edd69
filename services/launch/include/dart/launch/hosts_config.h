// The hosts file (configs/hosts/<name>.yaml, docs/multi-host.md): which host runs which services
// of the loop, how many evaluator processes each evaluator host runs and with how many worker
// threads, how to reach a host (the remote prefix: "" for this host, `ssh HOST`, `ip netns exec
// NS`), its working directory, which hosts run a Discovery Server (or the initial peers every
// process announces itself to), and DDS Security. A typed, validated reader:
// unknown keys are errors naming the nearest known one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dart/dds/discovery.h"
#include "dart/dds/initial_peers.h"

namespace dart::launch {

// A Discovery Server that `dart launch` starts on a host (`dart discovery`).
struct HostDiscovery {
  int id = 0;           // its position in ROS_DISCOVERY_SERVER
  std::string address;  // where clients reach it (IPv4 or host name)
  std::string listen;   // where it listens (default: address; 0.0.0.0 every interface)
  uint16_t port = dds::kDefaultDiscoveryServerPort;
  bool backup = false;  // BACKUP kind: discovery state kept in the host's working directory
};

// DDS Security for every process `dart launch` starts (dds.security of the hosts file): the
// security folder (`dart security init`, the same path on every host) and which of its
// identities each process uses.
struct HostsSecurity {
  enum class Identity {
    kService,  // each process its kind's: archive, ..., evaluator, monitor; the launcher
               // "launch" (the names `dart security init DIR` makes by default)
    kHost,     // each process its host's name; the launcher "launch"
    kFixed,    // one identity (`name`) for every process and the launcher
  };
  std::string dir;
  Identity identity = Identity::kService;
  std::string name;  // kFixed's

  // The identity of a process of `kind` ("archive", "evaluator", "monitor", "launch", ...) on
  // `host`.
  std::string IdentityOf(const std::string& kind, const std::string& host) const;
};

struct HostSpec {
  std::string name;                   // [A-Za-z0-9_-]+, unique
  std::vector<std::string> remote;    // the prefix of every command line ({} = this host)
  bool remote_shell = false;          // the prefix hands one string to a shell (ssh: the default)
  std::string workdir;                // "" = the launcher's working directory
  std::string dart;                   // the dart program there ("" = the file's `dart`)
  std::vector<std::string> services;  // loop services (archive, trainer, generator, evaluator,
                                      // orchestrator) and/or monitor
  int evaluators = 0;                 // evaluator processes (1 when "evaluator" is listed)
  int workers = 0;                    // worker threads of each (0: the pipeline's)
  std::optional<HostDiscovery> discovery;
};

struct HostsConfig {
  std::string file;                    // where it was read from
  std::string pipeline;                // the loop's configuration (path, or name under configs/)
  std::vector<std::string> overrides;  // `set:` applied on every host
  std::string profile = "udp";         // DDS profile of every process
  std::optional<int> domain;           // overrides the pipeline's dds.domain
  // Discovery Servers of every process: `dds.discovery_server` (the ROS_DISCOVERY_SERVER syntax)
  // when given, else the hosts' `discovery` entries; nullopt: the profile's discovery.
  std::optional<dds::DiscoveryServers> discovery_servers;
  // Unicast discovery to these hosts for every process (`dds.initial_peers`: a ';' list or a
  // YAML list of addresses); exclusive with Discovery Servers. nullopt: the profile's discovery.
  std::optional<dds::InitialPeers> initial_peers;
  std::string dart;                       // the dart program ("" = the launcher's own)
  std::optional<HostsSecurity> security;  // dds.security; nullopt: the launcher's own, if any
  std::vector<HostSpec> hosts;

  static HostsConfig Load(const std::filesystem::path& path);
  static HostsConfig Parse(const std::string& yaml, const std::string& origin);
  const HostSpec* Find(const std::string& host) const;
};

}  // namespace dart::launch
