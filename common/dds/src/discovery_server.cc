#include "dart/dds/discovery_server.h"

#include <arpa/inet.h>
#include <fastrtps/utils/IPLocator.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/participant.h"

namespace dart::dds {

class DiscoveryServer::Listener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name = info.info.m_participantName.to_string();
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
        ++known_;
        spdlog::info("discovery server: + {} ({})", name,
                     FormatGuidPrefix(info.info.m_guid.guidPrefix));
        break;
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT:
        --known_;
        spdlog::info("discovery server: - {} ({}, {})", name,
                     FormatGuidPrefix(info.info.m_guid.guidPrefix),
                     info.status == Status::DROPPED_PARTICIPANT ? "lease expired" : "left");
        break;
      default:
        break;
    }
  }
  std::atomic<int> known_{0};
};

DiscoveryServer::DiscoveryServer(const DiscoveryServerOptions& options)
    : options_(options), listener_(std::make_unique<Listener>()) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    Fail("discovery server: domain id {}: expected 0..{}", options.domain_id, kMaxDomainId);
  }
  if (options.port == 0) Fail("discovery server: port 0: expected 1..65535");
  // Resolves and checks the listening address through the same parser as the clients'.
  const DiscoveryServers self = DiscoveryServers::Parse(
      options.listen + ":" + std::to_string(options.port), "discovery server --listen");
  fdds::DomainParticipantQos qos;
  qos.name(fmt::format("dart discovery server {}", options.id));
  // Where it runs, for monitors (as every dart participant).
  qos.properties().properties().emplace_back("fastdds.physical_data.host", HostName(), true);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol =
      options.backup ? DiscoveryProtocol_t::BACKUP : DiscoveryProtocol_t::SERVER;
  qos.wire_protocol().prefix = DiscoveryServerPrefix(options.id);
  Locator_t listen(LOCATOR_KIND_UDPv4, options.port);
  in_addr parsed{};
  if (inet_pton(AF_INET, self.servers.front().host.c_str(), &parsed) == 1) {
    IPLocator::setIPv4(listen, self.servers.front().host);
  } else {
    // A host name: the address a client would use.
    fdds::DomainParticipantQos resolved;
    ApplyDiscoveryServers(self, DiscoveryRole::kClient, resolved);
    listen = resolved.wire_protocol()
                 .builtin.discovery_config.m_DiscoveryServers.front()
                 .metatrafficUnicastLocatorList.begin()[0];
  }
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(listen);
  if (options.peers) {
    fdds::DomainParticipantQos remote;
    DiscoveryServers others;
    for (const auto& s : options.peers->servers) {
      if (s.id != options.id) others.servers.push_back(s);
    }
    if (!others.servers.empty()) {
      ApplyDiscoveryServers(others, DiscoveryRole::kClient, remote);
      discovery.m_DiscoveryServers =
          remote.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    }
  }
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options.domain_id), qos, listener_.get(),
      fdds::StatusMask::none());
  if (participant_ == nullptr) {
    Fail(
        "discovery server {}: Fast DDS could not create it on {}:{} (is the port in use or the "
        "address not on this host?)",
        options.id, options.listen, options.port);
  }
  spdlog::info("discovery server {} ({}) listening on {}:{}, domain {}{}", options.id,
               options.backup ? "BACKUP" : "SERVER", options.listen, options.port,
               options.domain_id,
               options.peers ? ", peers " + options.peers->ToString() : std::string());
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string DiscoveryServer::GuidPrefix() const {
  return FormatGuidPrefix(participant_->guid().guidPrefix);
}

int DiscoveryServer::Participants() const { return listener_->known_.load(); }

}  // namespace dart::dds
