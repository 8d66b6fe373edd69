#include "dart/archive/elite_rule.h"

#include <fmt/format.h>

#include "dart/core/error.h"

namespace dart::archive {

void SetFitness(const fitness::FitnessResult& f, ResultRecord& r) {
  r.evaluated = true;
  r.fitness = f.fitness;
  r.product = f.product;
  r.gate = f.gate;
  const auto terms = f.TermValues();
  for (size_t k = 0; k < terms.size(); ++k) r.terms[k] = terms[k];
}

std::string ApplyEliteRule(const tasks::BinGrid& grid, double tau_f, ResultRecord& r) {
  if (!(tau_f > 0 && tau_f <= 1)) Fail("elite rule: tau_f must be in (0, 1], got {}", tau_f);
  r.elite = false;
  r.bin = -1;
  r.out_of_grid = false;
  if (!r.achieved_goal.empty()) {
    const Eigen::Map<const Eigen::VectorXd> goal(r.achieved_goal.data(),
                                                 static_cast<Eigen::Index>(r.achieved_goal.size()));
    if (goal.size() != grid.dims()) {
      Fail("elite rule: result {} achieved a goal of {} values, the goal space has {} axes",
           r.job_id, goal.size(), grid.dims());
    }
    // A goal that is not a number, or outside the grid with kReject, lies in no bin.
    if (goal.allFinite() && (grid.Contains(goal) || grid.policy() == tasks::OutOfRange::kClamp)) {
      r.bin = grid.BinIndex(grid.Clamp(goal));
    } else {
      r.out_of_grid = true;
    }
  }
  if (!r.error.empty()) return "error: " + r.error;
  if (r.evaluated) {
    if (r.fell) return "fell" + (r.fall_reason.empty() ? "" : ": " + r.fall_reason);
    if (!(r.gate > 0)) return "gate 0 (early termination)";
    if (!(r.fitness >= tau_f))
      return fmt::format("fitness {:.4g} < tau_f {:.4g}", r.fitness, tau_f);
  }
  if (r.achieved_goal.empty()) return "no achieved goal";
  if (r.out_of_grid) return "the achieved goal left the grid";
  r.elite = true;
  return "";
}

}  // namespace dart::archive
