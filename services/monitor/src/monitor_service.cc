#include "dart/monitor/monitor_service.h"

#include "dart/core/log.h"

namespace dart::monitor {

MonitorService::MonitorService(dds::ServiceOptions options, MonitorOptions monitor,
                               std::chrono::milliseconds period)
    : Service(std::move(options)), monitor_options_(std::move(monitor)), period_(period) {}

MonitorService::~MonitorService() { Shutdown(); }

void MonitorService::OnConfigure() { monitor_ = std::make_unique<GraphMonitor>(monitor_options_); }

void MonitorService::OnActivate() {
  running_ = true;
  thread_ = std::thread([this] {
    auto next = std::chrono::steady_clock::now() + period_;
    while (running_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (std::chrono::steady_clock::now() < next) continue;
      next += period_;
      const GraphSnapshot snap = monitor_->Snapshot();
      SetSlots(0, 0);
      Count("snapshots");
      spdlog::info("\n{}", ToText(snap));
    }
  });
}

void MonitorService::OnDeactivate() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void MonitorService::OnShutdown() {
  OnDeactivate();
  monitor_.reset();
}

}  // namespace dart::monitor
