// The stand-in services (services/demo) embedded in one process over real DDS.
#include "dart/demo/demo_services.h"

#include <gtest/gtest.h>

#include <thread>

#include "dart/dds/service_runner.h"
#include "dart/test_support/status_watcher.h"
#include "dart/test_support/test_domain.h"
#include "dart/wire/clip_message.h"

namespace dart::demo {
namespace {

using dds::ServiceRunner;
using dds::ServiceState;
using dds::testing::LoopbackParticipant;
using dds::testing::StatusWatcher;
using dds::testing::TestDomain;
using std::chrono::milliseconds;

TEST(DemoServices, SwayClipIsAValidClipOnTheWire) {
  const motion::Clip clip = SwayClip(120);
  EXPECT_EQ(clip.frames(), 120);
  EXPECT_TRUE(clip.has_object());
  const motion::Clip back = wire::FromMessage(wire::ToMessage(clip), "sway");
  EXPECT_EQ(back.frames(), 120);
  EXPECT_EQ(back.metadata.at("source"), "demo");
}

TEST(DemoServices, EmbeddedEchoAndProbeExchangeJobs) {
  ServiceRunner runner({.domain_id = TestDomain(), .profile = "loopback", .name = "embedded"});
  auto& echo =
      runner.Add(std::make_unique<EchoService>(ServiceOptions{.id = "echo-a", .kind = "echo"}));
  auto& probe = runner.Add(
      std::make_unique<ProbeService>(ServiceOptions{.id = "probe-a", .kind = "probe"},
                                     ProbeOptions{.target = "echo-a", .period = milliseconds(50)}));
  auto watcher_side = LoopbackParticipant("watcher");
  StatusWatcher watcher(watcher_side);
  runner.Start();
  EXPECT_EQ(echo.state(), ServiceState::SERVICE_ACTIVE);
  EXPECT_EQ(probe.state(), ServiceState::SERVICE_ACTIVE);
  // Wait until the probe reports results in its status counters.
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    std::this_thread::sleep_for(milliseconds(100));
    watcher.WaitForHeartbeats("probe-a", 1, milliseconds(100));
    try {
      const dart::msg::ServiceStatus last = watcher.Last("probe-a");  // keep it alive
      for (const auto& c : last.counters()) {
        if (c.name() == "results_received" && c.value() >= 3) got = true;
      }
    } catch (const std::out_of_range&) {
    }
  }
  EXPECT_TRUE(got);
  runner.Stop();
  EXPECT_EQ(echo.state(), ServiceState::SERVICE_FINALIZED);
  EXPECT_EQ(probe.state(), ServiceState::SERVICE_FINALIZED);
  EXPECT_TRUE(watcher.WaitForState("echo-a", ServiceState::SERVICE_FINALIZED, milliseconds(5000)));
  EXPECT_TRUE(watcher.WaitForState("probe-a", ServiceState::SERVICE_FINALIZED, milliseconds(5000)));
}

}  // namespace
}  // namespace dart::demo
