// Initial peers (--initial-peers, $DART_INITIAL_PEERS): the list syntax and its errors, and real
// participants on loopback on the test's own domain: two participants of a profile whose only
// discovery target is a dead port never meet; with initial peers added by the process setting
// they do. Profiles without a UDPv4 transport of their own, and peers together with Discovery
// Servers, are refused with a message.
#include "dart/dds/initial_peers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dart/core/error.h"
#include "dart/dds/discovery.h"
#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"

namespace dart::dds {
namespace {

using std::chrono::milliseconds;
using Pub = Publisher<dart::msg::EvalResultPubSubType>;
using Sub = Subscriber<dart::msg::EvalResultPubSubType>;

void ExpectParseError(const std::string& text, const std::string& fragment) {
  test_support::ExpectError([&] { InitialPeers::Parse(text, "--initial-peers"); }, {fragment});
}

// Clears the process setting around each test (the flag is process-wide and exported).
class InitialPeersTest : public ::testing::Test {
 protected:
  void SetUp() override { ClearInitialPeersFlag(); }
  void TearDown() override { ClearInitialPeersFlag(); }
};

TEST_F(InitialPeersTest, ParsesAListOfHosts) {
  const InitialPeers p = InitialPeers::Parse(" 10.0.0.1; head ,10.0.0.3;", "x");
  EXPECT_EQ(p.hosts, (std::vector<std::string>{"10.0.0.1", "head", "10.0.0.3"}));
  EXPECT_EQ(p.ToString(), "10.0.0.1;head;10.0.0.3");
  EXPECT_EQ(InitialPeers::Parse(p.ToString(), "x"), p);

  ExpectParseError("", "--initial-peers: '' names no host");
  ExpectParseError("10.0.0.1:7410", "without a port");
  ExpectParseError("[::1]", "IPv6");
  ExpectParseError("a b", "'a b' is not an IPv4 address or host name");
  ExpectParseError("h;h", "'h' is listed twice");
}

TEST_F(InitialPeersTest, TheFlagIsExportedAndWinsOverTheVariable) {
  setenv(kInitialPeersEnv, "10.9.9.9", 1);
  ASSERT_TRUE(ProcessInitialPeers().has_value());
  EXPECT_EQ(ProcessInitialPeers()->ToString(), "10.9.9.9");
  SetInitialPeersFlag(InitialPeers::Parse("127.0.0.1", "x"));
  EXPECT_EQ(ProcessInitialPeers()->ToString(), "127.0.0.1");
  EXPECT_STREQ(std::getenv(kInitialPeersEnv), "127.0.0.1");
  ClearInitialPeersFlag();
  EXPECT_FALSE(ProcessInitialPeers().has_value());
  setenv(kInitialPeersEnv, "10.0.0.1:1", 1);
  EXPECT_THROW(ProcessInitialPeers(), Error);
  unsetenv(kInitialPeersEnv);
}

// A profile on 127.0.0.1 whose discovery goes only to port 1 (nobody listens there) and that has
// no multicast: its participants find each other only through initial peers added to it.
std::string DeadPeerProfile() {
  const std::filesystem::path file = test_support::MakeTempDir("peers") / "dead_peer.xml";
  std::ofstream(file) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dead_peer_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dead_peer">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>dead_peer_udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address><port>1</port></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
  return file.string();
}

TEST_F(InitialPeersTest, ParticipantsMeetOnlyThroughThem) {
  const std::string profile = DeadPeerProfile();
  const int domain = testing::TestDomain();
  {
    auto a = Participant::Create({.domain_id = domain, .profile = profile, .name = "a"});
    auto b = Participant::Create({.domain_id = domain, .profile = profile, .name = "b"});
    Sub sub(b, topics::kEvalResults, TopicClass::kWork);
    Pub pub(a, topics::kEvalResults, TopicClass::kWork);
    EXPECT_FALSE(pub.WaitForReaders(1, milliseconds(3000))) << "the profile alone discovers";
  }
  SetInitialPeersFlag(InitialPeers::Parse("127.0.0.1", "test"));
  auto c = Participant::Create({.domain_id = domain, .profile = profile, .name = "c"});
  auto d = Participant::Create({.domain_id = domain, .profile = profile, .name = "d"});
  Sub sub(d, topics::kEvalResults, TopicClass::kWork);
  Pub pub(c, topics::kEvalResults, TopicClass::kWork);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(pub.WaitForReaders(1, milliseconds(10000)));
  std::printf("matched through the initial peers in %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

TEST_F(InitialPeersTest, RefusedWhereTheyCannotWork) {
  SetInitialPeersFlag(InitialPeers::Parse("127.0.0.1", "test"));
  // Fast DDS's builtin transports (profile "default") reach 4 participant ids per peer only.
  test_support::ExpectError(
      [] { Participant::Create({.domain_id = testing::TestDomain(), .profile = "default"}); },
      {"has no UDPv4 transport of its own"});
  // A Discovery Server client ignores initial peers: both is an error, not one of them.
  test_support::ExpectError(
      [] {
        Participant::Create({.domain_id = testing::TestDomain(),
                             .profile = "udp",
                             .discovery_servers = DiscoveryServers::Parse("127.0.0.1:1", "test")});
      },
      {"both initial peers"});
}

}  // namespace
}  // namespace dart::dds
