// Service lifecycle, status heartbeat and liveliness, with real participants.
#include "dart/dds/service.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>

#include "dart/core/error.h"
#include "dart/dds/demo_services.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/topics.h"
#include "test_domain.h"

namespace dart::dds {
namespace {

using std::chrono::milliseconds;
using testing::LoopbackParticipant;
using testing::TestDomain;

// Records every status sample and liveliness change seen on dart/status.
class StatusWatcher {
 public:
  explicit StatusWatcher(std::shared_ptr<Participant> participant) {
    Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks cb;
    cb.on_sample = [this](const dart::msg::ServiceStatus& s, const fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex_);
      states_[s.service_id().c_str()].push_back(s.state());
      last_[s.service_id().c_str()] = s;
      cv_.notify_all();
    };
    cb.on_liveliness = [this](const fdds::LivelinessChangedStatus& status) {
      std::lock_guard<std::mutex> lock(mutex_);
      alive_ = status.alive_count;
      not_alive_ = status.not_alive_count;
      cv_.notify_all();
    };
    reader_ = std::make_unique<Subscriber<dart::msg::ServiceStatusPubSubType>>(
        participant, topics::kStatus, TopicClass::kStatus, cb);
  }
  bool WaitForState(const std::string& id, ServiceState state, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout,
                        [&] { return last_.count(id) > 0 && last_.at(id).state() == state; });
  }
  bool WaitForHeartbeats(const std::string& id, uint64_t n, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout,
                        [&] { return last_.count(id) > 0 && last_.at(id).heartbeat() >= n; });
  }
  bool WaitForLiveliness(int alive, int not_alive, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return alive_ == alive && not_alive_ == not_alive; });
  }
  std::vector<ServiceState> States(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return states_[id];
  }
  dart::msg::ServiceStatus Last(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_.at(id);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, std::vector<ServiceState>> states_;
  std::map<std::string, dart::msg::ServiceStatus> last_;
  int alive_ = 0;
  int not_alive_ = 0;
  std::unique_ptr<Subscriber<dart::msg::ServiceStatusPubSubType>> reader_;
};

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

TEST(Service, LivelinessLostWhenHeartbeatStops) {
  auto monitor_side = LoopbackParticipant("watcher");
  StatusWatcher watcher(monitor_side);
  HeartbeatService service({.id = "hb", .kind = "heartbeat"});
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

TEST(ServiceRunner, EmbeddedEchoAndProbeExchangeJobs) {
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
}  // namespace dart::dds
