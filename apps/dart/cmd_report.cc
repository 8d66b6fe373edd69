// dart report RUN_DIR [--task T] [--json]: the run's report rebuilt from its archive alone:
// report/coverage.png (the paper's Fig. 4 style), report/coverage_over_time.png,
// report/metrics.json, report/summary.md.
#include <fmt/format.h>

#include "commands.h"
#include "dart/report/run_report.h"

namespace dart::cli {

void AddReportCommand(CLI::App& app) {
  struct Args {
    std::string run_dir, task;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "report", "Rebuild a run's report from its archive (coverage figures, metrics, summary)");
  cmd->add_option("run_dir", a->run_dir, "The run folder (holds archive.sqlite)")->required();
  cmd->add_option("--task", a->task, "Only this task (default: every task in the archive)");
  cmd->add_flag("--json", a->json, "Print metrics.json");
  cmd->callback([a] {
    const report::ReportResult r = report::WriteRunReport(a->run_dir, a->task);
    if (a->json) {
      fmt::print("{}\n", r.metrics.dump(2));
      return;
    }
    for (const auto& [task, m] : r.metrics["tasks"].items()) {
      fmt::print("{}: coverage {:.3f} % ({} of {} target bins), {} elites of {} results\n", task,
                 m["coverage_pct"].get<double>(), m["covered_bins"].get<int64_t>(),
                 m["target_bins"].get<int64_t>(), m["elites"].get<int64_t>(),
                 m["results"].get<int64_t>());
    }
    for (const auto& f : r.files) fmt::print("wrote {}\n", f.string());
  });
}

}  // namespace dart::cli
