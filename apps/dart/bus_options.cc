#include "bus_options.h"

#include <string>

#include "dart/core/error.h"
#include "dart/dds/discovery.h"
#include "dart/dds/initial_peers.h"
#include "dart/dds/security.h"
#include "dart/dds/statistics.h"

namespace dart::cli {
namespace {

// A validator that parses the value as T::Parse does and reports its error.
template <typename T>
CLI::Validator Parses(const std::string& flag, const std::string& what) {
  return CLI::Validator(
      [flag](std::string& value) -> std::string {
        try {
          T::Parse(value, flag);
        } catch (const dart::Error& e) {
          return e.what();
        }
        return "";
      },
      "", what);
}

}  // namespace

void AddDiscoveryServerOption(CLI::App* cmd) {
  cmd->add_option("--discovery-server")
      ->description(
          "Discovery Servers: ADDRESS[:PORT] entries separated by ';', the position is the "
          "server id (as $ROS_DISCOVERY_SERVER, which it overrides; port 11811 by default)")
      ->type_name("LIST")
      ->check(Parses<dds::DiscoveryServers>("--discovery-server", "discovery server list"))
      ->each([](const std::string& value) {
        dds::SetDiscoveryServersFlag(dds::DiscoveryServers::Parse(value, "--discovery-server"));
      });
  cmd->add_option("--initial-peers")
      ->description(
          "Hosts to announce this process's participants to (unicast discovery, no multicast, "
          "no Discovery Server): IPv4 addresses or host names separated by ';' (as "
          "$DART_INITIAL_PEERS, which it overrides)")
      ->type_name("LIST")
      ->check(Parses<dds::InitialPeers>("--initial-peers", "initial peer list"))
      ->each([](const std::string& value) {
        dds::SetInitialPeersFlag(dds::InitialPeers::Parse(value, "--initial-peers"));
      });
  cmd->add_flag_callback(
      "--statistics", [] { dds::EnableStatistics(); },
      "Publish Fast DDS statistics topics (_fastdds_statistics_*) for eProsima's Fast DDS "
      "Monitor");
  // DDS Security: both or neither.
  auto security = std::make_shared<dds::SecurityIdentity>();
  auto* dir = cmd->add_option("--security")
                  ->description("DDS Security folder (dart security init); with --identity")
                  ->type_name("DIR")
                  ->check(CLI::ExistingDirectory)
                  ->each([security](const std::string& value) {
                    security->dir = value;
                    if (!security->name.empty()) dds::SetSecurity(*security);
                  });
  auto* name = cmd->add_option("--identity")
                   ->description("DDS Security identity of the --security folder")
                   ->type_name("NAME")
                   ->each([security](const std::string& value) {
                     security->name = value;
                     if (!security->dir.empty()) dds::SetSecurity(*security);
                   });
  dir->needs(name);
  name->needs(dir);
}

}  // namespace dart::cli
