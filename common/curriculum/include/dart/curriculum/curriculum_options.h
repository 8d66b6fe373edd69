// Settings of the curriculum (paper, "Frontier Target Sampling"): the two distance thresholds
// that cut the goal space into refine / explore / frontier zones and the sampling weight of a
// bin in each zone. Distances are in normalised goal coordinates (every axis mapped to [0, 1]
// over its range, tasks::BinGrid::Normalise). Read from configs/curriculum/default.yaml, where a
// task may override any key under `tasks.<task>` (docs/curriculum.md explains the defaults).
#pragma once

#include <string>

#include "dart/core/config.h"

namespace dart::curriculum {

struct CurriculumOptions {
  double delta_ref = 0.01;  // d(b) < delta_ref: refine (and covered)
  double delta_exp = 0.05;  // delta_ref <= d(b) < delta_exp: explore; beyond: frontier
  double w_ref = 0.1;       // sampling weight of one refine bin (smaller, never 0)
  double w_exp = 1.0;       // of one explore bin (the highest, as in the paper)
  double w_frontier = 0.001;

  // Reads the keys of one level (delta_ref, delta_exp, weights.{refine,explore,frontier}) on top
  // of `base`; checks 0 < delta_ref < delta_exp and weights >= 0 with at least one > 0. The
  // caller checks for unknown keys.
  static CurriculumOptions FromConfig(const Config& cfg, const CurriculumOptions& base);
  // The options of `task` from a curriculum file: the top-level keys, then `tasks.<task>`.
  // `tasks` may only name registered tasks; unknown keys are errors.
  static CurriculumOptions Load(const std::string& path, const std::string& task);
  // configs/curriculum/default.yaml.
  static CurriculumOptions LoadDefault(const std::string& task);
};

}  // namespace dart::curriculum
