// dart discovery: runs a Fast DDS Discovery Server in this process (dart/dds/discovery_server.h)
// until SIGINT/SIGTERM, the same as eProsima's `fastdds discovery -i ID -l ADDRESS -p PORT [-b]`.
// It logs every participant that joins or leaves; clients reach it through
// ROS_DISCOVERY_SERVER or --discovery-server (docs/multi-host.md).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/dds/discovery_server.h"
#include "dart/dds/participant.h"
#include "dart/dds/shutdown_signal.h"

namespace dart::cli {

void AddDiscoveryCommand(CLI::App& app) {
  struct Args {
    int id = 0;
    std::string listen = "0.0.0.0";
    int port = dds::kDefaultDiscoveryServerPort;
    bool backup = false;
    std::string peers;
    int domain = -1;
    double duration_s = 0;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "discovery", "Run a Fast DDS Discovery Server (the hosts' rendezvous without multicast)");
  cmd->add_option("-i,--id", args->id,
                  "Server id: its position in ROS_DISCOVERY_SERVER / --discovery-server")
      ->capture_default_str()
      ->check(Between(0, dds::kMaxDiscoveryServerId));
  cmd->add_option("-l,--listen", args->listen,
                  "IPv4 address (or host name) to listen on; 0.0.0.0: every interface")
      ->capture_default_str();
  cmd->add_option("-p,--port", args->port, "UDP port to listen on")
      ->capture_default_str()
      ->check(Between(1, 65535));
  cmd->add_flag("-b,--backup", args->backup,
                "BACKUP server: keeps its discovery state in files of the working directory and "
                "restores it on restart");
  cmd->add_option("--peers", args->peers,
                  "Other servers to connect to, in the ROS_DISCOVERY_SERVER syntax (its own "
                  "position is skipped), so that clients of either server see each other")
      ->type_name("LIST");
  cmd->add_option("--domain", args->domain, "DDS domain id (default: $DART_DOMAIN or 0)")
      ->check(Between(0, dds::kMaxDomainId));
  cmd->add_option("--duration", args->duration_s, "Stop after this many seconds (0: on signal)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    dds::ShutdownSignal::Install();
    dds::DiscoveryServerOptions options{
        .id = args->id,
        .listen = args->listen,
        .port = static_cast<uint16_t>(args->port),
        .backup = args->backup,
        .domain_id = args->domain >= 0 ? args->domain : dds::DomainIdFromEnv(0)};
    if (!args->peers.empty()) options.peers = dds::DiscoveryServers::Parse(args->peers, "--peers");
    dds::DiscoveryServer server(options);
    fmt::print(
        "discovery server {} ({}) on {}:{}, prefix {}; clients: "
        "ROS_DISCOVERY_SERVER='{}'\n",
        options.id, options.backup ? "BACKUP" : "SERVER", options.listen, options.port,
        server.GuidPrefix(),
        std::string(static_cast<size_t>(options.id), ';') +
            (options.listen == "0.0.0.0" ? "<this host's address>" : options.listen) + ":" +
            std::to_string(options.port));
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    while (!dds::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (args->duration_s > 0 && s >= args->duration_s) break;
    }
    fmt::print("discovery server {}: stopping ({} participants known)\n", options.id,
               server.Participants());
  });
}

}  // namespace dart::cli
