// Discovery Servers (Fast DDS's client-server discovery, docs/multi-host.md): where the servers
// are, as the typed value of the ROS_DISCOVERY_SERVER syntax that Fast DDS and ROS 2 users know
// (a semicolon list of ADDRESS[:PORT], the position is the server id, ";;" skips an id, port
// 11811 by default), and which setting wins: a `--discovery-server` flag (this process), then
// $ROS_DISCOVERY_SERVER, then the participant's XML profile. Participant::Create applies it: the
// participant becomes a CLIENT (SUPER_CLIENT for monitors) of every listed server.
#pragma once

#include <cstdint>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dart::dds {

inline constexpr uint16_t kDefaultDiscoveryServerPort = 11811;
inline constexpr int kMaxDiscoveryServerId = 255;
inline constexpr const char* kDiscoveryServerEnv = "ROS_DISCOVERY_SERVER";

struct DiscoveryServerAddress {
  int id = 0;        // 0..255: the third byte of the server's GUID prefix
  std::string host;  // IPv4 address or host name (resolved when applied)
  uint16_t port = kDefaultDiscoveryServerPort;
  bool operator==(const DiscoveryServerAddress&) const = default;
};

struct DiscoveryServers {
  std::vector<DiscoveryServerAddress> servers;  // ascending id, at least one

  // Parses the ROS_DISCOVERY_SERVER syntax. `origin` names where the text came from (the flag,
  // the variable) in the error. Throws dart::Error on an empty list, a bad port, an IPv6
  // address, more than 256 positions.
  static DiscoveryServers Parse(std::string_view text, std::string_view origin);
  // The same syntax back ("127.0.0.1:11811;;10.0.0.2:11811").
  std::string ToString() const;
  bool operator==(const DiscoveryServers&) const = default;
};

// Where the discovery setting of a participant came from.
enum class DiscoverySource { kOption, kFlag, kEnvironment, kProfile };
const char* ToString(DiscoverySource source);

// The process's `--discovery-server` value, set once by the command line before any participant
// is created. It is also exported as $ROS_DISCOVERY_SERVER, so that the processes this one
// starts (dart run --processes, dart launch) use the same servers.
void SetDiscoveryServersFlag(const DiscoveryServers& servers);
std::optional<DiscoveryServers> DiscoveryServersFlag();
// Forgets the flag and unsets $ROS_DISCOVERY_SERVER (tests that set the flag clean up with it).
void ClearDiscoveryServersFlag();
// $ROS_DISCOVERY_SERVER parsed (nullopt when unset or empty); throws dart::Error when malformed.
std::optional<DiscoveryServers> DiscoveryServersFromEnv();

struct DiscoveryChoice {
  std::optional<DiscoveryServers> servers;  // nullopt: the profile's discovery as it is
  DiscoverySource source = DiscoverySource::kProfile;
};
// The winning setting: `option` (a participant's own), else the flag, else the variable, else the
// profile.
DiscoveryChoice ResolveDiscovery(const std::optional<DiscoveryServers>& option = std::nullopt);

// The GUID prefix of server `id`: 44.53.<id>.5f.45.50.52.4f.53.49.4d.41 (fastdds discovery's).
eprosima::fastrtps::rtps::GuidPrefix_t DiscoveryServerPrefix(int id);

enum class DiscoveryRole { kClient, kSuperClient };
// Makes `qos` a CLIENT (or SUPER_CLIENT) of `servers`, replacing the profile's server list.
// Host names are resolved here; throws dart::Error naming one that does not resolve.
void ApplyDiscoveryServers(const DiscoveryServers& servers, DiscoveryRole role,
                           eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace dart::dds
