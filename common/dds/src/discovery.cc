#include "dart/dds/discovery.h"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <netdb.h>
#include <sys/socket.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include "dart/core/error.h"
#include "ipv4.h"

namespace dart::dds {
namespace {

using detail::Trim;

DiscoveryServerAddress ParseEntry(std::string_view entry, int id, std::string_view origin) {
  DiscoveryServerAddress address;
  address.id = id;
  if (entry.front() == '[' || std::count(entry.begin(), entry.end(), ':') > 1) {
    Fail("{}: server {} '{}': IPv6 addresses are not supported (dart's profiles use UDPv4)", origin,
         id, entry);
  }
  std::string_view host = entry;
  if (const auto colon = entry.find(':'); colon != std::string_view::npos) {
    host = Trim(entry.substr(0, colon));
    const std::string port_text(Trim(entry.substr(colon + 1)));
    char* end = nullptr;
    const long port = std::strtol(port_text.c_str(), &end, 10);
    if (port_text.empty() || *end != '\0' || port < 1 || port > 65535) {
      Fail("{}: server {} '{}': the port '{}' is not a number in 1..65535", origin, id, entry,
           port_text);
    }
    address.port = static_cast<uint16_t>(port);
  }
  if (!detail::ValidHostName(host)) {
    Fail("{}: server {} '{}': '{}' is not an IPv4 address or host name", origin, id, entry, host);
  }
  address.host = std::string(host);
  return address;
}

std::mutex& FlagMutex() {
  static std::mutex mutex;
  return mutex;
}
std::optional<DiscoveryServers>& FlagValue() {
  static std::optional<DiscoveryServers> value;
  return value;
}

}  // namespace

namespace detail {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool ValidHostName(std::string_view host) {
  if (host.empty() || host.size() > 253) return false;
  for (char c : host) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_') {
      return false;
    }
  }
  return true;
}

std::string ResolveIPv4(const std::string& host, std::string_view what) {
  in_addr parsed{};
  if (inet_pton(AF_INET, host.c_str(), &parsed) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    Fail("{} '{}': cannot resolve it to an IPv4 address ({})", what, host, gai_strerror(rc));
  }
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof(text));
  freeaddrinfo(found);
  return text;
}

}  // namespace detail

DiscoveryServers DiscoveryServers::Parse(std::string_view text, std::string_view origin) {
  DiscoveryServers out;
  int id = 0;
  std::string_view rest = text;
  while (true) {
    const auto semicolon = rest.find(';');
    const std::string_view entry = Trim(rest.substr(0, semicolon));
    if (!entry.empty()) {
      if (id > kMaxDiscoveryServerId) {
        Fail("{}: '{}' has more than {} positions (server ids are 0..{})", origin, text,
             kMaxDiscoveryServerId + 1, kMaxDiscoveryServerId);
      }
      out.servers.push_back(ParseEntry(entry, id, origin));
    }
    if (semicolon == std::string_view::npos) break;
    rest.remove_prefix(semicolon + 1);
    ++id;
  }
  if (out.servers.empty()) {
    Fail(
        "{}: '{}' names no server; expected ADDRESS[:PORT] entries separated by ';' (the "
        "position is the server id, e.g. '10.0.0.1:11811;10.0.0.2:11811')",
        origin, text);
  }
  return out;
}

std::string DiscoveryServers::ToString() const {
  std::string out;
  int next = 0;
  for (const DiscoveryServerAddress& s : servers) {
    for (; next < s.id; ++next) out += ";";
    out += s.host + ":" + std::to_string(s.port);
  }
  return out;
}

const char* ToString(DiscoverySource source) {
  switch (source) {
    case DiscoverySource::kOption:
      return "option";
    case DiscoverySource::kFlag:
      return "--discovery-server";
    case DiscoverySource::kEnvironment:
      return kDiscoveryServerEnv;
    case DiscoverySource::kProfile:
      return "profile";
  }
  return "?";
}

void SetDiscoveryServersFlag(const DiscoveryServers& servers) {
  std::lock_guard<std::mutex> lock(FlagMutex());
  FlagValue() = servers;
  // Called by the command line before any thread exists, so setenv is safe here.
  setenv(kDiscoveryServerEnv, servers.ToString().c_str(), 1);
}

std::optional<DiscoveryServers> DiscoveryServersFlag() {
  std::lock_guard<std::mutex> lock(FlagMutex());
  return FlagValue();
}

void ClearDiscoveryServersFlag() {
  std::lock_guard<std::mutex> lock(FlagMutex());
  FlagValue().reset();
  unsetenv(kDiscoveryServerEnv);
}

std::optional<DiscoveryServers> DiscoveryServersFromEnv() {
  const char* env = std::getenv(kDiscoveryServerEnv);
  if (env == nullptr || Trim(env).empty()) return std::nullopt;
  return DiscoveryServers::Parse(env, std::string("$") + kDiscoveryServerEnv);
}

DiscoveryChoice ResolveDiscovery(const std::optional<DiscoveryServers>& option) {
  if (option) return {option, DiscoverySource::kOption};
  if (auto flag = DiscoveryServersFlag()) return {flag, DiscoverySource::kFlag};
  if (auto env = DiscoveryServersFromEnv()) return {env, DiscoverySource::kEnvironment};
  return {std::nullopt, DiscoverySource::kProfile};
}

eprosima::fastrtps::rtps::GuidPrefix_t DiscoveryServerPrefix(int id) {
  if (id < 0 || id > kMaxDiscoveryServerId) {
    Fail("Discovery Server id {}: expected 0..{}", id, kMaxDiscoveryServerId);
  }
  eprosima::fastrtps::rtps::GuidPrefix_t prefix;
  std::istringstream(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX) >> prefix;
  prefix.value[2] = static_cast<eprosima::fastrtps::rtps::octet>(id);
  return prefix;
}

void ApplyDiscoveryServers(const DiscoveryServers& servers, DiscoveryRole role,
                           eprosima::fastdds::dds::DomainParticipantQos& qos) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = role == DiscoveryRole::kSuperClient
                                    ? DiscoveryProtocol_t::SUPER_CLIENT
                                    : DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  for (const DiscoveryServerAddress& s : servers.servers) {
    eprosima::fastdds::rtps::RemoteServerAttributes remote;
    remote.guidPrefix = DiscoveryServerPrefix(s.id);
    Locator_t locator(LOCATOR_KIND_UDPv4, s.port);
    IPLocator::setIPv4(locator, detail::ResolveIPv4(s.host, "Discovery Server host"));
    remote.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.push_back(remote);
  }
}

}  // namespace dart::dds
