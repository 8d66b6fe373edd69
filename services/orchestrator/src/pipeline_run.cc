#include "dart/orchestrator/pipeline_run.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>

#include "dart/archive/archive.h"
#include "dart/core/child_process.h"
#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/shutdown_signal.h"
#include "dart/orchestrator/pipeline_services.h"
#include "dart/orchestrator/pipeline_watch.h"
#include "dart/report/coverage_history.h"
#include "dart/report/run_report.h"

namespace dart::orchestrator {
namespace fs = std::filesystem;
namespace {

using SteadyClock = std::chrono::steady_clock;

double Since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// The progress display: one line redrawn in place on a terminal, a line every 10 s otherwise.
class Display {
 public:
  explicit Display(bool on) : on_(on), tty_(isatty(STDERR_FILENO) == 1) {}
  void Show(const PipelineView& view, double elapsed_s) {
    if (!on_) return;
    const std::string line = ProgressLine(view, elapsed_s);
    if (tty_) {
      fmt::print(stderr, "\r{:<150.150}", line);
      std::fflush(stderr);
    } else if (Since(last_) >= 10 || line.substr(0, 30) != last_line_.substr(0, 30)) {
      fmt::print(stderr, "{}\n", line);
      last_ = SteadyClock::now();
    }
    last_line_ = line;
  }
  void End() {
    if (on_ && tty_) fmt::print(stderr, "\n");
  }

 private:
  bool on_, tty_;
  SteadyClock::time_point last_ = SteadyClock::now();
  std::string last_line_;
};

void Summarise(const PipelineOptions& options, RunSummary& summary) {
  const fs::path file = report::ArchivePath(options.run_dir);
  if (!fs::exists(file)) return;
  try {
    const report::ReportResult r = report::WriteRunReport(options.run_dir, options.task);
    if (r.metrics.contains("tasks") && r.metrics["tasks"].contains(options.task)) {
      summary.metrics = r.metrics["tasks"][options.task];
    } else {
      summary.metrics = r.metrics;
    }
  } catch (const std::exception& e) {
    spdlog::warn("report: {}", e.what());
  }
  try {
    const archive::Archive archive = archive::Archive::Open(file);
    const report::CoverageHistory h = report::ReplayCoverage(archive, options.task);
    summary.elites = h.elites;
    summary.coverage = h.counts.Coverage();
    summary.seed_elites = static_cast<int64_t>(h.seeds.size());
    if (summary.seed_elites > 0 && static_cast<size_t>(summary.seed_elites) <= h.points.size()) {
      summary.seed_coverage = h.points[static_cast<size_t>(summary.seed_elites) - 1].coverage;
    }
  } catch (const std::exception& e) {
    spdlog::warn("coverage: {}", e.what());
  }
}

RunSummary RunEmbedded(const PipelineOptions& o, const RunOptions& run) {
  RunSummary summary;
  dds::ServiceRunner runner(
      {.domain_id = o.domain, .profile = o.profile, .name = "dart run " + o.run_name});
  OrchestratorService* orchestrator = nullptr;
  for (const std::string& name : PipelineServiceNames()) {
    const int count = name == "evaluator" ? o.evaluators : 1;
    for (int i = 0; i < count; ++i) {
      dds::Service& s = runner.Add(MakePipelineService(o, name, i));
      if (name == "orchestrator") orchestrator = dynamic_cast<OrchestratorService*>(&s);
    }
  }
  runner.Start();
  PipelineWatcher watcher(runner.participant(), o.run_name);
  Display display(run.progress);
  const auto start = SteadyClock::now();
  while (true) {
    summary.outcome = orchestrator->WaitUntilFinished(std::chrono::milliseconds(500));
    display.Show(watcher.View(), Since(start));
    if (summary.outcome != Outcome::kRunning) break;
    if (dds::ShutdownSignal::Requested()) {
      summary.outcome = Outcome::kStopped;
      break;
    }
  }
  display.End();
  summary.failure = orchestrator->failure();
  runner.Stop();
  return summary;
}

RunSummary RunProcesses(const PipelineOptions& o, const RunOptions& run) {
  RunSummary summary;
  if (run.dart_binary.empty()) Fail("dart run --processes: the dart program's path is unknown");
  std::vector<std::pair<std::string, ChildProcess>> children;
  for (const std::string& name : PipelineServiceNames()) {
    const int count = name == "evaluator" ? o.evaluators : 1;
    for (int i = 0; i < count; ++i) {
      std::vector<std::string> argv = {run.dart_binary.string(), "serve", name, "--config",
                                       run.config.string()};
      for (const std::string& v : run.overrides) {
        argv.push_back("--set");
        argv.push_back(v);
      }
      if (name == "evaluator") {
        argv.push_back("--index");
        argv.push_back(std::to_string(i));
      }
      const std::string label = name == "evaluator" ? fmt::format("evaluator-{}", i) : name;
      children.emplace_back(label, ChildProcess(argv, o.run_dir / "logs" / (label + ".log")));
    }
  }
  auto participant = dds::Participant::Create(
      {.domain_id = o.domain, .profile = o.profile, .name = "dart run " + o.run_name + " (watch)"});
  PipelineWatcher watcher(participant, o.run_name);
  Display display(run.progress);
  const auto start = SteadyClock::now();
  ChildProcess& orchestrator = children.back().second;
  while (orchestrator.Running()) {
    display.Show(watcher.View(), Since(start));
    if (dds::ShutdownSignal::WaitFor(std::chrono::milliseconds(500))) {
      orchestrator.Terminate(std::chrono::seconds(20));
      break;
    }
  }
  display.Show(watcher.View(), Since(start));
  display.End();
  const int code = orchestrator.exit_code();
  const PipelineView view = watcher.View();
  if (dds::ShutdownSignal::Requested()) {
    summary.outcome = Outcome::kStopped;
  } else if (code == 0) {
    summary.outcome = view.state && view.state->phase() == dart::msg::PipelinePhase::PHASE_IDLE
                          ? Outcome::kStopped
                          : Outcome::kDone;
  } else {
    summary.outcome = Outcome::kFailed;
    summary.failure =
        view.state ? view.state->message() : fmt::format("the orchestrator exited with {}", code);
  }
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    if (it->second.Running()) it->second.Terminate(std::chrono::seconds(15));
  }
  return summary;
}

}  // namespace

void PrepareRunDir(const fs::path& run_dir, const std::string& config_file,
                   const std::vector<std::string>& overrides) {
  if (fs::exists(report::ArchivePath(run_dir))) {
    Fail(
        "{} holds a run already ({}): continue it with dart run --resume {}, or choose another "
        "run.name",
        run_dir.string(), report::ArchivePath(run_dir).string(), run_dir.string());
  }
  for (const char* sub : {"logs", "checkpoints", "report", "seeds"}) {
    fs::create_directories(run_dir / sub);
  }
  fs::copy_file(config_file, run_dir / "config.yaml", fs::copy_options::overwrite_existing);
  std::ofstream out(run_dir / "overrides.txt");
  for (const std::string& o : overrides) out << o << "\n";
}

std::pair<fs::path, std::vector<std::string>> ReadRunConfig(const fs::path& run_dir) {
  const fs::path config = run_dir / "config.yaml";
  if (!fs::exists(config)) {
    Fail("{}: not a run directory of dart run ({} is missing)", run_dir.string(), config.string());
  }
  std::vector<std::string> overrides;
  std::ifstream in(run_dir / "overrides.txt");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) overrides.push_back(line);
  }
  return {config, overrides};
}

RunSummary RunPipeline(const PipelineOptions& options, const RunOptions& run) {
  const auto start = SteadyClock::now();
  fs::create_directories(options.run_dir / "logs");
  RunSummary summary = run.processes ? RunProcesses(options, run) : RunEmbedded(options, run);
  summary.wall_s = Since(start);
  Summarise(options, summary);
  return summary;
}

}  // namespace dart::orchestrator
