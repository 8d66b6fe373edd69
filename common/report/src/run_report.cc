#include "dart/report/run_report.h"

#include <fmt/format.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "dart/core/error.h"
#include "dart/report/coverage_figure.h"
#include "dart/report/time_figure.h"

namespace dart::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Optional(const std::optional<double>& v, double scale = 1.0) {
  return v ? json(*v * scale) : json(nullptr);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) Fail("cannot write {}", path.string());
}

std::string Cell(const json& v, const char* format = "{:.3g}") {
  if (v.is_null()) return "–";
  if (v.is_number_float()) return fmt::format(fmt::runtime(format), v.get<double>());
  return v.dump();
}

}  // namespace

std::optional<PaperValues> PaperTableI(const std::string& task) {
  // Humanoid-DART's row of Table I: coverage (%), average elite fitness x 1e-3, stability.
  if (task == "push") return PaperValues{61.1, 3.28, 0.60};
  if (task == "kick") return PaperValues{54.8, 19.8, 0.59};
  if (task == "handoff") return PaperValues{51.5, 3.2, 0.43};
  if (task == "pick_place") return PaperValues{96.4, 4.9, 0.60};
  return std::nullopt;
}

fs::path ArchivePath(const fs::path& run_dir) { return run_dir / "archive.sqlite"; }

json TaskMetrics(const archive::Archive& a, const CoverageHistory& h) {
  const archive::TaskCounts c = a.Counts(h.settings.task);
  json per_generation = json::object();
  for (int g : h.generations) {
    per_generation[std::to_string(g)] = 100 * h.CoverageAfterGeneration(g);
  }
  json elites_per_generation = json::object();
  for (const auto& [g, n] : c.elites_per_generation) elites_per_generation[std::to_string(g)] = n;
  const double hours = static_cast<double>(c.last_ns - c.first_ns) / 3.6e12;
  json m = {
      {"task", h.settings.task},
      {"settings_from", h.settings_from_archive ? "archive" : "configs"},
      {"coverage_pct", 100 * h.counts.Coverage()},
      {"covered_bins", h.counts.covered_bins},
      {"target_bins", h.counts.target_bins},
      {"bins", h.counts.bins},
      {"occupied_bins", h.counts.occupied_bins},
      {"occupied_target_bins", h.counts.occupied_target_bins},
      {"delta_ref", h.settings.curriculum.delta_ref},
      {"delta_exp", h.settings.curriculum.delta_exp},
      {"tau_f", h.settings.tau_f},
      {"results", c.results},
      {"evaluated", c.evaluated},
      {"errors", c.errors},
      {"fell", c.fell},
      {"results_out_of_grid", c.out_of_grid},
      {"elites", c.elites},
      {"average_elite_fitness_e3", Optional(c.mean_elite_fitness, 1e3)},
      {"best_fitness", Optional(c.best_fitness)},
      {"object_stability", Optional(c.mean_elite_obj)},
      {"t20_h", Optional(h.HoursTo(0.2))},
      {"t50_h", Optional(h.HoursTo(0.5))},
      {"t80_h", Optional(h.HoursTo(0.8))},
      {"hours", hours},
      {"iterations", h.PerIteration().size()},
      {"coverage_pct_per_generation", per_generation},
      {"elites_per_generation", elites_per_generation},
      {"elites_per_zone", c.elites_per_zone},
      {"elites_per_source", c.elites_per_source},
  };
  if (const auto p = PaperTableI(h.settings.task)) {
    m["paper_table1"] = {{"coverage_pct", p->coverage_pct},
                         {"average_elite_fitness_e3", p->fitness_e3},
                         {"object_stability", p->stability}};
  }
  return m;
}

std::string SummaryMarkdown(const json& metrics) {
  std::string md = "# Run report\n\n";
  md += fmt::format("Rebuilt from `{}` by `dart report`.\n",
                    metrics.at("archive").get<std::string>());
  for (const auto& [task, m] : metrics.at("tasks").items()) {
    const json paper = m.value("paper_table1", json(nullptr));
    auto p = [&](const char* key) {
      return paper.is_null() ? std::string("–") : Cell(paper.at(key));
    };
    md += fmt::format("\n## {}\n\n", task);
    md += "| metric | this run | paper, Table I |\n|---|---|---|\n";
    md += fmt::format("| coverage of the target region (%) | {:.3f} | {} |\n",
                      m.at("coverage_pct").get<double>(), p("coverage_pct"));
    md += fmt::format("| covered / target bins | {} / {} | |\n",
                      m.at("covered_bins").get<int64_t>(), m.at("target_bins").get<int64_t>());
    md += fmt::format("| occupied bins (holding an elite) | {} | |\n",
                      m.at("occupied_bins").get<int64_t>());
    md += fmt::format("| average elite fitness (x 1e-3) | {} | {} |\n",
                      Cell(m.at("average_elite_fitness_e3")), p("average_elite_fitness_e3"));
    md += fmt::format("| object stability (mean R_obj of elites) | {} | {} |\n",
                      Cell(m.at("object_stability")), p("object_stability"));
    md += fmt::format("| t20 / t50 / t80 (h) | {} / {} / {} | |\n", Cell(m.at("t20_h")),
                      Cell(m.at("t50_h")), Cell(m.at("t80_h")));
    md += fmt::format("| elites / results | {} / {} | |\n", m.at("elites").get<int64_t>(),
                      m.at("results").get<int64_t>());
    md += fmt::format("| results that fell / errors / left the grid | {} / {} / {} | |\n",
                      m.at("fell").get<int64_t>(), m.at("errors").get<int64_t>(),
                      m.at("results_out_of_grid").get<int64_t>());
    md += fmt::format("| elites per source | {} | |\n", m.at("elites_per_source").dump());
    md += fmt::format("| elites per zone | {} | |\n", m.at("elites_per_zone").dump());
    md += fmt::format("| elites per generation | {} | |\n", m.at("elites_per_generation").dump());
    md += fmt::format(
        "\nCoverage: bins of the target region within delta_ref = {} (normalised goal units) of "
        "an elite's achieved goal; tau_f = {}. Settings from the {}.\n",
        m.at("delta_ref").get<double>(), m.at("tau_f").get<double>(),
        m.at("settings_from").get<std::string>());
  }
  return md;
}

ReportResult WriteRunReport(const fs::path& run_dir, const std::string& only) {
  const fs::path file = ArchivePath(run_dir);
  if (!fs::exists(file))
    Fail("{}: no archive ({} does not exist)", run_dir.string(), file.string());
  const archive::Archive a = archive::Archive::Open(file);
  std::vector<std::string> tasks = a.Tasks();
  if (tasks.empty()) Fail("archive {}: no results yet", file.string());
  if (!only.empty()) {
    if (std::find(tasks.begin(), tasks.end(), only) == tasks.end()) {
      Fail("archive {}: no results for task '{}' (it has {})", file.string(), only,
           fmt::join(tasks, ", "));
    }
    tasks = {only};
  }
  const fs::path dir = run_dir / "report";
  fs::create_directories(dir);
  ReportResult out;
  out.metrics = {
      {"run_dir", run_dir.string()}, {"archive", file.string()}, {"tasks", json::object()}};
  const bool one = tasks.size() == 1;
  for (const std::string& task : tasks) {
    const CoverageHistory h = ReplayCoverage(a, task);
    out.metrics["tasks"][task] = TaskMetrics(a, h);
    const std::string suffix = one ? "" : "_" + task;
    const fs::path coverage = dir / ("coverage" + suffix + ".png");
    CoverageFigure(h).Write(coverage.string());
    out.files.push_back(coverage);
    const fs::path over_time = dir / ("coverage_over_time" + suffix + ".png");
    if (!cv::imwrite(over_time.string(), DrawCoverageOverTime(h))) {
      Fail("cannot write {}", over_time.string());
    }
    out.files.push_back(over_time);
  }
  WriteText(dir / "metrics.json", out.metrics.dump(2) + "\n");
  out.files.push_back(dir / "metrics.json");
  WriteText(dir / "summary.md", SummaryMarkdown(out.metrics));
  out.files.push_back(dir / "summary.md");
  return out;
}

}  // namespace dart::report
