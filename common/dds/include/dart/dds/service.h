// Service: the base of every pipeline service. A service is built from options, gets its
// participant in Configure, and goes through the lifecycle
//   (created) -Configure-> inactive -Activate-> active -Deactivate-> inactive -Shutdown-> finalized
// Each step runs a virtual On* hook; a hook that throws moves the service to `error` (the
// exception text becomes the status message) and the step throws dart::Error. From `error` only
// Shutdown is allowed. From Configure until Shutdown the service publishes its ServiceStatus on
// dart/status every heartbeat period (keyed by id, MANUAL_BY_TOPIC liveliness, qos.h); the last
// sample it writes is `finalized` (or `error`).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/qos.h"
#include "statusPubSubTypes.h"

namespace dart::dds {

using ServiceState = dart::msg::ServiceState;

// "configuring", "inactive", "active", "deactivating", "finalized", "error".
std::string StateName(ServiceState state);
// Wall-clock nanoseconds since the Unix epoch (the time unit of the dart IDL types).
int64_t NowNs();

struct ServiceOptions {
  std::string id;    // unique in the domain; empty: "<kind>-<host>-<pid>"
  std::string kind;  // the service kind, e.g. "evaluator"
  std::chrono::milliseconds heartbeat_period = kHeartbeatPeriod;
};

class Service {
 public:
  explicit Service(ServiceOptions options);
  virtual ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  void Configure(std::shared_ptr<Participant> participant);
  void Activate();
  void Deactivate();
  // Always allowed; idempotent. Deactivates first if active. Never throws: a failing
  // OnDeactivate/OnShutdown leaves the service in `error` with the message set.
  void Shutdown();

  ServiceState state() const;
  const std::string& id() const { return options_.id; }
  const std::string& kind() const { return options_.kind; }
  std::string message() const;

  // Stops (true) or resumes the heartbeat: a stuck service, for tests of liveliness loss.
  void PauseHeartbeat(bool paused) { heartbeat_paused_ = paused; }
  // Publishes the status now (also done on every state change).
  void PublishStatus();
  // A counter of the status (0 when never counted).
  uint64_t Counter(const std::string& counter) const;

 protected:
  virtual void OnConfigure() {}
  virtual void OnActivate() {}
  virtual void OnDeactivate() {}
  virtual void OnShutdown() {}

  Participant& participant() const { return *participant_; }
  const std::shared_ptr<Participant>& participant_ptr() const { return participant_; }
  // Slots and counters reported in the status.
  void SetSlots(uint32_t free_slots, uint32_t busy_slots);
  void Count(const std::string& counter, uint64_t delta = 1);
  void SetMessage(const std::string& message);

 private:
  enum class Step { kConfigure, kActivate, kDeactivate, kShutdown };
  void RunHook(Step step);
  void SetState(ServiceState state, const std::string& message = "");
  void HeartbeatLoop();
  void StopHeartbeat();

  ServiceOptions options_;
  std::shared_ptr<Participant> participant_;
  std::unique_ptr<Publisher<dart::msg::ServiceStatusPubSubType>> status_writer_;
  bool configured_ = false;
  bool shut_down_ = false;

  mutable std::mutex mutex_;
  ServiceState state_ = ServiceState::SERVICE_CONFIGURING;
  std::string message_;
  uint32_t free_slots_ = 0;
  uint32_t busy_slots_ = 0;
  std::map<std::string, uint64_t> counters_;
  int64_t started_ns_ = 0;
  uint64_t heartbeat_ = 0;

  std::mutex write_mutex_;  // one status sample at a time
  std::thread heartbeat_thread_;
  std::mutex heartbeat_mutex_;
  std::condition_variable heartbeat_cv_;
  bool heartbeat_stop_ = false;
  std::atomic<bool> heartbeat_paused_{false};
};

}  // namespace dart::dds
