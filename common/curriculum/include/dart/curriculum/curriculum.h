// The curriculum (paper, Algorithm 1 line 10, "Frontier Target Sampling"): the distance field
// over the elites' achieved goals, a sampling weight per zone, and goal sampling with
// P(b) = w_b / sum_b' w_b'; a sampled goal is uniform inside its bin.
//
//   auto task = dart::tasks::LoadTask("pick_place");
//   dart::curriculum::Curriculum cur(*task, dart::curriculum::CurriculumOptions::LoadDefault(
//                                              "pick_place"));
//   cur.AddElite(achieved_goal);                     // Algorithm 1, line 13 (after relabelling)
//   std::mt19937_64 rng(7);
//   auto goals = cur.Sample(3000, rng);              // deterministic for a given rng state
#pragma once

#include <Eigen/Core>
#include <array>
#include <random>
#include <vector>

#include "dart/curriculum/curriculum_options.h"
#include "dart/curriculum/distance_field.h"
#include "dart/tasks/task.h"

namespace dart::curriculum {

struct SampledGoal {
  Eigen::VectorXd goal;  // the task's goal axes
  int64_t bin = -1;      // flat bin index (tasks::BinGrid::BinIndex of the goal)
  Zone zone = Zone::kFrontier;
};

class Curriculum {
 public:
  // The task's grid and target region.
  Curriculum(const tasks::Task& task, CurriculumOptions options);
  Curriculum(tasks::BinGrid grid, tasks::TargetRegion target, CurriculumOptions options);

  const CurriculumOptions& options() const { return options_; }
  const DistanceField& field() const { return field_; }
  const CoverageCounts& counts() const { return field_.counts(); }

  // Adds an elite under the goal it achieved (see DistanceField::Insert).
  InsertResult AddElite(const Eigen::VectorXd& achieved_goal,
                        std::vector<int64_t>* newly_refined = nullptr) {
    return field_.Insert(achieved_goal, newly_refined);
  }

  double Weight(Zone zone) const;
  // P(b) = w_b / sum of w over every bin.
  double Probability(int64_t bin) const;
  // The probability mass of each zone (refine, explore, frontier): bins x weight / total.
  std::array<double, kZones> ZoneProbabilities() const;

  // n goals, each from a bin drawn with P(b) and uniform inside the bin (the last bin of an
  // axis cut at its max). Throws dart::Error when every bin has weight 0.
  std::vector<SampledGoal> Sample(int n, std::mt19937_64& rng) const;

 private:
  double TotalWeight() const;

  CurriculumOptions options_;
  DistanceField field_;
};

}  // namespace dart::curriculum
