// How a task's coverage grew, rebuilt from the archive alone: its elites replayed in discovery
// (insertion) order through the curriculum's distance field with the grid and thresholds the
// archive recorded (archive/task_settings.h). Gives, for every bin within delta_ref of an elite
// (covered, when it lies in the target region), the elite that reached it first, and the
// coverage after every elite, with its time and (generation, iteration).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/archive/task_settings.h"
#include "dart/curriculum/distance_field.h"

namespace dart::report {

struct CoveragePoint {
  int64_t elite_id = -1;
  int generation = 0, iteration = 0;
  double hours = 0;     // since the task's first result
  double coverage = 0;  // covered / target bins after this elite
  int64_t covered_bins = 0;
};

// Coverage at the end of one (generation, iteration).
struct IterationPoint {
  int generation = 0, iteration = 0;
  double hours = 0;  // of its last elite
  double coverage = 0;
  int64_t elites = 0;  // elites so far
};

struct CoverageHistory {
  archive::TaskSettings settings;
  bool settings_from_archive = true;  // false: the archive had none, the configs were used
  int64_t elites = 0;
  // Per bin (flat index): the 1-based rank of the elite that first brought it within delta_ref,
  // 0 if none; that elite's generation; whether the bin lies in the target region.
  std::vector<int64_t> first_rank;
  std::vector<int> first_generation;
  std::vector<uint8_t> in_target;
  std::vector<CoveragePoint> points;   // one per elite, in order
  std::vector<int> generations;        // the generations with elites, sorted
  std::vector<Eigen::VectorXd> seeds;  // achieved goals of the seed and imported elites
  curriculum::CoverageCounts counts;   // after the last elite
  int64_t first_ns = 0;                // the task's first result

  // Hours until coverage first reached `fraction` of the target region; nullopt if never.
  std::optional<double> HoursTo(double fraction) const;
  // One point per (generation, iteration) with elites, in order.
  std::vector<IterationPoint> PerIteration() const;
  // Coverage at the end of a generation (after its last elite; the previous value if it has
  // none).
  double CoverageAfterGeneration(int generation) const;
};

// Throws dart::Error when the task has no results in the archive.
CoverageHistory ReplayCoverage(const archive::Archive& archive, const std::string& task);

}  // namespace dart::report
