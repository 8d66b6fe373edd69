#include "dart/report/coverage_history.h"

#include <algorithm>
#include <set>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/fitness/fitness_options.h"
#include "dart/tasks/task_registry.h"

namespace dart::report {

std::optional<double> CoverageHistory::HoursTo(double fraction) const {
  for (const CoveragePoint& p : points) {
    if (p.coverage >= fraction) return p.hours;
  }
  return std::nullopt;
}

std::vector<IterationPoint> CoverageHistory::PerIteration() const {
  std::vector<IterationPoint> out;
  int64_t n = 0;
  for (const CoveragePoint& p : points) {
    ++n;
    if (out.empty() || out.back().generation != p.generation ||
        out.back().iteration != p.iteration) {
      out.push_back({p.generation, p.iteration, p.hours, p.coverage, n});
    } else {
      out.back().hours = p.hours;
      out.back().coverage = p.coverage;
      out.back().elites = n;
    }
  }
  return out;
}

double CoverageHistory::CoverageAfterGeneration(int generation) const {
  double c = 0;
  for (const CoveragePoint& p : points) {
    if (p.generation > generation) break;
    c = p.coverage;
  }
  return c;
}

CoverageHistory ReplayCoverage(const archive::Archive& archive, const std::string& task) {
  const archive::TaskCounts counts = archive.Counts(task);
  if (counts.results == 0) {
    Fail("archive {}: no results for task '{}'", archive.path().string(), task);
  }
  CoverageHistory h;
  h.first_ns = counts.first_ns;
  if (std::optional<archive::TaskSettings> s = archive::LoadTaskSettings(archive, task)) {
    h.settings = *s;
  } else {
    // An archive written without settings: today's configs.
    const auto t = tasks::LoadTask(task);
    h.settings = archive::TaskSettings::FromTask(
        *t, curriculum::CurriculumOptions::LoadDefault(task),
        fitness::FitnessOptions::Load(ConfigPath("fitness/default.yaml").string()).TauF(task));
    h.settings_from_archive = false;
  }
  curriculum::DistanceField field(h.settings.Grid(), h.settings.target,
                                  h.settings.curriculum.delta_ref, h.settings.curriculum.delta_exp);
  const auto bins = static_cast<size_t>(field.grid().NumBins());
  h.first_rank.assign(bins, 0);
  h.first_generation.assign(bins, 0);
  h.in_target.assign(bins, 0);
  for (size_t b = 0; b < bins; ++b) h.in_target[b] = field.InTarget(static_cast<int64_t>(b));
  std::set<int> generations;
  std::vector<int64_t> newly;
  for (const archive::EliteRow& e : archive.Elites(archive::EliteFilter::Task(task))) {
    const Eigen::Map<const Eigen::VectorXd> goal(e.goal.data(),
                                                 static_cast<Eigen::Index>(e.goal.size()));
    newly.clear();
    field.Insert(goal, &newly);
    ++h.elites;
    for (int64_t b : newly) {
      h.first_rank[static_cast<size_t>(b)] = h.elites;
      h.first_generation[static_cast<size_t>(b)] = e.generation;
    }
    generations.insert(e.generation);
    if (e.source != archive::EliteSource::kGenerated) h.seeds.emplace_back(goal);
    CoveragePoint p;
    p.elite_id = e.id;
    p.generation = e.generation;
    p.iteration = e.iteration;
    p.hours = static_cast<double>(e.created_ns - h.first_ns) / 3.6e12;
    p.coverage = field.counts().Coverage();
    p.covered_bins = field.counts().covered_bins;
    h.points.push_back(p);
  }
  h.generations.assign(generations.begin(), generations.end());
  h.counts = field.counts();
  return h;
}

}  // namespace dart::report
