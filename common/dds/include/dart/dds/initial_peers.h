// Initial peers: unicast discovery without multicast and without Discovery Servers
// (docs/multi-host.md). The hosts that every participant of this process sends its discovery
// announcements to, given as `--initial-peers LIST` (this process, exported to the processes it
// starts) or $DART_INITIAL_PEERS: IPv4 addresses or host names separated by ';' or ','.
// Participant::Create adds each host to the profile's initial peers at the well-known discovery
// ports of participant ids 0..kInitialPeersRange-1 of the domain (Fast DDS expands a locator
// without a port), so up to that many dart processes per host find each other. Secure runs
// cross hosts this way: Fast DDS 2.9 serves no DDS Security participant from a Discovery Server
// (docs/security.md).
#pragma once

#include <cstdint>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dart::dds {

inline constexpr const char* kInitialPeersEnv = "DART_INITIAL_PEERS";
// Participant ids per host that the announcements reach (Fast DDS's maxInitialPeersRange).
inline constexpr uint32_t kInitialPeersRange = 32;

struct InitialPeers {
  std::vector<std::string> hosts;  // IPv4 addresses or host names, at least one, no repeats

  // Parses "10.0.0.1;10.0.0.2" (or ','). `origin` names where the text came from in the error.
  // Throws dart::Error on an empty list, a port (the ports are the domain's), an IPv6 address or
  // a malformed name.
  static InitialPeers Parse(std::string_view text, std::string_view origin);
  std::string ToString() const;  // "10.0.0.1;10.0.0.2"
  bool operator==(const InitialPeers&) const = default;
};

// The process's `--initial-peers`, set by the command line before any participant exists; also
// exported as $DART_INITIAL_PEERS for the processes this one starts.
void SetInitialPeersFlag(const InitialPeers& peers);
void ClearInitialPeersFlag();  // forgets it and unsets the variable (tests)
// The flag, else $DART_INITIAL_PEERS parsed (nullopt when neither is set); throws dart::Error
// when the variable is malformed.
std::optional<InitialPeers> ProcessInitialPeers();

// Adds `peers` to the initial peers of `qos` (resolving host names) and widens every UDPv4
// transport of the profile to kInitialPeersRange participant ids. Throws dart::Error when the
// profile `profile` uses Fast DDS's builtin transports (their range cannot be widened: use a
// profile with its own UDPv4 transport, `udp` or `secure`) or a host does not resolve.
void ApplyInitialPeers(const InitialPeers& peers, std::string_view profile,
                       eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace dart::dds
