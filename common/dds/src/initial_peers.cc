#include "dart/dds/initial_peers.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <memory>
#include <mutex>

#include "dart/core/error.h"
#include "ipv4.h"

namespace dart::dds {
namespace {

using detail::Trim;

std::mutex& FlagMutex() {
  static std::mutex mutex;
  return mutex;
}
std::optional<InitialPeers>& FlagValue() {
  static std::optional<InitialPeers> value;
  return value;
}

}  // namespace

InitialPeers InitialPeers::Parse(std::string_view text, std::string_view origin) {
  InitialPeers out;
  std::string_view rest = text;
  while (true) {
    const auto sep = rest.find_first_of(";,");
    const std::string_view entry = Trim(rest.substr(0, sep));
    if (!entry.empty()) {
      if (entry.front() == '[' || std::count(entry.begin(), entry.end(), ':') > 1) {
        Fail("{}: '{}': IPv6 addresses are not supported (dart's profiles use UDPv4)", origin,
             entry);
      }
      if (entry.find(':') != std::string_view::npos) {
        Fail(
            "{}: '{}': give the host without a port (the peers are reached at the domain's "
            "discovery ports)",
            origin, entry);
      }
      if (!detail::ValidHostName(entry)) {
        Fail("{}: '{}' is not an IPv4 address or host name", origin, entry);
      }
      const std::string host(entry);
      if (std::find(out.hosts.begin(), out.hosts.end(), host) != out.hosts.end()) {
        Fail("{}: '{}' is listed twice", origin, host);
      }
      out.hosts.push_back(host);
    }
    if (sep == std::string_view::npos) break;
    rest.remove_prefix(sep + 1);
  }
  if (out.hosts.empty()) {
    Fail(
        "{}: '{}' names no host; expected IPv4 addresses or host names separated by ';' (e.g. "
        "'10.0.0.1;10.0.0.2')",
        origin, text);
  }
  return out;
}

std::string InitialPeers::ToString() const {
  std::string out;
  for (const std::string& h : hosts) out += (out.empty() ? "" : ";") + h;
  return out;
}

void SetInitialPeersFlag(const InitialPeers& peers) {
  std::lock_guard<std::mutex> lock(FlagMutex());
  FlagValue() = peers;
  // Called by the command line before any thread exists, so setenv is safe here.
  setenv(kInitialPeersEnv, peers.ToString().c_str(), 1);
}

void ClearInitialPeersFlag() {
  std::lock_guard<std::mutex> lock(FlagMutex());
  FlagValue().reset();
  unsetenv(kInitialPeersEnv);
}

std::optional<InitialPeers> ProcessInitialPeers() {
  {
    std::lock_guard<std::mutex> lock(FlagMutex());
    if (FlagValue()) return FlagValue();
  }
  const char* env = std::getenv(kInitialPeersEnv);
  if (env == nullptr || Trim(env).empty()) return std::nullopt;
  return InitialPeers::Parse(env, std::string("$") + kInitialPeersEnv);
}

void ApplyInitialPeers(const InitialPeers& peers, std::string_view profile,
                       eprosima::fastdds::dds::DomainParticipantQos& qos) {
  using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  auto& transports = qos.transport();
  int udp = 0;
  if (!transports.use_builtin_transports) {
    for (auto& t : transports.user_transports) {
      auto descriptor = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t);
      if (!descriptor) continue;
      // A copy: the descriptor belongs to the loaded XML profile, which other participants of
      // this process may use without initial peers.
      auto wider = std::make_shared<UDPv4TransportDescriptor>(*descriptor);
      wider->maxInitialPeersRange = std::max(wider->maxInitialPeersRange, kInitialPeersRange);
      t = wider;
      ++udp;
    }
  }
  if (udp == 0) {
    Fail(
        "initial peers ({}): DDS profile '{}' has no UDPv4 transport of its own (Fast DDS's "
        "builtin transports reach only {} participant ids per peer); use the 'udp' or 'secure' "
        "profile",
        peers.ToString(), profile, 4);
  }
  for (const std::string& host : peers.hosts) {
    // Port 0: Fast DDS fills in the discovery ports of participant ids 0..maxInitialPeersRange-1.
    Locator_t locator(LOCATOR_KIND_UDPv4, 0);
    IPLocator::setIPv4(locator, detail::ResolveIPv4(host, "initial peer"));
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
}

}  // namespace dart::dds
