// ServiceRunner: runs one or several Services in one process over one shared participant, the
// same code whether embedded (`dart run`, several services) or alone (`dart serve <kind>`).
// Start configures then activates every service in the order added; Stop deactivates and
// shuts them down in reverse order, so each one's last status is `finalized`. A failing start
// stops the ones already started and throws.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dart/dds/participant.h"
#include "dart/dds/service.h"

namespace dart::dds {

class ServiceRunner {
 public:
  explicit ServiceRunner(ParticipantOptions options);
  ~ServiceRunner();

  // The participant the services share (created on first use).
  std::shared_ptr<Participant> participant();
  Service& Add(std::unique_ptr<Service> service);
  void Start();
  void Stop();
  // Start, wait for SIGINT/SIGTERM (ShutdownSignal) or `max_seconds` (<= 0: forever), Stop.
  void Run(double max_seconds = 0);
  const std::vector<std::unique_ptr<Service>>& services() const { return services_; }

 private:
  ParticipantOptions options_;
  std::shared_ptr<Participant> participant_;
  std::vector<std::unique_ptr<Service>> services_;
  bool started_ = false;
};

}  // namespace dart::dds
