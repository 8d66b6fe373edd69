#include "dart/launch/launcher.h"

#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "dart/core/child_process.h"
#include "dart/core/error.h"
#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/security.h"
#include "dart/dds/service.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/dds/topics.h"
#include "statusPubSubTypes.h"

namespace dart::launch {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kLostAfterS = 3.0;  // six missed heartbeats (every 0.5 s)

// argv[0] as a path: posix_spawn does not search $PATH.
std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  Fail("dart launch: program '{}' not found on $PATH", name);
}

struct Heard {
  dart::msg::ServiceStatus status;
  Clock::time_point at;
};

}  // namespace

struct Launcher::State {
  LaunchPlan launch;
  std::vector<PlannedProcess>& plan = launch.processes;
  LaunchOptions options;
  std::vector<std::unique_ptr<ChildProcess>> children;  // parallel to plan (null: not started)
  std::vector<std::string> shown;                       // the state last printed per process
  mutable std::mutex mutex;
  std::map<std::string, Heard> heard;  // by service id
  Clock::time_point start = Clock::now();

  void Print(const std::string& line) const {
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    const std::string text = fmt::format("[{:7.1f} s] {}", s, line);
    if (options.print) {
      options.print(text);
    } else {
      std::fputs((text + "\n").c_str(), stdout);
      std::fflush(stdout);
    }
  }

  std::string StateOf(size_t i) {
    ChildProcess* child = children[i].get();
    if (child == nullptr) return "not started";
    if (!child->Running()) return fmt::format("exited {}", child->exit_code());
    const PlannedProcess& p = plan[i];
    if (p.service_id.empty()) return "running";
    std::lock_guard<std::mutex> lock(mutex);
    auto it = heard.find(p.service_id);
    if (it == heard.end()) return "starting";
    const double age = std::chrono::duration<double>(Clock::now() - it->second.at).count();
    if (age > kLostAfterS) return "lost";
    std::string state = dds::StateName(it->second.status.state());
    if (p.kind == "evaluator") {
      state += fmt::format(" ({} busy, {} free)", it->second.status.busy_slots(),
                           it->second.status.free_slots());
    }
    return state;
  }

  // Prints the processes whose state changed (evaluator slot counts aside).
  void Report() {
    for (size_t i = 0; i < plan.size(); ++i) {
      const std::string state = StateOf(i);
      const std::string key = state.substr(0, state.find(" ("));
      if (key == shown[i]) continue;
      shown[i] = key;
      const PlannedProcess& p = plan[i];
      Print(fmt::format("{:<12} {:<14} {}{}", p.host, p.name, state,
                        p.service_id.empty() ? "" : "  [" + p.service_id + "]"));
    }
  }

  void StopAll() {
    for (size_t i = children.size(); i-- > 0;) {
      if (children[i] && children[i]->Running()) children[i]->Signal(SIGTERM);
    }
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options.stop_grace_s));
    for (size_t i = children.size(); i-- > 0;) {
      if (!children[i]) continue;
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (children[i]->Wait(std::max(left, std::chrono::milliseconds(0))) < 0) {
        Print(fmt::format("{:<12} {:<14} did not stop within {:.0f} s: SIGKILL", plan[i].host,
                          plan[i].name, options.stop_grace_s));
        children[i]->Signal(SIGKILL);
        children[i]->Wait(std::chrono::seconds(5));
      }
    }
    Report();
  }
};

Launcher::Launcher(LaunchPlan plan, LaunchOptions options) : state_(std::make_unique<State>()) {
  state_->launch = std::move(plan);
  state_->options = std::move(options);
  state_->children.resize(state_->plan.size());
  state_->shown.resize(state_->plan.size());
}

Launcher::~Launcher() {
  // Whatever still runs (an exception on the way) is stopped, not left behind.
  bool running = false;
  for (auto& c : state_->children) running = running || (c && c->Running());
  if (running) {
    state_->options.stop_grace_s = std::min(state_->options.stop_grace_s, 5.0);
    state_->StopAll();
  }
}

int Launcher::Run() {
  State& s = *state_;
  std::filesystem::create_directories(s.options.log_dir);
  // The launcher's own eye on the bus, with the same domain, profile, servers and credentials as
  // the rest.
  if (s.launch.security) dds::SetSecurity(*s.launch.security);
  if (s.launch.initial_peers) dds::SetInitialPeersFlag(*s.launch.initial_peers);
  auto participant = dds::Participant::Create({.domain_id = s.launch.domain,
                                               .profile = s.launch.profile,
                                               .name = "dart launch",
                                               .discovery_servers = s.launch.discovery_servers});
  dds::Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks callbacks;
  callbacks.on_sample = [&s](const dart::msg::ServiceStatus& status, const dds::fdds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.heard[status.service_id().to_string()] = Heard{status, Clock::now()};
  };
  dds::Subscriber<dart::msg::ServiceStatusPubSubType> statuses(participant, dds::topics::kStatus,
                                                               dds::TopicClass::kStatus, callbacks);
  s.Print(fmt::format(
      "dart launch: {} process(es) on domain {}, profile {}{}", s.plan.size(), s.launch.domain,
      s.launch.profile,
      s.launch.discovery_servers ? ", Discovery Server(s) " + s.launch.discovery_servers->ToString()
      : s.launch.initial_peers   ? ", initial peers " + s.launch.initial_peers->ToString()
                                 : std::string()));
  std::optional<size_t> orchestrator;
  for (size_t i = 0; i < s.plan.size() && !dds::ShutdownSignal::Requested(); ++i) {
    const PlannedProcess& p = s.plan[i];
    std::vector<std::string> argv = p.argv;
    argv[0] = FindProgram(argv[0]);
    const std::filesystem::path log = s.options.log_dir / (p.host + "." + p.name + ".log");
    s.children[i] = std::make_unique<ChildProcess>(argv, log);
    if (p.kind == "orchestrator") orchestrator = i;
    s.Print(fmt::format("{:<12} {:<14} started, pid {}, log {}", p.host, p.name,
                        s.children[i]->pid(), log.string()));
    s.shown[i] = "starting";
    dds::ShutdownSignal::WaitFor(
        std::chrono::milliseconds(static_cast<int64_t>(s.options.start_spacing_s * 1000)));
  }
  int code = 0;
  while (true) {
    s.Report();
    if (orchestrator && !s.children[*orchestrator]->Running()) {
      code = s.children[*orchestrator]->exit_code();
      s.Print(fmt::format("the orchestrator exited with {}: stopping the rest", code));
      break;
    }
    if (dds::ShutdownSignal::Requested()) {
      s.Print("signal: stopping every process");
      break;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - s.start).count();
    if (s.options.duration_s > 0 && elapsed >= s.options.duration_s) {
      s.Print(fmt::format("{:.0f} s passed: stopping every process", s.options.duration_s));
      break;
    }
    dds::ShutdownSignal::WaitFor(std::chrono::milliseconds(200));
  }
  s.StopAll();
  return code;
}

std::vector<ProcessView> Launcher::View() {
  std::vector<ProcessView> out;
  for (size_t i = 0; i < state_->plan.size(); ++i) {
    ProcessView v;
    v.host = state_->plan[i].host;
    v.name = state_->plan[i].name;
    v.service_id = state_->plan[i].service_id;
    if (state_->children[i]) {
      v.pid = state_->children[i]->pid();
      v.exit_code = state_->children[i]->exit_code();
    }
    v.state = state_->StateOf(i);
    out.push_back(v);
  }
  return out;
}

}  // namespace dart::launch
