// The elite rule of Algorithm 1, line 13, with goal relabelling (paper, "Goal Relabeling"): a
// rollout that did not fall and scores fitness >= tau_f enters the archive under the goal it
// *achieved* (tasks::Task::AchievedGoal), whatever goal it was generated for; that one is kept
// beside it (ResultRecord::requested_goal). A rollout whose achieved goal leaves the grid
// (`out_of_range: reject`) is recorded with its result but enters no bin, so it is no elite.
#pragma once

#include <string>

#include "dart/archive/records.h"
#include "dart/fitness/fitness_result.h"
#include "dart/tasks/bin_grid.h"

namespace dart::archive {

// Copies the fitness, its gate and every term into the record (evaluated = true).
void SetFitness(const fitness::FitnessResult& fitness, ResultRecord& record);

// Decides record.elite and fills record.bin and record.out_of_grid from its achieved goal. An
// evaluated record is elite when it has no error, did not fall, passed the gate, has
// fitness >= tau_f and an achieved goal with a bin; an imported one (evaluated = false: a
// dynamically feasible clip, its own rollout) when its goal has a bin. Returns why a record is
// not elite ("" when it is). Throws dart::Error for tau_f outside (0, 1].
std::string ApplyEliteRule(const tasks::BinGrid& grid, double tau_f, ResultRecord& record);

}  // namespace dart::archive
