#include "dart/launch/hosts_config.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/dds/participant.h"
#include "dart/orchestrator/pipeline_services.h"

namespace dart::launch {
namespace {

bool ValidName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

std::vector<std::string> SplitWords(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The services a host may run: the loop's and the monitor.
std::vector<std::string> KnownServices() {
  std::vector<std::string> known = orchestrator::PipelineServiceNames();
  known.push_back("monitor");
  return known;
}

HostSpec ReadHost(const Config& h, const std::string& where) {
  HostSpec host;
  host.name = h.GetString("name");
  if (!ValidName(host.name)) {
    Fail("{}: {}.name '{}': expected letters, digits, '-' or '_'", h.file(), where, host.name);
  }
  if (h.Has("remote")) {
    const YAML::Node node = h.node()["remote"];
    host.remote = node.IsSequence() ? h.GetStrings("remote") : SplitWords(h.GetString("remote"));
  }
  host.remote_shell = h.GetBool("remote_shell", !host.remote.empty() && host.remote[0] == "ssh");
  host.workdir = h.GetString("workdir", "");
  host.dart = h.GetString("dart", "");
  host.services = h.GetStrings("services");
  const std::vector<std::string> known = KnownServices();
  std::set<std::string> seen;
  for (const std::string& s : host.services) {
    if (std::find(known.begin(), known.end(), s) == known.end()) {
      const std::string nearest = NearestName(s, known);
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      Fail("{}: host '{}': unknown service '{}' (known: {}){}", h.file(), host.name, s, list,
           nearest.empty() ? "" : "; did you mean '" + nearest + "'?");
    }
    if (!seen.insert(s).second) {
      Fail("{}: host '{}': service '{}' listed twice (use evaluators: N for several evaluators)",
           h.file(), host.name, s);
    }
  }
  const bool evaluates = seen.count("evaluator") > 0;
  host.evaluators =
      static_cast<int>(h.GetInt("evaluators", evaluates ? 1 : 0, Range::Between(0, 1024)));
  if (!evaluates && host.evaluators > 0) {
    Fail("{}: host '{}': evaluators: {} but 'evaluator' is not in its services", h.file(),
         host.name, host.evaluators);
  }
  if (evaluates && host.evaluators == 0) {
    Fail("{}: host '{}': lists 'evaluator' with evaluators: 0", h.file(), host.name);
  }
  host.workers = static_cast<int>(h.GetInt("workers", 0, Range::Between(0, 1024)));
  if (h.Has("discovery")) {
    const Config d = h.Section("discovery");
    HostDiscovery disc;
    disc.id = static_cast<int>(d.GetInt("id", 0, Range::Between(0, dds::kMaxDiscoveryServerId)));
    disc.address = d.GetString("address");
    disc.listen = d.GetString("listen", disc.address);
    disc.port = static_cast<uint16_t>(
        d.GetInt("port", dds::kDefaultDiscoveryServerPort, Range::Between(1, 65535)));
    disc.backup = d.GetBool("backup", false);
    // The same checks as a client's list.
    dds::DiscoveryServers::Parse(disc.address + ":" + std::to_string(disc.port),
                                 h.file() + ": host '" + host.name + "' discovery.address");
    host.discovery = disc;
  }
  return host;
}

HostsSecurity ReadSecurity(const Config& sec) {
  HostsSecurity out;
  out.dir = sec.GetString("dir");
  const std::string identity = sec.GetString("identity", "service");
  if (identity == "service") {
    out.identity = HostsSecurity::Identity::kService;
  } else if (identity == "host") {
    out.identity = HostsSecurity::Identity::kHost;
  } else if (ValidName(identity)) {
    out.identity = HostsSecurity::Identity::kFixed;
    out.name = identity;
  } else {
    Fail(
        "{}: dds.security.identity '{}': expected 'service' (each process its service's "
        "identity), 'host' (its host's) or one identity name (letters, digits, '-', '_')",
        sec.file(), identity);
  }
  return out;
}

HostsConfig FromConfig(const Config& cfg) {
  HostsConfig out;
  out.file = cfg.file();
  out.pipeline = cfg.GetString("pipeline");
  if (cfg.Has("set")) out.overrides = cfg.GetStrings("set");
  out.dart = cfg.GetString("dart", "");
  const Config dds_section = cfg.Section("dds", true);
  out.profile = dds_section.GetString("profile", "udp");
  if (dds_section.Has("domain")) {
    out.domain =
        static_cast<int>(dds_section.GetInt("domain", Range::Between(0, dds::kMaxDomainId)));
  }
  if (dds_section.Has("security")) out.security = ReadSecurity(dds_section.Section("security"));
  std::optional<dds::DiscoveryServers> explicit_servers;
  if (dds_section.Has("discovery_server")) {
    explicit_servers = dds::DiscoveryServers::Parse(dds_section.GetString("discovery_server"),
                                                    cfg.file() + ": dds.discovery_server");
  }
  if (dds_section.Has("initial_peers")) {
    const std::string where = cfg.file() + ": dds.initial_peers";
    const YAML::Node node = dds_section.node()["initial_peers"];
    std::string list;
    if (node.IsSequence()) {
      for (const std::string& h : dds_section.GetStrings("initial_peers")) list += h + ";";
    } else {
      list = dds_section.GetString("initial_peers");
    }
    out.initial_peers = dds::InitialPeers::Parse(list, where);
  }
  const std::vector<Config> hosts = cfg.Sections("hosts");
  if (hosts.empty()) Fail("{}: hosts: expected at least one host", cfg.file());
  std::set<std::string> names;
  std::map<int, std::string> discovery_ids;
  dds::DiscoveryServers from_hosts;
  std::map<std::string, int> service_count;
  for (size_t i = 0; i < hosts.size(); ++i) {
    HostSpec host = ReadHost(hosts[i], "hosts[" + std::to_string(i) + "]");
    if (!names.insert(host.name).second) {
      Fail("{}: host name '{}' appears twice", cfg.file(), host.name);
    }
    if (host.discovery) {
      if (auto [it, added] = discovery_ids.emplace(host.discovery->id, host.name); !added) {
        Fail("{}: hosts '{}' and '{}' both run Discovery Server id {}", cfg.file(), it->second,
             host.name, host.discovery->id);
      }
      from_hosts.servers.push_back(
          {host.discovery->id, host.discovery->address, host.discovery->port});
    }
    for (const auto& s : host.services) service_count[s] += s == "evaluator" ? host.evaluators : 1;
    out.hosts.push_back(std::move(host));
  }
  for (const std::string& s : orchestrator::PipelineServiceNames()) {
    const int n = service_count[s];
    if (n == 0) Fail("{}: no host runs the loop's '{}'", cfg.file(), s);
    if (s != "evaluator" && n > 1) {
      Fail("{}: '{}' is listed on {} hosts; the loop has one", cfg.file(), s, n);
    }
  }
  std::sort(from_hosts.servers.begin(), from_hosts.servers.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  if (explicit_servers) {
    out.discovery_servers = explicit_servers;
  } else if (!from_hosts.servers.empty()) {
    out.discovery_servers = from_hosts;
  }
  if (out.initial_peers && out.discovery_servers) {
    Fail(
        "{}: dds.initial_peers and Discovery Servers ({}) are both given; a Discovery Server "
        "client ignores initial peers: keep one",
        cfg.file(), out.discovery_servers->ToString());
  }
  if (out.security && out.discovery_servers) {
    // Measured with Debian's Fast DDS 2.9.1: a Discovery Server of secure clients (the server
    // with an identity of the same folder, or without) knew 0 participants and the loop never
    // started. eProsima documented a secure Discovery Server from Fast DDS 2.10 on.
    Fail(
        "{}: dds.security with Discovery Servers: Fast DDS 2.9 cannot run a Discovery Server "
        "for DDS Security participants; use the profile's own discovery (multicast on a LAN, "
        "dds.initial_peers) with dds.security (docs/security.md)",
        cfg.file());
  }
  cfg.CheckNoUnknownKeys();
  return out;
}

}  // namespace

HostsConfig HostsConfig::Load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) Fail("hosts file {}: does not exist", path.string());
  return FromConfig(Config::Load(path.string()));
}

HostsConfig HostsConfig::Parse(const std::string& yaml, const std::string& origin) {
  return FromConfig(Config::Parse(yaml, origin));
}

std::string HostsSecurity::IdentityOf(const std::string& kind, const std::string& host) const {
  switch (identity) {
    case Identity::kService:
      return kind;
    case Identity::kHost:
      return kind == "launch" ? kind : host;
    case Identity::kFixed:
      return name;
  }
  return name;
}

const HostSpec* HostsConfig::Find(const std::string& host) const {
  for (const HostSpec& h : hosts) {
    if (h.name == host) return &h;
  }
  return nullptr;
}

}  // namespace dart::launch
