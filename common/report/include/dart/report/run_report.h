// `dart report RUN_DIR`: the run's report rebuilt from its archive alone (RUN_DIR/archive.sqlite)
// into RUN_DIR/report/: coverage.png (the paper's Fig. 4 style, coverage_figure.h),
// coverage_over_time.png, metrics.json and summary.md. With several tasks in the archive each
// gets coverage_<task>.png and coverage_over_time_<task>.png; metrics.json holds every task.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/report/coverage_history.h"

namespace dart::report {

// The paper's Table I row of a task (Humanoid-DART): coverage %, average elite fitness x 1e-3
// and object stability, printed beside ours. nullopt for a task the paper does not have.
struct PaperValues {
  double coverage_pct = 0, fitness_e3 = 0, stability = 0;
};
std::optional<PaperValues> PaperTableI(const std::string& task);

// The metrics of one task (docs/archive.md lists the keys).
nlohmann::json TaskMetrics(const archive::Archive& archive, const CoverageHistory& history);
// summary.md from metrics.json's object.
std::string SummaryMarkdown(const nlohmann::json& metrics);

// NOLINTNEXTLINE(bugprone-exception-escape): its implicit moves are noexcept (json, vector).
struct ReportResult {
  nlohmann::json metrics;
  std::vector<std::filesystem::path> files;  // written, in order
};

// `task` "" = every task of the archive. Throws dart::Error when RUN_DIR has no archive, the
// archive has no results, or `task` has none.
ReportResult WriteRunReport(const std::filesystem::path& run_dir, const std::string& task = "");

// RUN_DIR/archive.sqlite.
std::filesystem::path ArchivePath(const std::filesystem::path& run_dir);

}  // namespace dart::report
