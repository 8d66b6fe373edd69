// Launcher: starts the planned processes (launch_plan.h) in order, each as a child of this one
// (its remote prefix makes it run on its host; its output goes to LOG_DIR/<host>.<name>.log),
// follows them on dart/status, reports every change of a process's state (started, the
// service's lifecycle state, lost, exited), and stops them all: when the orchestrator exits (the
// run is over), on SIGINT/SIGTERM (dds::ShutdownSignal), or after `duration_s`. Stopping sends
// SIGTERM in reverse start order and SIGKILL to whatever is left after the grace period.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dart/launch/hosts_config.h"
#include "dart/launch/launch_plan.h"

namespace dart::launch {

struct LaunchOptions {
  std::filesystem::path log_dir = "logs/launch";  // one log per process
  double stop_grace_s = 20;                       // SIGTERM, then SIGKILL after this
  double duration_s = 0;         // stop after this long (0: when the run ends or on signal)
  double start_spacing_s = 0.2;  // between two starts
  std::function<void(const std::string&)> print = nullptr;  // status lines (default: stdout)
};

// What the launcher knows of one process.
struct ProcessView {
  std::string host, name, service_id;
  int pid = -1;
  int exit_code = -1;  // once exited
  std::string state;   // "starting", "configuring", "active", ..., "lost", "exited N"
};

class Launcher {
 public:
  Launcher(LaunchPlan plan, LaunchOptions options);
  ~Launcher();

  // Starts everything, follows it, stops it (see above). Returns the orchestrator's exit code
  // when it was part of the plan, else 0.
  int Run();
  std::vector<ProcessView> View();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dart::launch
