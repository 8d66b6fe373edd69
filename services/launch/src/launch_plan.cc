#include "dart/launch/launch_plan.h"

#include <algorithm>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/orchestrator/pipeline_options.h"
#include "dart/orchestrator/pipeline_services.h"

namespace dart::launch {
namespace {

// The pipeline file as the services read it: a path as it is, a name under configs/.
std::string PipelinePath(const HostsConfig& config) {
  const std::filesystem::path p(config.pipeline);
  if (p.is_absolute()) return p.string();
  if (std::filesystem::exists(p)) return std::filesystem::absolute(p).string();
  return ConfigPath(config.pipeline).string();
}

std::vector<std::string> Overrides(const HostsConfig& config, const PlanOptions& options) {
  std::vector<std::string> all = config.overrides;
  all.insert(all.end(), options.overrides.begin(), options.overrides.end());
  return all;
}

// The host's side: `cd WORKDIR` (created if missing), then the command, behind the prefix.
std::vector<std::string> HostArgv(const HostSpec& host, const std::vector<std::string>& command) {
  std::vector<std::string> local;
  if (!host.workdir.empty()) {
    local = {"sh", "-c", "mkdir -p \"$0\" && cd \"$0\" && exec \"$@\"", host.workdir};
  }
  local.insert(local.end(), command.begin(), command.end());
  if (host.remote.empty()) return local;
  std::vector<std::string> argv = host.remote;
  if (host.remote_shell) {
    std::string line;
    for (const std::string& w : local) {
      if (!line.empty()) line += ' ';
      line += ShellQuote(w);
    }
    argv.push_back(line);
  } else {
    argv.insert(argv.end(), local.begin(), local.end());
  }
  return argv;
}

}  // namespace

std::string ShellQuote(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("-_./:=@,+").find(c) != std::string_view::npos;
  });
  if (plain) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

LaunchPlan PlanLaunch(const HostsConfig& config, const PlanOptions& options) {
  for (const std::string& name : options.hosts) {
    if (config.Find(name) == nullptr) {
      std::vector<std::string> names;
      for (const auto& h : config.hosts) names.push_back(h.name);
      const std::string nearest = NearestName(name, names);
      Fail("{}: no host '{}'{}", config.file, name,
           nearest.empty() ? "" : "; did you mean '" + nearest + "'?");
    }
  }
  auto selected = [&](const HostSpec& h) {
    return options.hosts.empty() ||
           std::find(options.hosts.begin(), options.hosts.end(), h.name) != options.hosts.end();
  };
  const std::vector<std::string> overrides = Overrides(config, options);
  const std::string pipeline = PipelinePath(config);
  const orchestrator::PipelineOptions loop =
      orchestrator::PipelineOptions::Load(pipeline, overrides);
  const int domain = config.domain.value_or(loop.domain);
  const std::optional<dds::DiscoveryServers> servers =
      options.discovery_servers ? options.discovery_servers : config.discovery_servers;
  const std::optional<dds::InitialPeers> peers =
      options.initial_peers ? options.initial_peers : config.initial_peers;
  if (peers && servers) {
    Fail(
        "{}: initial peers ({}) and Discovery Servers ({}) together: a Discovery Server client "
        "ignores initial peers; keep one",
        config.file, peers->ToString(), servers->ToString());
  }
  auto dart_of = [&](const HostSpec& h) {
    if (!h.dart.empty()) return h.dart;
    if (!config.dart.empty()) return config.dart;
    if (!options.dart.empty()) return options.dart;
    return std::string("dart");
  };
  // What every process on the bus shares, and its identity when the file has dds.security.
  auto security = [&](std::vector<std::string>& c, const std::string& kind, const HostSpec& h) {
    if (!config.security) return;
    c.insert(c.end(), {"--security", config.security->dir, "--identity",
                       config.security->IdentityOf(kind, h.name)});
  };
  auto bus = [&](std::vector<std::string>& c, const std::string& kind, const HostSpec& h) {
    c.insert(c.end(), {"--domain", std::to_string(domain), "--profile", config.profile});
    if (servers) c.insert(c.end(), {"--discovery-server", servers->ToString()});
    if (peers) c.insert(c.end(), {"--initial-peers", peers->ToString()});
    security(c, kind, h);
  };

  std::vector<PlannedProcess> plan;
  for (const HostSpec& h : config.hosts) {
    if (!selected(h) || !h.discovery) continue;
    PlannedProcess p{h.name, "discovery-" + std::to_string(h.discovery->id), "discovery", "", {},
                     {}};
    p.command = {"env",      "DART_HOST=" + h.name,
                 dart_of(h), "discovery",
                 "-i",       std::to_string(h.discovery->id),
                 "-l",       h.discovery->listen,
                 "-p",       std::to_string(h.discovery->port),
                 "--domain", std::to_string(domain)};
    if (h.discovery->backup) p.command.push_back("--backup");
    if (servers && servers->servers.size() > 1) {
      p.command.insert(p.command.end(), {"--peers", servers->ToString()});
    }
    p.argv = HostArgv(h, p.command);
    plan.push_back(std::move(p));
  }
  std::vector<std::string> kinds = orchestrator::PipelineServiceNames();
  kinds.push_back("monitor");
  for (const std::string& kind : kinds) {
    int evaluator_index = 0;
    for (const HostSpec& h : config.hosts) {
      if (std::find(h.services.begin(), h.services.end(), kind) == h.services.end()) continue;
      const int count = kind == "evaluator" ? h.evaluators : 1;
      for (int i = 0; i < count; ++i) {
        const int index = evaluator_index++;
        if (!selected(h)) continue;
        PlannedProcess p;
        p.host = h.name;
        p.kind = kind;
        p.name = kind == "evaluator" ? "evaluator-" + std::to_string(index) : kind;
        p.command = {"env", "DART_HOST=" + h.name, dart_of(h), "serve", kind};
        if (kind == "monitor") {
          p.service_id = "monitor-" + h.name;
          p.command.insert(p.command.end(), {"--id", p.service_id});
        } else {
          p.service_id = orchestrator::PipelineServiceId(loop, kind, index);
          p.command.insert(p.command.end(), {"--config", pipeline});
          for (const std::string& o : overrides) p.command.insert(p.command.end(), {"--set", o});
          if (kind == "evaluator") {
            p.command.insert(p.command.end(), {"--index", std::to_string(index)});
            if (h.workers > 0) {
              p.command.insert(p.command.end(), {"--workers", std::to_string(h.workers)});
            }
          }
        }
        bus(p.command, kind, h);
        p.argv = HostArgv(h, p.command);
        plan.push_back(std::move(p));
      }
    }
  }
  if (plan.empty()) Fail("{}: nothing to start on the hosts chosen", config.file);
  std::optional<dds::SecurityIdentity> own;
  if (config.security) {
    own = dds::SecurityIdentity{config.security->dir, config.security->IdentityOf("launch", "")};
  }
  return LaunchPlan{std::move(plan), domain, config.profile, servers, peers, own};
}

}  // namespace dart::launch
