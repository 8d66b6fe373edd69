#include "dart/seeds/seed_panel.h"

#include <fmt/format.h>

#include <algorithm>

#include "dart/core/error.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tracking/evaluation.h"

namespace dart::seeds {
namespace {

// n values evenly spaced over [lo, hi], each 1% of the span inside it (goals on the seed range's
// boundary are rejected by rounding).
std::vector<double> Spread(double lo, double hi, int n) {
  const double m = 0.01 * (hi - lo);
  std::vector<double> v;
  v.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    v.push_back(n == 1 ? 0.5 * (lo + hi) : lo + m + (hi - lo - 2 * m) * i / (n - 1));
  }
  return v;
}

}  // namespace

std::vector<Eigen::Vector2d> PanelGrid(const tasks::Task& task, const PanelGridOptions& o) {
  const tasks::SeedRange& range = task.spec().seed;
  std::vector<Eigen::Vector2d> grid;
  const SeedScript& script = FindSeedScript(task.name());
  if (script.goal_form == GoalForm::kHeightDistance) {
    if (!o.angles.empty()) {
      Fail("seeds panel: angles are for the tasks whose goals are a distance and an angle, not {}",
           task.name());
    }
    const std::vector<double> h =
        o.heights.empty() ? Spread(range.min[0], range.max[0], 3) : o.heights;
    const std::vector<double> d =
        o.distances.empty() ? Spread(range.min[1], range.max[1], 3) : o.distances;
    for (double x : h) {
      for (double y : d) {
        grid.emplace_back(x, y);
      }
    }
  } else {
    if (!o.heights.empty()) {
      Fail("seeds panel: heights are for the hand-off, not {}", task.name());
    }
    const std::vector<double> d =
        o.distances.empty() ? Spread(range.distance_min, range.distance_max, 6) : o.distances;
    const std::vector<double> ang = o.angles.empty() ? std::vector<double>{-25, 0, 25} : o.angles;
    for (double x : d) {
      for (double y : ang) {
        grid.emplace_back(x, y);
      }
    }
  }
  return grid;
}

SeedPanel RunSeedPanel(const tasks::Task& task, SeedOptions options,
                       const std::vector<Eigen::Vector2d>& grid, tracking::Tracker& tracker,
                       const fitness::FitnessFunction& fitness, const robot::RobotModel& robot,
                       const PanelOptions& panel, Progress* progress) {
  const SeedScript& script = FindSeedScript(task.name());
  const tasks::SeedRange& range = task.spec().seed;
  options.goals.by_task[task.name()] = grid;
  const std::vector<Eigen::VectorXd> goals = DefaultSeedGoals(task, options);
  for (const auto& g : goals) RequireSeedGoal(task, g);  // every bad goal before work
  nlohmann::json rows = nlohmann::json::array();
  int made = 0, completed = 0, elite = 0, reached = 0;
  const bool polar = script.goal_form == GoalForm::kPolar;
  const Eigen::Vector2d origin = range.origin.value_or(Eigen::Vector2d::Zero());
  double fitness_sum = 0, duration_sum = 0, duration_min = 1e9, duration_max = 0;
  SeedPanel out;
  for (size_t i = 0; i < goals.size(); ++i) {
    std::vector<double> g(goals[i].data(), goals[i].data() + goals[i].size());
    nlohmann::json row = {{"goal", g}};
    try {
      Seed seed = MakeSeed(task, goals[i], robot, options, static_cast<int>(i));
      const tracking::EvalReport r = tracking::EvaluateReference(task, tracker, seed.clip, fitness);
      ++made;
      completed += r.rollout.completed ? 1 : 0;
      elite += r.fitness.elite ? 1 : 0;
      fitness_sum += r.fitness.fitness;
      const double duration = seed.clip.duration();
      duration_sum += duration;
      duration_min = std::min(duration_min, duration);
      duration_max = std::max(duration_max, duration);
      row["seed"] = seed.name;
      row["duration_s"] = duration;
      row["completed"] = r.rollout.completed;
      row["tracked_s"] = r.rollout.tracked_duration;
      row["reason"] = r.rollout.reason;
      row["fitness"] = r.fitness.fitness;
      row["elite"] = r.fitness.elite;
      if (r.errors.has_box) {
        row["box_final_error_m"] = r.errors.box_final_error;
      }
      if (r.achieved_goal.size() == goals[i].size()) {
        row["achieved_goal"] = std::vector<double>(r.achieved_goal.data(),
                                                   r.achieved_goal.data() + r.achieved_goal.size());
        const double error = (r.achieved_goal - goals[i]).norm();
        row["goal_error"] = error;
        const bool hit = r.rollout.completed && error <= panel.tolerance;
        row["reached"] = hit;
        reached += hit ? 1 : 0;
        if (polar) {  // the distances from the seed origin, requested and achieved in physics
          row["requested_distance_m"] = (goals[i].head<2>() - origin).norm();
          row["achieved_distance_m"] = (r.achieved_goal.head<2>() - origin).norm();
        }
      }
      if (panel.keep_seeds) out.seeds.push_back(std::move(seed));
    } catch (const Error& e) {
      row["error"] = e.what();  // a goal that cannot be authored or evaluated: the panel goes on
    }
    rows.push_back(row);
    if (progress) progress->Tick();
  }
  const int n = static_cast<int>(goals.size());
  nlohmann::json summary = {{"goals", n},
                            {"made", made},
                            {"completed", completed},
                            {"elite", elite},
                            {"reached", reached},
                            {"tolerance", panel.tolerance},
                            {"mean_fitness", made > 0 ? fitness_sum / made : 0.0},
                            {"duration_min_s", made > 0 ? duration_min : 0.0},
                            {"duration_max_s", made > 0 ? duration_max : 0.0},
                            {"duration_mean_s", made > 0 ? duration_sum / made : 0.0}};
  out.report = {{"task", task.name()},
                {"tau_f", fitness.options().TauF(task.name())},
                {"rows", rows},
                {"summary", summary}};
  return out;
}

}  // namespace dart::seeds
