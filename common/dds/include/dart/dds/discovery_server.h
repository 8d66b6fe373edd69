// DiscoveryServer: a Fast DDS Discovery Server (SERVER, or BACKUP with its discovery state kept
// on disk) in this process, what `dart discovery` runs (the same as eProsima's `fastdds
// discovery -i ID -l ADDRESS -p PORT [-b]`). It only brokers discovery: data flows between the
// participants directly. Servers connect to the other servers listed in `peers` (the
// ROS_DISCOVERY_SERVER syntax; its own id is skipped), so clients of different servers see each
// other; clients that list two servers keep discovering while one of them is down.
#pragma once

#include <atomic>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <memory>
#include <optional>
#include <string>

#include "dart/dds/discovery.h"

namespace dart::dds {

struct DiscoveryServerOptions {
  int id = 0;                      // 0..255, the position in ROS_DISCOVERY_SERVER
  std::string listen = "0.0.0.0";  // IPv4 address (or host name) to listen on; 0.0.0.0: all
  uint16_t port = kDefaultDiscoveryServerPort;
  bool backup = false;  // BACKUP: discovery state in files of the working directory
  std::optional<DiscoveryServers> peers = std::nullopt;  // other servers to connect to
  int domain_id = 0;
};

class DiscoveryServer {
 public:
  // Throws dart::Error when the options are invalid or Fast DDS cannot create the server (the
  // port taken, the address not on this host).
  explicit DiscoveryServer(const DiscoveryServerOptions& options);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

  std::string GuidPrefix() const;  // 44.53.<id>.5f.45.50.52.4f.53.49.4d.41
  // Participants (clients and other servers) it knows about now.
  int Participants() const;
  const DiscoveryServerOptions& options() const { return options_; }

 private:
  class Listener;
  DiscoveryServerOptions options_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace dart::dds
