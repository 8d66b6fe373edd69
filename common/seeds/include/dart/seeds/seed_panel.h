// The seeds panel (`dart seeds panel`): seeds made for a grid of goals across a task's seed range
// and each tracked in MuJoCo by a given tracker and scored by a given fitness function, so that a
// seed configuration is judged on more than its default goals (docs/seeds.md).
//
//   const auto grid = dart::seeds::PanelGrid(*task, {.distances = {1.2, 1.8}});
//   dart::seeds::SeedPanel p = dart::seeds::RunSeedPanel(*task, options, grid, *tracker, fit,
//                                                        robot, {});
//   p.report["summary"]["reached"];
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dart/core/progress.h"
#include "dart/fitness/fitness_function.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_maker.h"
#include "dart/seeds/seed_options.h"
#include "dart/tasks/task.h"
#include "dart/tracking/tracker.h"

namespace dart::seeds {

// The grid's axes; empty: spread across the seed range (6 distances x -25, 0, 25 degrees for
// the polar form, 3 heights x 3 distances for the hand-off's).
struct PanelGridOptions {
  std::vector<double> distances, angles, heights;
};

// The grid as pairs of the task script's goal form (what SeedOptions::goals holds). Throws
// dart::Error for axes of the other form (--angles for the hand-off, --heights for the others).
std::vector<Eigen::Vector2d> PanelGrid(const tasks::Task& task, const PanelGridOptions& options);

struct PanelOptions {
  double tolerance = 0.2;   // a goal is reached when tracked to the end this close to it
  bool keep_seeds = false;  // SeedPanel::seeds holds the clips
};

struct SeedPanel {
  // {rows: [{goal, seed, duration_s, completed, tracked_s, reason, fitness, elite,
  //   box_final_error_m, achieved_goal, goal_error, reached, requested_distance_m,
  //   achieved_distance_m} or {goal, error}], summary: {goals, made, completed, reached,
  //   tolerance, elite, mean_fitness, duration_min_s, duration_max_s, duration_mean_s}}
  nlohmann::json report;
  std::vector<Seed> seeds;  // with PanelOptions::keep_seeds, the seeds made, in grid order
};

// Makes and tracks the seed of every grid goal. Every bad goal is an error before any work; a
// goal that cannot be authored or evaluated is reported in its row and the panel goes on.
SeedPanel RunSeedPanel(const tasks::Task& task, SeedOptions options,
                       const std::vector<Eigen::Vector2d>& grid, tracking::Tracker& tracker,
                       const fitness::FitnessFunction& fitness, const robot::RobotModel& robot,
                       const PanelOptions& panel, Progress* progress = nullptr);

}  // namespace dart::seeds
