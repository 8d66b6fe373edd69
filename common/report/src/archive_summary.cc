#include "dart/report/archive_summary.h"

#include <fmt/format.h>

#include "dart/curriculum/curriculum.h"
#include "dart/report/coverage_history.h"

namespace dart::report {

using nlohmann::json;

json SummariseArchive(const archive::Archive& a) {
  const archive::SizeInfo size = a.Size();
  const archive::ResumeState resume = a.Resume();
  json out = {
      {"archive", a.path().string()},
      {"schema_version", a.schema_version()},
      {"file_bytes", size.file_bytes},
      {"elites", size.elites},
      {"bytes_per_elite",
       size.elites > 0 ? json(static_cast<double>(size.file_bytes) / size.elites) : json(nullptr)},
      {"clip_bytes_per_elite",
       size.elites > 0
           ? json(static_cast<double>(size.rollout_bytes + size.reference_bytes) / size.elites)
           : json(nullptr)},
      {"results", resume.results},
      {"latest", resume.any ? json({{"generation", resume.generation},
                                    {"iteration", resume.iteration},
                                    {"results", resume.job_ids_in_iteration.size()}})
                            : json(nullptr)},
      {"tasks", json::object()},
  };
  for (const std::string& task : a.Tasks()) {
    const archive::TaskCounts c = a.Counts(task);
    const CoverageHistory h = ReplayCoverage(a, task);
    // The curriculum as it stands: the zones it would sample from next.
    curriculum::Curriculum cur(h.settings.Grid(), h.settings.target, h.settings.curriculum);
    for (const archive::EliteRow& e : a.Elites(archive::EliteFilter::Task(task))) {
      cur.AddElite(Eigen::Map<const Eigen::VectorXd>(e.goal.data(),
                                                     static_cast<Eigen::Index>(e.goal.size())));
    }
    const auto p = cur.ZoneProbabilities();
    json zones = json::object();
    for (curriculum::Zone z : curriculum::kAllZones) {
      const auto i = static_cast<size_t>(z);
      zones[curriculum::ToString(z)] = {{"bins", cur.counts().zone_bins[i]}, {"draws", p[i]}};
    }
    json per_generation = json::object();
    for (const auto& [g, n] : c.elites_per_generation) per_generation[std::to_string(g)] = n;
    out["tasks"][task] = {
        {"results", c.results},
        {"evaluated", c.evaluated},
        {"errors", c.errors},
        {"fell", c.fell},
        {"out_of_grid", c.out_of_grid},
        {"elites", c.elites},
        {"elites_per_source", c.elites_per_source},
        {"elites_per_generation", per_generation},
        {"elites_per_zone", c.elites_per_zone},
        {"coverage_pct", 100 * h.counts.Coverage()},
        {"covered_bins", h.counts.covered_bins},
        {"target_bins", h.counts.target_bins},
        {"occupied_bins", h.counts.occupied_bins},
        {"bins", h.counts.bins},
        {"best_fitness", c.best_fitness ? json(*c.best_fitness) : json(nullptr)},
        {"mean_elite_fitness_e3",
         c.mean_elite_fitness ? json(1e3 * *c.mean_elite_fitness) : json(nullptr)},
        {"tau_f", h.settings.tau_f},
        {"zones", zones},
        {"settings_from", h.settings_from_archive ? "archive" : "configs"},
    };
  }
  return out;
}

std::string SummaryText(const json& s) {
  std::string out =
      fmt::format("archive {} (schema {}): {} results, {} elites, {:.1f} MB",
                  s.at("archive").get<std::string>(), s.at("schema_version").get<int>(),
                  s.at("results").get<int64_t>(), s.at("elites").get<int64_t>(),
                  s.at("file_bytes").get<double>() / 1e6);
  if (!s.at("bytes_per_elite").is_null()) {
    out += fmt::format(" ({:.0f} bytes per elite, clips {:.0f})",
                       s.at("bytes_per_elite").get<double>(),
                       s.at("clip_bytes_per_elite").get<double>());
  }
  out += "\n";
  if (!s.at("latest").is_null()) {
    out += fmt::format("latest: generation {}, iteration {} ({} results)\n",
                       s["latest"]["generation"].get<int>(), s["latest"]["iteration"].get<int>(),
                       s["latest"]["results"].get<int64_t>());
  }
  for (const auto& [task, t] : s.at("tasks").items()) {
    out += fmt::format(
        "\n{}: {} results ({} evaluated, {} errors, {} fell, {} left the grid), {} elites\n", task,
        t["results"].get<int64_t>(), t["evaluated"].get<int64_t>(), t["errors"].get<int64_t>(),
        t["fell"].get<int64_t>(), t["out_of_grid"].get<int64_t>(), t["elites"].get<int64_t>());
    out += fmt::format(
        "  coverage {:.3f} % ({} of {} target bins within delta_ref), {} bins occupied of {}\n",
        t["coverage_pct"].get<double>(), t["covered_bins"].get<int64_t>(),
        t["target_bins"].get<int64_t>(), t["occupied_bins"].get<int64_t>(),
        t["bins"].get<int64_t>());
    out += fmt::format("  elites per source {}, per generation {}, per zone {}\n",
                       t["elites_per_source"].dump(), t["elites_per_generation"].dump(),
                       t["elites_per_zone"].dump());
    out += "  fitness:";
    out += t["best_fitness"].is_null() ? std::string(" no evaluated elite")
                                       : fmt::format(" best {:.4g}, elite mean {:.3g} x 1e-3",
                                                     t["best_fitness"].get<double>(),
                                                     t["mean_elite_fitness_e3"].get<double>());
    out += fmt::format(" (tau_f {})\n", t["tau_f"].get<double>());
    out += "  next draws:";
    for (const char* z : {"refine", "explore", "frontier"}) {
      out += fmt::format(" {} {} bins {:.1f} %", z, t["zones"][z]["bins"].get<int64_t>(),
                         100 * t["zones"][z]["draws"].get<double>());
      if (std::string(z) != "frontier") out += ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace dart::report
