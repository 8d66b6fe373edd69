#include "dart/dds/service.h"

#include <unistd.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/participant.h"
#include "dart/dds/topics.h"

namespace dart::dds {
namespace {

const char* StepName(int step) {
  static const char* names[] = {"configure", "activate", "deactivate", "shutdown"};
  return names[step];
}

}  // namespace

std::string StateName(ServiceState state) {
  switch (state) {
    case ServiceState::SERVICE_CONFIGURING:
      return "configuring";
    case ServiceState::SERVICE_INACTIVE:
      return "inactive";
    case ServiceState::SERVICE_ACTIVE:
      return "active";
    case ServiceState::SERVICE_DEACTIVATING:
      return "deactivating";
    case ServiceState::SERVICE_FINALIZED:
      return "finalized";
    case ServiceState::SERVICE_ERROR:
      return "error";
  }
  return "unknown";
}

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Service::Service(ServiceOptions options) : options_(std::move(options)) {
  if (options_.kind.empty()) Fail("service: no kind given");
  if (options_.id.empty()) {
    options_.id = fmt::format("{}-{}-{}", options_.kind, HostName(), getpid());
  }
  if (options_.id.size() > 64) Fail("service id '{}': longer than 64 characters", options_.id);
  if (options_.heartbeat_period.count() <= 0) {
    Fail("service {}: heartbeat period must be positive", options_.id);
  }
}

Service::~Service() {
  // Derived classes should call Shutdown() in their destructor (their hooks are gone here);
  // this only stops the heartbeat and says goodbye.
  StopHeartbeat();
  if (status_writer_ != nullptr && state() != ServiceState::SERVICE_FINALIZED &&
      state() != ServiceState::SERVICE_ERROR) {
    SetState(ServiceState::SERVICE_FINALIZED);
    status_writer_->WaitForAcknowledgments(std::chrono::milliseconds(500));
  }
}

ServiceState Service::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

std::string Service::message() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return message_;
}

void Service::SetSlots(uint32_t free_slots, uint32_t busy_slots) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_slots_ = free_slots;
  busy_slots_ = busy_slots;
}

void Service::Count(const std::string& counter, uint64_t delta) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_[counter] += delta;
}

uint64_t Service::Counter(const std::string& counter) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = counters_.find(counter);
  return it == counters_.end() ? 0 : it->second;
}

void Service::SetMessage(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  message_ = message;
}

void Service::PublishStatus() {
  if (status_writer_ == nullptr) return;
  dart::msg::ServiceStatus status;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status.service_id(options_.id);
    status.kind(options_.kind);
    status.host(HostName());
    status.pid(static_cast<int32_t>(getpid()));
    status.state(state_);
    status.free_slots(free_slots_);
    status.busy_slots(busy_slots_);
    status.started_ns(started_ns_);
    status.updated_ns(NowNs());
    status.heartbeat(++heartbeat_);
    status.message(message_);
    for (const auto& [name, value] : counters_) {
      dart::msg::Counter counter;
      counter.name(name);
      counter.value(value);
      status.counters().push_back(counter);
    }
  }
  std::lock_guard<std::mutex> lock(write_mutex_);
  try {
    status_writer_->Write(status);
  } catch (const Error& e) {
    spdlog::warn("service {}: {}", options_.id, e.what());
  }
}

void Service::SetState(ServiceState state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    if (!message.empty() || state != ServiceState::SERVICE_ERROR) message_ = message;
  }
  spdlog::debug("service {}: {}{}", options_.id, StateName(state),
                message.empty() ? "" : ": " + message);
  PublishStatus();
}

void Service::RunHook(Step step) {
  try {
    switch (step) {
      case Step::kConfigure:
        OnConfigure();
        break;
      case Step::kActivate:
        OnActivate();
        break;
      case Step::kDeactivate:
        OnDeactivate();
        break;
      case Step::kShutdown:
        OnShutdown();
        break;
    }
  } catch (const std::exception& e) {
    const std::string what =
        fmt::format("{} failed: {}", StepName(static_cast<int>(step)), e.what());
    SetState(ServiceState::SERVICE_ERROR, what);
    Fail("service {}: {}", options_.id, what);
  }
}

void Service::Configure(std::shared_ptr<Participant> participant) {
  if (configured_) Fail("service {}: already configured", options_.id);
  if (participant == nullptr) Fail("service {}: no participant", options_.id);
  participant_ = std::move(participant);
  status_writer_ = std::make_unique<Publisher<dart::msg::ServiceStatusPubSubType>>(
      participant_, topics::kStatus, TopicClass::kStatus);
  configured_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    started_ns_ = NowNs();
  }
  SetState(ServiceState::SERVICE_CONFIGURING);
  heartbeat_thread_ = std::thread([this] { HeartbeatLoop(); });
  RunHook(Step::kConfigure);
  SetState(ServiceState::SERVICE_INACTIVE);
}

void Service::Activate() {
  if (state() != ServiceState::SERVICE_INACTIVE) {
    Fail("service {}: cannot activate from state {}", options_.id, StateName(state()));
  }
  RunHook(Step::kActivate);
  SetState(ServiceState::SERVICE_ACTIVE);
}

void Service::Deactivate() {
  if (state() != ServiceState::SERVICE_ACTIVE) {
    Fail("service {}: cannot deactivate from state {}", options_.id, StateName(state()));
  }
  SetState(ServiceState::SERVICE_DEACTIVATING);
  RunHook(Step::kDeactivate);
  SetState(ServiceState::SERVICE_INACTIVE);
}

void Service::Shutdown() {
  if (!configured_ || shut_down_) return;
  shut_down_ = true;
  try {
    if (state() == ServiceState::SERVICE_ACTIVE) Deactivate();
    RunHook(Step::kShutdown);
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
  }
  StopHeartbeat();
  if (state() != ServiceState::SERVICE_ERROR) SetState(ServiceState::SERVICE_FINALIZED);
  // Give late readers the final status before the writer goes away.
  status_writer_->WaitForAcknowledgments(std::chrono::milliseconds(1000));
}

void Service::HeartbeatLoop() {
  std::unique_lock<std::mutex> lock(heartbeat_mutex_);
  while (!heartbeat_cv_.wait_for(lock, options_.heartbeat_period,
                                 [this] { return heartbeat_stop_; })) {
    if (heartbeat_paused_) continue;
    lock.unlock();
    PublishStatus();
    lock.lock();
  }
}

void Service::StopHeartbeat() {
  {
    std::lock_guard<std::mutex> lock(heartbeat_mutex_);
    heartbeat_stop_ = true;
  }
  heartbeat_cv_.notify_all();
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
}

}  // namespace dart::dds
