// Service lifecycle, status heartbeat and liveliness, with real participants.
#include "dart/dds/service.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>

#include "dart/core/error.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/topics.h"
#include "dart/test_support/status_watcher.h"
#include "dart/test_support/test_domain.h"

namespace dart::dds {
namespace {

using std::chrono::milliseconds;
using testing::LoopbackParticipant;
using testing::StatusWatcher;
using testing::TestDomain;

class FlakyService : public Service {
 public:
  explicit FlakyService(std::string fail_in)
      : Service({.id = "flaky", .kind = "test"}), fail_in_(std::move(fail_in)) {}
  ~FlakyService() override { Shutdown(); }
  std::vector<std::string> calls;

 protected:
  void OnConfigure() override { Step("configure"); }
  void OnActivate() override { Step("activate"); }
  void OnDeactivate() override { Step("deactivate"); }
  void OnShutdown() override { Step("shutdown"); }

 private:
  void Step(const std::string& name) {
    calls.push_back(name);
    if (name == fail_in_) throw std::runtime_error("boom in " + name);
  }
  std::string fail_in_;
};

TEST(Service, LifecycleTransitionsAreSeenOnStatus) {
  auto monitor_side = LoopbackParticipant("watcher");
  StatusWatcher watcher(monitor_side);
  auto service_side = LoopbackParticipant("service");
  FlakyService service("");
  EXPECT_THROW(service.Activate(), Error);  // not configured yet
  service.Configure(service_side);
  EXPECT_EQ(service.state(), ServiceState::SERVICE_INACTIVE);
  ASSERT_TRUE(watcher.WaitForState("flaky", ServiceState::SERVICE_INACTIVE, milliseconds(10000)));
  service.Activate();
  ASSERT_TRUE(watcher.WaitForState("flaky", ServiceState::SERVICE_ACTIVE, milliseconds(5000)));
  EXPECT_THROW(service.Activate(), Error);  // already active
  ASSERT_TRUE(watcher.WaitForHeartbeats("flaky", watcher.Last("flaky").heartbeat() + 3,
                                        milliseconds(5000)));
  const auto status = watcher.Last("flaky");
  EXPECT_EQ(status.kind(), "test");
  EXPECT_EQ(status.pid(), getpid());
  EXPECT_GT(status.updated_ns(), status.started_ns());
  service.Deactivate();
  service.Shutdown();
  EXPECT_EQ(service.state(), ServiceState::SERVICE_FINALIZED);
  ASSERT_TRUE(watcher.WaitForState("flaky", ServiceState::SERVICE_FINALIZED, milliseconds(5000)));
  EXPECT_EQ(service.calls,
            (std::vector<std::string>{"configure", "activate", "deactivate", "shutdown"}));
  const auto states = watcher.States("flaky");
  // configuring may precede discovery; inactive, active, deactivating, inactive, finalized follow.
  auto pos = [&](ServiceState s) { return std::find(states.begin(), states.end(), s); };
  EXPECT_LT(pos(ServiceState::SERVICE_ACTIVE), pos(ServiceState::SERVICE_DEACTIVATING));
  EXPECT_LT(pos(ServiceState::SERVICE_DEACTIVATING), pos(ServiceState::SERVICE_FINALIZED));
}

TEST(Service, FailingHookMovesToError) {
  auto participant = LoopbackParticipant("svc");
  StatusWatcher watcher(participant);
  FlakyService service("activate");
  service.Configure(participant);
  try {
    service.Activate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("activate failed: boom in activate"), std::string::npos);
  }
  EXPECT_EQ(service.state(), ServiceState::SERVICE_ERROR);
  EXPECT_THROW(service.Activate(), Error);
  ASSERT_TRUE(watcher.WaitForState("flaky", ServiceState::SERVICE_ERROR, milliseconds(5000)));
  EXPECT_NE(std::string(watcher.Last("flaky").message()).find("boom"), std::string::npos);
  service.Shutdown();  // still allowed from error, runs OnShutdown
  EXPECT_EQ(service.calls.back(), "shutdown");
  EXPECT_EQ(service.state(), ServiceState::SERVICE_ERROR);
}

// A service that only publishes its status.
class Beating : public Service {
 public:
  Beating() : Service({.id = "hb", .kind = "heartbeat"}) {}
  ~Beating() override { Shutdown(); }
};

TEST(Service, LivelinessLostWhenHeartbeatStops) {
  auto monitor_side = LoopbackParticipant("watcher");
  StatusWatcher watcher(monitor_side);
  Beating service;
  service.Configure(LoopbackParticipant("service"));
  service.Activate();
  ASSERT_TRUE(watcher.WaitForState("hb", ServiceState::SERVICE_ACTIVE, milliseconds(10000)));
  ASSERT_TRUE(watcher.WaitForLiveliness(1, 0, milliseconds(5000)));
  const auto paused_at = std::chrono::steady_clock::now();
  service.PauseHeartbeat(true);
  // Lease 2 s: lost after about 2 s, not before ~1.5 s (the last beat was at most 0.5 s ago).
  ASSERT_TRUE(watcher.WaitForLiveliness(0, 1, milliseconds(6000)));
  const double lost_after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - paused_at).count();
  EXPECT_GT(lost_after, 1.4);
  EXPECT_LT(lost_after, 4.0);
  service.PauseHeartbeat(false);
  ASSERT_TRUE(watcher.WaitForLiveliness(1, 0, milliseconds(5000)));
}

}  // namespace
}  // namespace dart::dds
