// The hosts file (configs/hosts/*.yaml) and what `dart launch` runs from it: discovery first,
// the loop's services in start order, evaluators numbered across hosts, the remote prefix as an
// argument list (ip netns exec) or one shell line (ssh), and clear errors for bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "dart/core/error.h"
#include "dart/launch/hosts_config.h"
#include "dart/launch/launch_plan.h"

namespace dart::launch {
namespace {

const std::string kThree = std::string(DART_SOURCE_DIR) + "/configs/hosts/three_hosts.yaml";

std::string Error(const std::string& yaml) {
  try {
    HostsConfig::Parse(yaml, "hosts.yaml");
  } catch (const dart::Error& e) {
    return e.what();
  }
  return "";
}

std::string Hosts(const std::string& extra_host = "") {
  return "pipeline: pipeline/ci.yaml\n"
         "hosts:\n"
         "  - {name: a, services: [archive, trainer, generator, orchestrator]}\n"
         "  - {name: b, services: [evaluator]}\n" +
         extra_host;
}

bool Contains(const std::vector<std::string>& words, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

TEST(HostsConfig, ReadsTheThreeHostExample) {
  const HostsConfig c = HostsConfig::Load(kThree);
  ASSERT_EQ(c.hosts.size(), 3u);
  EXPECT_EQ(c.profile, "udp");
  ASSERT_TRUE(c.discovery_servers.has_value());
  EXPECT_EQ(c.discovery_servers->ToString(), "192.168.1.10:11811");
  EXPECT_TRUE(c.hosts[0].remote.empty());
  EXPECT_EQ(c.hosts[1].remote, (std::vector<std::string>{"ssh", "-tt", "dart@gpu-a"}));
  EXPECT_TRUE(c.hosts[1].remote_shell);  // ssh: one shell line
  EXPECT_EQ(c.hosts[1].evaluators, 2);
  EXPECT_EQ(c.hosts[1].workers, 8);
}

TEST(LaunchPlan, StartsDiscoveryThenTheLoopInOrderAcrossHosts) {
  const HostsConfig c = HostsConfig::Load(kThree);
  const LaunchPlan plan = PlanLaunch(c, {.dart = "/opt/dart/bin/dart"});
  std::vector<std::string> order;
  for (const auto& p : plan.processes) order.push_back(p.host + "/" + p.name);
  EXPECT_EQ(order, (std::vector<std::string>{"head/discovery-0", "head/archive", "head/trainer",
                                             "head/generator", "gpu-a/evaluator-0",
                                             "gpu-a/evaluator-1", "gpu-b/evaluator-2",
                                             "gpu-b/evaluator-3", "head/orchestrator"}));
  EXPECT_EQ(plan.profile, "udp");
  EXPECT_EQ(plan.domain, 0);
  const PlannedProcess& archive = plan.processes[1];
  EXPECT_EQ(archive.service_id, "ci/archive");
  // This host: sh -c 'cd WORKDIR && exec "$@"' then the command.
  EXPECT_EQ(archive.argv[0], "sh");
  EXPECT_EQ(archive.argv[3], "/var/lib/dart");
  EXPECT_TRUE(Contains(archive.command, "--discovery-server"));
  EXPECT_TRUE(Contains(archive.command, "192.168.1.10:11811"));
  EXPECT_TRUE(Contains(archive.command, "DART_HOST=head"));
  EXPECT_TRUE(Contains(archive.command, "/opt/dart/bin/dart"));
  // An ssh host: the prefix, then one quoted line for the remote shell.
  const PlannedProcess& e2 = plan.processes[6];
  EXPECT_EQ(e2.service_id, "ci/evaluator-2");
  ASSERT_EQ(e2.argv.size(), 4u);
  EXPECT_EQ(e2.argv[0], "ssh");
  EXPECT_NE(e2.argv[3].find("'mkdir -p \"$0\" && cd \"$0\" && exec \"$@\"' /var/lib/dart env"),
            std::string::npos)
      << e2.argv[3];
  EXPECT_NE(e2.argv[3].find("--index 2 --workers 8"), std::string::npos) << e2.argv[3];
  // The Discovery Server: the fastdds discovery arguments.
  const std::vector<std::string> want = {"discovery",    "-i", "0",    "-l",
                                         "192.168.1.10", "-p", "11811"};
  const auto& d = plan.processes[0].command;
  EXPECT_TRUE(std::search(d.begin(), d.end(), want.begin(), want.end()) != d.end());
}

TEST(LaunchPlan, OneHostAloneKeepsItsEvaluatorIndices) {
  const HostsConfig c = HostsConfig::Load(kThree);
  const LaunchPlan plan = PlanLaunch(c, {.hosts = {"gpu-b"}});
  ASSERT_EQ(plan.processes.size(), 2u);
  EXPECT_EQ(plan.processes[0].service_id, "ci/evaluator-2");
  EXPECT_EQ(plan.processes[1].service_id, "ci/evaluator-3");
  try {
    PlanLaunch(c, {.hosts = {"gpu-c"}});
    FAIL() << "expected an error";
  } catch (const dart::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no host 'gpu-c'; did you mean 'gpu-a'?"),
              std::string::npos)
        << e.what();
  }
}

TEST(LaunchPlan, NetnsPrefixIsAnArgumentListAndOverridesReachEveryService) {
  const HostsConfig c = HostsConfig::Parse(
      "pipeline: pipeline/ci.yaml\n"
      "set: [loop.samples=3]\n"
      "dds: {domain: 77, discovery_server: '10.1.2.1:11811;10.1.2.2:11812'}\n"
      "hosts:\n"
      "  - {name: a, remote: 'ip netns exec ns1', services: [archive, trainer, generator,\n"
      "     orchestrator]}\n"
      "  - {name: b, remote: [ip, netns, exec, ns2], services: [evaluator], workers: 1}\n",
      "hosts.yaml");
  const LaunchPlan plan = PlanLaunch(c, {.overrides = {"run.dir=/tmp/x"}});
  EXPECT_EQ(plan.domain, 77);
  EXPECT_EQ(plan.discovery_servers->ToString(), "10.1.2.1:11811;10.1.2.2:11812");
  const PlannedProcess& e = plan.processes[3];
  EXPECT_EQ(e.name, "evaluator-0");
  EXPECT_EQ(std::vector<std::string>(e.argv.begin(), e.argv.begin() + 5),
            (std::vector<std::string>{"ip", "netns", "exec", "ns2", "env"}));
  EXPECT_TRUE(Contains(e.argv, "loop.samples=3"));
  EXPECT_TRUE(Contains(e.argv, "run.dir=/tmp/x"));
  EXPECT_TRUE(Contains(e.argv, "77"));
}

// The identity after --identity in a command ("" when it has none).
std::string IdentityIn(const std::vector<std::string>& command) {
  auto it = std::find(command.begin(), command.end(), "--identity");
  return it == command.end() || it + 1 == command.end() ? "" : *(it + 1);
}

TEST(LaunchPlan, SecurityGivesEachProcessItsIdentity) {
  auto plan_with = [](const std::string& security) {
    const std::string yaml =
        "pipeline: pipeline/ci.yaml\n"
        "dds: {profile: secure, security: " +
        security +
        "}\n"
        "hosts:\n"
        "  - {name: head, services: [archive, trainer, generator, orchestrator, monitor]}\n"
        "  - {name: gpu-a, services: [evaluator], evaluators: 2}\n";
    return PlanLaunch(HostsConfig::Parse(yaml, "hosts.yaml"), {});
  };
  const LaunchPlan by_service = plan_with("{dir: /etc/dart/pki}");
  std::vector<std::string> identities;
  for (const auto& p : by_service.processes) {
    identities.push_back(p.name + "=" + IdentityIn(p.command));
    EXPECT_TRUE(Contains(p.command, "/etc/dart/pki")) << p.name;
    EXPECT_TRUE(Contains(p.command, "secure")) << p.name;
  }
  EXPECT_EQ(identities,
            (std::vector<std::string>{"archive=archive", "trainer=trainer", "generator=generator",
                                      "evaluator-0=evaluator", "evaluator-1=evaluator",
                                      "orchestrator=orchestrator", "monitor=monitor"}));
  ASSERT_TRUE(by_service.security.has_value());
  EXPECT_EQ(by_service.security->name, "launch");
  EXPECT_EQ(by_service.security->dir, "/etc/dart/pki");

  const LaunchPlan by_host = plan_with("{dir: /pki, identity: host}");
  EXPECT_EQ(IdentityIn(by_host.processes[0].command), "head");
  EXPECT_EQ(IdentityIn(by_host.processes[3].command), "gpu-a");
  EXPECT_EQ(by_host.security->name, "launch");
  const LaunchPlan fixed = plan_with("{dir: /pki, identity: lab}");
  EXPECT_EQ(IdentityIn(fixed.processes[3].command), "lab");
  EXPECT_EQ(fixed.security->name, "lab");
  // Without dds.security nothing is added (the launcher's own flags, if any, are inherited).
  const LaunchPlan plain = PlanLaunch(HostsConfig::Parse(Hosts(), "hosts.yaml"), {});
  EXPECT_FALSE(plain.security.has_value());
  EXPECT_EQ(IdentityIn(plain.processes[0].command), "");
}

TEST(LaunchPlan, InitialPeersReachEveryProcessAndTheLauncher) {
  const std::string yaml =
      "pipeline: pipeline/ci.yaml\n"
      "dds: {profile: secure, initial_peers: [10.1.0.1, 10.1.0.2], security: {dir: /pki}}\n" +
      Hosts().substr(Hosts().find("hosts:"));
  const HostsConfig c = HostsConfig::Parse(yaml, "hosts.yaml");
  ASSERT_TRUE(c.initial_peers.has_value());
  EXPECT_EQ(c.initial_peers->ToString(), "10.1.0.1;10.1.0.2");
  const LaunchPlan plan = PlanLaunch(c, {});
  ASSERT_TRUE(plan.initial_peers.has_value());
  EXPECT_EQ(plan.initial_peers->ToString(), "10.1.0.1;10.1.0.2");
  EXPECT_FALSE(plan.discovery_servers.has_value());
  for (const auto& p : plan.processes) {
    const auto at = std::find(p.command.begin(), p.command.end(), "--initial-peers");
    ASSERT_NE(at, p.command.end()) << p.name;
    EXPECT_EQ(*(at + 1), "10.1.0.1;10.1.0.2") << p.name;
    EXPECT_FALSE(Contains(p.command, "--discovery-server")) << p.name;
  }
  // The launcher's own --initial-peers wins over the file's; a ';' string reads as the list.
  const LaunchPlan over = PlanLaunch(c, {.initial_peers = dds::InitialPeers::Parse("h1", "flag")});
  EXPECT_TRUE(Contains(over.processes[0].command, "h1"));
  const HostsConfig as_text = HostsConfig::Parse(
      "pipeline: pipeline/ci.yaml\ndds: {initial_peers: '10.1.0.1; 10.1.0.2'}\n" +
          Hosts().substr(Hosts().find("hosts:")),
      "hosts.yaml");
  EXPECT_EQ(as_text.initial_peers, c.initial_peers);
  // Servers named by the launcher and peers by the file: refused, not silently one of them.
  EXPECT_THROW(
      PlanLaunch(c, {.discovery_servers = dds::DiscoveryServers::Parse("10.1.0.9", "flag")}),
      dart::Error);
}

TEST(HostsConfig, BadFilesSayWhatAndWhere) {
  EXPECT_NE(Error(Hosts("  - {name: c, services: [evaluater]}\n"))
                .find("host 'c': unknown service 'evaluater'"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [evaluater]}\n")).find("did you mean 'evaluator'"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [orchestrator]}\n"))
                .find("'orchestrator' is listed on 2 hosts"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\nhosts:\n  - {name: b, services: [evaluator]}\n")
                .find("no host runs the loop's 'archive'"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: b, services: [evaluator]}\n")).find("'b' appears twice"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [monitor], evaluators: 2}\n"))
                .find("'evaluator' is not in its services"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [monitor], workdri: /x}\n")).find("workdri"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: 'c d', services: [monitor]}\n")).find("name 'c d'"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [monitor], discovery: {address: 'x:y'}}\n"))
                .find("discovery.address"),
            std::string::npos);
  EXPECT_NE(Error(Hosts("  - {name: c, services: [monitor], discovery: {address: h, port: 0}}\n"))
                .find("port"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {discovery_server: ';;'}\nhosts: []\n")
                .find("names no server"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {security: {dir: /p, identity: 'a b'}}\n"
                  "hosts: []\n")
                .find("dds.security.identity 'a b': expected 'service'"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {discovery_server: '10.0.0.1',\n"
                  "  security: {dir: /p}}\n" +
                  Hosts().substr(Hosts().find("hosts:")))
                .find("Fast DDS 2.9 cannot run a Discovery Server"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {security: {identity: host}}\nhosts: []\n")
                .find("dir"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {initial_peers: '10.0.0.1:7400'}\n" +
                  Hosts().substr(Hosts().find("hosts:")))
                .find("dds.initial_peers: '10.0.0.1:7400': give the host without a port"),
            std::string::npos);
  EXPECT_NE(Error("pipeline: pipeline/ci.yaml\ndds: {initial_peers: '10.0.0.1',\n"
                  "  discovery_server: '10.0.0.1'}\n" +
                  Hosts().substr(Hosts().find("hosts:")))
                .find("dds.initial_peers and Discovery Servers"),
            std::string::npos);
  EXPECT_THROW(HostsConfig::Load("/nonexistent/hosts.yaml"), dart::Error);
}

TEST(ShellQuote, QuotesOnlyWhatAShellWouldSplit) {
  EXPECT_EQ(ShellQuote("loop.samples=3"), "loop.samples=3");
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote("10.0.0.1:1;;10.0.0.2"), "'10.0.0.1:1;;10.0.0.2'");
  EXPECT_EQ(ShellQuote(""), "''");
}

}  // namespace
}  // namespace dart::launch
