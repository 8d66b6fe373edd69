// The protocol's goal sets: the seeds' span (default) or the task's whole seed range.
#include "dart/generator_eval/goals.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "dart/core/error.h"

namespace dart::generator_eval {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDeg = 180.0 / std::numbers::pi;

// a in [0, 2 pi).
double Wrap(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

// (-pi, pi].
double Signed(double a) {
  a = Wrap(a);
  return a > std::numbers::pi ? a - kTwoPi : a;
}

double Heading(const tasks::SeedRange& s, const Eigen::VectorXd& goal) {
  const Eigen::Vector2d d = goal.head<2>() - *s.origin;
  return std::atan2(d.y(), d.x());
}

}  // namespace

const std::vector<GoalSetEntry>& GoalSets() {
  static const std::vector<GoalSetEntry> sets = {
      {GoalSet::kSeedSpan, "seed_span",
       "the region the seeds span: the task's seed distance band within the seeds' heading span "
       "(or the box of the seeds' goals)"},
      {GoalSet::kSeedRange, "seed_range",
       "the task's whole seed range (pick_place: the 1-2 m ring, behind the robot included)"},
  };
  return sets;
}

std::vector<std::string> GoalSetNames() {
  std::vector<std::string> names;
  for (const GoalSetEntry& e : GoalSets()) names.push_back(e.name);
  return names;
}

const std::string& GoalSetName(GoalSet set) {
  for (const GoalSetEntry& e : GoalSets()) {
    if (e.set == set) return e.name;
  }
  Fail("goal set {}: not registered", static_cast<int>(set));
}

GoalSet GoalSetFromName(const std::string& name) {
  for (const GoalSetEntry& e : GoalSets()) {
    if (e.name == name) return e.set;
  }
  const std::string near = NearestName(name, GoalSetNames());
  Fail("goal set '{}': unknown{} (goal sets: {})", name,
       near.empty() ? "" : fmt::format(", did you mean '{}'?", near),
       fmt::join(GoalSetNames(), ", "));
}

bool GoalRegion::Contains(const Eigen::VectorXd& goal) const {
  if (box_min) {
    if (goal.size() != box_min->size()) return false;
    for (int i = 0; i < goal.size(); ++i) {
      if (!(goal[i] >= (*box_min)[i] && goal[i] <= (*box_max)[i])) return false;
    }
    return true;
  }
  if (!seed.Contains(goal)) return false;
  if (!heading_from) return true;
  const double width = Wrap(*heading_to - *heading_from);
  return Wrap(Heading(seed, goal) - *heading_from) <= width + 1e-12;
}

std::string GoalRegion::Describe() const {
  if (set == GoalSet::kSeedRange) return "the task's seed range";
  if (heading_from) {
    return fmt::format(
        "the seeds' span: {}-{} m from ({}, {}), headings {:.1f} .. {:.1f} deg ({} seed goal{})",
        seed.distance_min, seed.distance_max, (*seed.origin)[0], (*seed.origin)[1],
        Signed(*heading_from) * kDeg,
        Signed(*heading_from) * kDeg + Wrap(*heading_to - *heading_from) * kDeg, seed_goals,
        seed_goals == 1 ? "" : "s");
  }
  std::string axes;
  for (int i = 0; i < box_min->size(); ++i) {
    axes += fmt::format("{}[{:.3f}, {:.3f}]", i == 0 ? "" : " x ", (*box_min)[i], (*box_max)[i]);
  }
  return fmt::format("the seeds' span: the box {} ({} seed goal{})", axes, seed_goals,
                     seed_goals == 1 ? "" : "s");
}

nlohmann::json GoalRegion::ToJson() const {
  nlohmann::json j;
  j["goal_set"] = GoalSetName(set);
  j["description"] = Describe();
  if (heading_from) {
    j["heading_from_deg"] = Signed(*heading_from) * kDeg;
    j["heading_to_deg"] = Signed(*heading_from) * kDeg + Wrap(*heading_to - *heading_from) * kDeg;
    j["distance_min"] = seed.distance_min;
    j["distance_max"] = seed.distance_max;
  }
  if (box_min) {
    j["box_min"] = std::vector<double>(box_min->data(), box_min->data() + box_min->size());
    j["box_max"] = std::vector<double>(box_max->data(), box_max->data() + box_max->size());
  }
  if (set == GoalSet::kSeedSpan) j["seed_goals"] = seed_goals;
  return j;
}

std::vector<Eigen::VectorXd> SeedGoals(const tasks::Task& task,
                                       const std::vector<motion::Clip>& clips) {
  std::vector<Eigen::VectorXd> goals;
  goals.reserve(clips.size());
  for (const motion::Clip& c : clips) goals.push_back(task.AchievedGoal(c));
  return goals;
}

GoalRegion MakeGoalRegion(const tasks::Task& task, GoalSet set,
                          const std::vector<Eigen::VectorXd>& seed_goals) {
  GoalRegion r;
  r.set = set;
  r.seed = task.spec().seed;
  if (set == GoalSet::kSeedRange) return r;
  if (seed_goals.empty()) {
    Fail(
        "goal set seed_span: no seed goals (the seed clips define the region; give the seed "
        "clips, or use the goal set seed_range)");
  }
  r.seed_goals = static_cast<int>(seed_goals.size());
  for (const Eigen::VectorXd& g : seed_goals) {
    if (g.size() != task.dims()) {
      Fail("goal set seed_span: a seed goal has {} values, task {} takes {}", g.size(), task.name(),
           task.dims());
    }
  }
  if (r.seed.origin) {
    // The smallest arc holding every heading: the complement of the largest gap between
    // neighbouring headings around the circle.
    std::vector<double> a;
    for (const Eigen::VectorXd& g : seed_goals) a.push_back(Wrap(Heading(r.seed, g)));
    std::sort(a.begin(), a.end());
    size_t after_gap = 0;  // the heading that follows the largest gap
    double gap = a.front() + kTwoPi - a.back();
    for (size_t i = 1; i < a.size(); ++i) {
      if (a[i] - a[i - 1] > gap) {
        gap = a[i] - a[i - 1];
        after_gap = i;
      }
    }
    r.heading_from = a[after_gap];
    r.heading_to = a[(after_gap + a.size() - 1) % a.size()];
    return r;
  }
  Eigen::VectorXd lo = seed_goals.front(), hi = seed_goals.front();
  for (const Eigen::VectorXd& g : seed_goals) {
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  for (int i = 0; i < task.dims(); ++i) {
    const tasks::GoalAxis& axis = task.spec().axes[static_cast<size_t>(i)];
    lo[i] = std::clamp(lo[i], axis.min, axis.max);
    hi[i] = std::clamp(hi[i], axis.min, axis.max);
  }
  r.box_min = lo;
  r.box_max = hi;
  return r;
}

std::vector<Eigen::VectorXd> ProtocolGoals(const tasks::Task& task, const GoalRegion& region,
                                           int count, uint64_t seed) {
  if (count < 1) Fail("generator protocol: need at least one goal, got {}", count);
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> goals;
  goals.reserve(static_cast<size_t>(count));
  const auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int i = 0; i < count; ++i) {
    if (region.set == GoalSet::kSeedRange) {
      goals.push_back(task.SampleSeedGoal(rng));
      continue;
    }
    Eigen::VectorXd g(task.dims());
    bool found = false;
    for (int attempt = 0; attempt < 10000 && !found; ++attempt) {
      if (region.box_min) {
        for (int k = 0; k < g.size(); ++k)
          g[k] = uniform((*region.box_min)[k], (*region.box_max)[k]);
      } else {
        const tasks::SeedRange& s = region.seed;
        for (int k = 2; k < g.size(); ++k) g[k] = uniform(s.min[k], s.max[k]);
        const double angle =
            *region.heading_from + uniform(0.0, Wrap(*region.heading_to - *region.heading_from));
        const double radius =
            std::sqrt(uniform(s.distance_min * s.distance_min, s.distance_max * s.distance_max));
        g[0] = (*s.origin)[0] + radius * std::cos(angle);
        g[1] = (*s.origin)[1] + radius * std::sin(angle);
      }
      found = region.Contains(g);
    }
    if (!found) {
      Fail("generator protocol: no goal found in 10000 draws from {} of task {}", region.Describe(),
           task.name());
    }
    goals.push_back(g);
  }
  return goals;
}

}  // namespace dart::generator_eval
