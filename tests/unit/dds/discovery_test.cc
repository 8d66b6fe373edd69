// Discovery Servers: the ROS_DISCOVERY_SERVER syntax (parse, errors, round trip), which setting
// wins (option > --discovery-server > $ROS_DISCOVERY_SERVER > profile), and real servers and
// clients on loopback on the test's own domain: clients find each other only through a server,
// and through the second of two redundant servers when the first is gone.
#include "dart/dds/discovery.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <thread>

#include "dart/core/error.h"
#include "dart/dds/discovery_server.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"

namespace dart::dds {
namespace {

using std::chrono::milliseconds;
using Pub = Publisher<dart::msg::EvalResultPubSubType>;
using Sub = Subscriber<dart::msg::EvalResultPubSubType>;

std::string ParseError(const std::string& text) {
  try {
    DiscoveryServers::Parse(text, "--discovery-server");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DiscoveryServers, ParsesTheRosSyntax) {
  const DiscoveryServers one = DiscoveryServers::Parse("127.0.0.1", "x");
  ASSERT_EQ(one.servers.size(), 1u);
  EXPECT_EQ(one.servers[0], (DiscoveryServerAddress{0, "127.0.0.1", 11811}));

  // The position is the id; ";;" skips one; spaces around entries are allowed.
  const DiscoveryServers three = DiscoveryServers::Parse(" 10.0.0.1:12000 ;; ds-host:7 ", "x");
  ASSERT_EQ(three.servers.size(), 2u);
  EXPECT_EQ(three.servers[0], (DiscoveryServerAddress{0, "10.0.0.1", 12000}));
  EXPECT_EQ(three.servers[1], (DiscoveryServerAddress{2, "ds-host", 7}));
  EXPECT_EQ(three.ToString(), "10.0.0.1:12000;;ds-host:7");
  EXPECT_EQ(DiscoveryServers::Parse(three.ToString(), "x"), three);

  const DiscoveryServers second = DiscoveryServers::Parse(";127.0.0.1:11812", "x");
  ASSERT_EQ(second.servers.size(), 1u);
  EXPECT_EQ(second.servers[0].id, 1);
  EXPECT_EQ(second.ToString(), ";127.0.0.1:11812");
}

TEST(DiscoveryServers, BadInputNamesWhereAndWhat) {
  EXPECT_NE(ParseError("").find("names no server"), std::string::npos);
  EXPECT_NE(ParseError(";;").find("names no server"), std::string::npos);
  EXPECT_NE(ParseError("10.0.0.1:http").find("the port 'http' is not a number in 1..65535"),
            std::string::npos)
      << ParseError("10.0.0.1:http");
  EXPECT_NE(ParseError("10.0.0.1:0").find("not a number in 1..65535"), std::string::npos);
  EXPECT_NE(ParseError("10.0.0.1:70000").find("not a number in 1..65535"), std::string::npos);
  EXPECT_NE(ParseError("10.0.0.1:").find("not a number"), std::string::npos);
  EXPECT_NE(ParseError("[::1]:11811").find("IPv6"), std::string::npos);
  EXPECT_NE(ParseError("a b").find("is not an IPv4 address or host name"), std::string::npos);
  // The second entry is server 1 and the message says so, and where the text came from.
  const std::string e = ParseError("10.0.0.1;bad/host");
  EXPECT_NE(e.find("--discovery-server: server 1 'bad/host'"), std::string::npos) << e;
  EXPECT_NE(ParseError(std::string(256, ';') + "10.0.0.1").find("more than 256"),
            std::string::npos);
  EXPECT_EQ(ParseError(std::string(255, ';') + "10.0.0.1"), "");
}

TEST(DiscoveryServers, OptionWinsOverFlagOverEnvironmentOverProfile) {
  ClearDiscoveryServersFlag();
  EXPECT_EQ(ResolveDiscovery().source, DiscoverySource::kProfile);
  EXPECT_FALSE(ResolveDiscovery().servers.has_value());

  ::setenv(kDiscoveryServerEnv, "10.0.0.1", 1);
  DiscoveryChoice c = ResolveDiscovery();
  EXPECT_EQ(c.source, DiscoverySource::kEnvironment);
  EXPECT_EQ(c.servers->ToString(), "10.0.0.1:11811");

  SetDiscoveryServersFlag(DiscoveryServers::Parse("10.0.0.2:5", "flag"));
  c = ResolveDiscovery();
  EXPECT_EQ(c.source, DiscoverySource::kFlag);
  EXPECT_EQ(c.servers->ToString(), "10.0.0.2:5");
  // The flag is exported to child processes.
  EXPECT_STREQ(std::getenv(kDiscoveryServerEnv), "10.0.0.2:5");

  c = ResolveDiscovery(DiscoveryServers::Parse(";10.0.0.3", "option"));
  EXPECT_EQ(c.source, DiscoverySource::kOption);
  EXPECT_EQ(c.servers->ToString(), ";10.0.0.3:11811");

  ClearDiscoveryServersFlag();
  ::setenv(kDiscoveryServerEnv, "10.0.0.1:x", 1);
  try {
    ResolveDiscovery();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("$ROS_DISCOVERY_SERVER: server 0"), std::string::npos)
        << e.what();
  }
  ::unsetenv(kDiscoveryServerEnv);
}

TEST(DiscoveryServers, AppliesClientQosWithTheServersPrefixes) {
  fdds::DomainParticipantQos qos;
  ApplyDiscoveryServers(DiscoveryServers::Parse("127.0.0.1:11900;;localhost:11901", "x"),
                        DiscoveryRole::kSuperClient, qos);
  const auto& d = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT);
  ASSERT_EQ(d.m_DiscoveryServers.size(), 2u);
  EXPECT_EQ(FormatGuidPrefix(d.m_DiscoveryServers.front().guidPrefix),
            "44.53.00.5f.45.50.52.4f.53.49.4d.41");
  EXPECT_EQ(FormatGuidPrefix(d.m_DiscoveryServers.back().guidPrefix),
            "44.53.02.5f.45.50.52.4f.53.49.4d.41");
  const auto& locator = *d.m_DiscoveryServers.back().metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(locator.port, 11901u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator), "127.0.0.1");
  EXPECT_THROW(ApplyDiscoveryServers(DiscoveryServers::Parse("no-such-host.invalid", "x"),
                                     DiscoveryRole::kClient, qos),
               Error);
}

// A port of this test process's own, away from Fast DDS's default ports (7400 + 250 * domain).
uint16_t TestPort(int offset) {
  return static_cast<uint16_t>(40000 + (getpid() % 2000) * 4 + offset);
}

std::shared_ptr<Participant> Client(const std::string& name, const std::string& servers) {
  return Participant::Create({.domain_id = testing::TestDomain(),
                              .profile = "loopback",
                              .name = name,
                              .discovery_servers = DiscoveryServers::Parse(servers, name)});
}

TEST(DiscoveryServer, ClientsFindEachOtherOnlyThroughAServer) {
  const std::string at = "127.0.0.1:" + std::to_string(TestPort(0));
  auto a = Client("client a", at);
  auto b = Client("client b", at);
  EXPECT_EQ(a->discovery_source(), DiscoverySource::kOption);
  Sub sub(b, topics::kEvalResults, TopicClass::kWork);
  Pub pub(a, topics::kEvalResults, TopicClass::kWork);
  // No server yet: clients do not use multicast or initial peers, so they stay apart.
  EXPECT_FALSE(pub.WaitForReaders(1, milliseconds(2000)));

  const auto start = std::chrono::steady_clock::now();
  DiscoveryServer server(
      {.id = 0, .listen = "127.0.0.1", .port = TestPort(0), .domain_id = testing::TestDomain()});
  EXPECT_EQ(server.GuidPrefix(), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
  ASSERT_TRUE(pub.WaitForReaders(1, milliseconds(10000)));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("clients matched %.2f s after the server started\n", s);
  EXPECT_GE(server.Participants(), 2);
  // A second server on the same port fails with a message.
  EXPECT_THROW(DiscoveryServer({.id = 1,
                                .listen = "127.0.0.1",
                                .port = TestPort(0),
                                .domain_id = testing::TestDomain()}),
               Error);
}

TEST(DiscoveryServer, EnvironmentVariableMakesDefaultParticipantsClients) {
  DiscoveryServer server(
      {.id = 0, .listen = "127.0.0.1", .port = TestPort(1), .domain_id = testing::TestDomain()});
  ClearDiscoveryServersFlag();
  ::setenv(kDiscoveryServerEnv, ("127.0.0.1:" + std::to_string(TestPort(1))).c_str(), 1);
  auto a = Participant::Create({.domain_id = testing::TestDomain(), .profile = "loopback"});
  auto b = Participant::Create({.domain_id = testing::TestDomain(), .profile = "loopback"});
  ::unsetenv(kDiscoveryServerEnv);
  EXPECT_EQ(a->discovery_source(), DiscoverySource::kEnvironment);
  Sub sub(b, topics::kEvalResults, TopicClass::kWork);
  Pub pub(a, topics::kEvalResults, TopicClass::kWork);
  EXPECT_TRUE(pub.WaitForReaders(1, milliseconds(10000)));
  EXPECT_GE(server.Participants(), 2);
}

TEST(DiscoveryServer, SecondRedundantServerKeepsDiscoveryGoing) {
  const std::string both =
      "127.0.0.1:" + std::to_string(TestPort(2)) + ";127.0.0.1:" + std::to_string(TestPort(3));
  const int domain = testing::TestDomain();
  auto first = std::make_unique<DiscoveryServer>(DiscoveryServerOptions{
      .id = 0, .listen = "127.0.0.1", .port = TestPort(2), .domain_id = domain});
  DiscoveryServer second({.id = 1,
                          .listen = "127.0.0.1",
                          .port = TestPort(3),
                          .peers = DiscoveryServers::Parse(both, "peers"),
                          .domain_id = domain});
  auto a = Client("client a", both);
  Sub sub(a, topics::kEvalResults, TopicClass::kWork);
  // Give both servers time to hear of client a, then lose the first one.
  std::this_thread::sleep_for(milliseconds(1500));
  first.reset();
  auto b = Client("client b", both);
  Pub pub(b, topics::kEvalResults, TopicClass::kWork);
  EXPECT_TRUE(pub.WaitForReaders(1, milliseconds(10000)));
}

}  // namespace
}  // namespace dart::dds
