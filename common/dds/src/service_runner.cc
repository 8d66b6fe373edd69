#include "dart/dds/service_runner.h"

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/shutdown_signal.h"

namespace dart::dds {

ServiceRunner::ServiceRunner(ParticipantOptions options) : options_(std::move(options)) {}

ServiceRunner::~ServiceRunner() { Stop(); }

std::shared_ptr<Participant> ServiceRunner::participant() {
  if (participant_ == nullptr) participant_ = Participant::Create(options_);
  return participant_;
}

Service& ServiceRunner::Add(std::unique_ptr<Service> service) {
  if (started_) Fail("service runner: cannot add {} after start", service->id());
  for (const auto& existing : services_) {
    if (existing->id() == service->id()) Fail("service runner: duplicate id '{}'", service->id());
  }
  services_.push_back(std::move(service));
  return *services_.back();
}

void ServiceRunner::Start() {
  if (started_) return;
  started_ = true;
  try {
    for (auto& service : services_) service->Configure(participant());
    for (auto& service : services_) service->Activate();
  } catch (...) {
    Stop();
    throw;
  }
  for (auto& service : services_) {
    spdlog::info("service {} ({}) active on domain {}", service->id(), service->kind(),
                 participant()->domain_id());
  }
}

void ServiceRunner::Stop() {
  if (!started_) return;
  started_ = false;
  for (auto it = services_.rbegin(); it != services_.rend(); ++it) {
    if ((*it)->state() == ServiceState::SERVICE_ACTIVE) {
      try {
        (*it)->Deactivate();
      } catch (const Error& e) {
        spdlog::error("{}", e.what());
      }
    }
  }
  for (auto it = services_.rbegin(); it != services_.rend(); ++it) (*it)->Shutdown();
}

void ServiceRunner::Run(double max_seconds) {
  Start();
  if (max_seconds > 0) {
    ShutdownSignal::WaitFor(std::chrono::milliseconds(static_cast<int64_t>(max_seconds * 1000)));
  } else {
    while (!ShutdownSignal::WaitFor(std::chrono::hours(1))) {
    }
  }
  spdlog::info("stopping {} service(s)", services_.size());
  Stop();
}

}  // namespace dart::dds
