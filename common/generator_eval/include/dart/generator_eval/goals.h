// The protocol's novel goals (docs/generator.md, "The goal set"): where they are drawn from and
// the draw itself. Two goal sets, an explicit registry:
//
//   seed_span  (the default) the region the seed clips span: for a task with a seed distance band
//              (pick_place, push, kick) the band (1-2 m) within the heading span of the seeds'
//              goals about the band's origin (the four default pick-and-place seeds: -30 .. +20
//              deg in the start heading frame); for a task without one (handoff) the box the
//              seeds' goals span, axis by axis. Interpolation, what Table II measures.
//   seed_range the task's whole seed range (Task::SampleSeedGoal): for pick_place the whole
//              1-2 m ring, goals behind the robot included.
//
//   GoalRegion r = MakeGoalRegion(task, GoalSet::kSeedSpan, SeedGoals(task, clips));
//   std::vector<Eigen::VectorXd> goals = ProtocolGoals(task, r, 20, /*seed=*/2);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/tasks/task.h"

namespace dart::generator_eval {

enum class GoalSet { kSeedSpan, kSeedRange };

struct GoalSetEntry {
  GoalSet set;
  std::string name;
  std::string description;
};
// The registry, default first.
const std::vector<GoalSetEntry>& GoalSets();
std::vector<std::string> GoalSetNames();
const std::string& GoalSetName(GoalSet set);
// Throws dart::Error naming the nearest registered name for an unknown one.
GoalSet GoalSetFromName(const std::string& name);

// Where the novel goals of one run lie.
struct GoalRegion {
  GoalSet set = GoalSet::kSeedSpan;
  tasks::SeedRange seed;  // the task's seed range (every goal is inside it, but for the box below)
  // seed_span with a distance band: the arc of headings (rad, atan2 of the first two axes about
  // the band's origin) from `heading_from` counter-clockwise to `heading_to`, the smallest arc
  // that holds every seed goal (its width in [0, 2 pi)).
  std::optional<double> heading_from, heading_to;
  // seed_span without a distance band: the per-axis box of the seeds' goals (clamped to the goal
  // axes), used instead of the seed range's sub-ranges.
  std::optional<Eigen::VectorXd> box_min, box_max;
  int seed_goals = 0;  // how many seed goals defined it (seed_span)

  bool Contains(const Eigen::VectorXd& goal) const;
  // One line for the reports, e.g. "the seeds' span: 1-2 m from (0, 0), headings -30.1 .. 19.8
  // deg (4 seed goals)".
  std::string Describe() const;
  nlohmann::json ToJson() const;
};

// The goals the clips achieve (Task::AchievedGoal of each whole clip: what training labels them
// with).
std::vector<Eigen::VectorXd> SeedGoals(const tasks::Task& task,
                                       const std::vector<motion::Clip>& clips);

// The region of `set`; seed_span needs at least one seed goal (throws dart::Error otherwise).
GoalRegion MakeGoalRegion(const tasks::Task& task, GoalSet set,
                          const std::vector<Eigen::VectorXd>& seed_goals);

// `count` goals drawn from the region with std::mt19937_64(seed): seed_range by
// Task::SampleSeedGoal; seed_span with a band uniformly over the area of the annular sector
// (angle uniform in the arc, radius sqrt of a uniform in [d_min^2, d_max^2]), other axes uniform
// in their seed sub-range, rejected outside the seed range; without a band uniform in the box.
std::vector<Eigen::VectorXd> ProtocolGoals(const tasks::Task& task, const GoalRegion& region,
                                           int count, uint64_t seed);

}  // namespace dart::generator_eval
