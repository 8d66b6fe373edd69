#include "dart/deploy/network.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "dart/core/error.h"

namespace dart::deploy {

std::string InterfaceAddress(const std::string& name) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) Fail("network: getifaddrs failed");
  std::string found;
  std::set<std::string> names;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    names.insert(a->ifa_name);
    if (found.empty() && name == a->ifa_name) {
      char buffer[INET_ADDRSTRLEN] = {};
      const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
      inet_ntop(AF_INET, &in->sin_addr, buffer, sizeof(buffer));
      found = buffer;
    }
  }
  freeifaddrs(list);
  if (found.empty()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    Fail("network interface '{}': no IPv4 address (interfaces with one: {})", name, known);
  }
  return found;
}

std::string ProfileFor(const NetworkConfig& network) {
  if (network.interface.empty()) return network.profile;
  const std::string address = InterfaceAddress(network.interface);
  if (address.rfind("127.", 0) == 0) return "loopback";
  const std::string profile = "dart_deploy_" + network.interface;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("dart-deploy-" + std::to_string(getpid()) + "-" + network.interface + ".xml");
  std::ofstream out(file);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<!-- written by dart deploy: UDPv4 on interface "
      << network.interface << " (" << address
      << ") only -->\n"
         "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
         "<transport_descriptors><transport_descriptor><transport_id>"
      << profile << "_udp</transport_id><type>UDPv4</type><interfaceWhiteList><address>" << address
      << "</address></interfaceWhiteList></transport_descriptor></transport_descriptors>\n"
         "<participant profile_name=\""
      << profile
      << "\"><rtps><useBuiltinTransports>false</useBuiltinTransports><userTransports>"
         "<transport_id>"
      << profile << "_udp</transport_id></userTransports></rtps></participant>\n"
      << "</profiles></dds>\n";
  if (!out) Fail("network: could not write the DDS profile {}", file.string());
  spdlog::info("dds: interface {} is {}; profile {}", network.interface, address, file.string());
  return file.string();
}

std::shared_ptr<dds::Participant> MakeParticipant(const NetworkConfig& network,
                                                  const std::string& name) {
  const std::string profile = ProfileFor(network);
  auto participant =
      dds::Participant::Create({.domain_id = network.domain, .profile = profile, .name = name});
  // Fast DDS read the interface's profile file when the participant was made; a file
  // ProfileFor wrote is not left behind in the temporary folder.
  if (!network.interface.empty() && profile != "loopback") {
    std::error_code ignored;
    std::filesystem::remove(profile, ignored);
  }
  return participant;
}

}  // namespace dart::deploy
