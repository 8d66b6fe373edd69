// MonitorService: `dart serve monitor`, the GraphMonitor as a long-running service that logs
// the graph every `period` and publishes its own ServiceStatus (kind "monitor").
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "dart/dds/service.h"
#include "dart/monitor/graph_monitor.h"

namespace dart::monitor {

class MonitorService : public dds::Service {
 public:
  MonitorService(dds::ServiceOptions options, MonitorOptions monitor,
                 std::chrono::milliseconds period = std::chrono::seconds(5));
  ~MonitorService() override;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  MonitorOptions monitor_options_;
  std::chrono::milliseconds period_;
  std::unique_ptr<GraphMonitor> monitor_;
  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace dart::monitor
