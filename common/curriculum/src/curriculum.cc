#include "dart/curriculum/curriculum.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"

namespace dart::curriculum {

Curriculum::Curriculum(const tasks::Task& task, CurriculumOptions options)
    : Curriculum(task.bins(), task.spec().target, options) {}

Curriculum::Curriculum(tasks::BinGrid grid, tasks::TargetRegion target, CurriculumOptions options)
    : options_(options),
      field_(std::move(grid), std::move(target), options.delta_ref, options.delta_exp) {}

double Curriculum::Weight(Zone zone) const {
  switch (zone) {
    case Zone::kRefine:
      return options_.w_ref;
    case Zone::kExplore:
      return options_.w_exp;
    case Zone::kFrontier:
      return options_.w_frontier;
  }
  return 0.0;
}

double Curriculum::TotalWeight() const {
  double total = 0;
  for (Zone z : kAllZones) {
    total += Weight(z) * static_cast<double>(counts().zone_bins[static_cast<size_t>(z)]);
  }
  return total;
}

double Curriculum::Probability(int64_t bin) const {
  const double total = TotalWeight();
  return total > 0 ? Weight(field_.ZoneOf(bin)) / total : 0.0;
}

std::array<double, kZones> Curriculum::ZoneProbabilities() const {
  std::array<double, kZones> p{};
  const double total = TotalWeight();
  if (total <= 0) return p;
  for (Zone z : kAllZones) {
    const auto i = static_cast<size_t>(z);
    p[i] = Weight(z) * static_cast<double>(counts().zone_bins[i]) / total;
  }
  return p;
}

std::vector<SampledGoal> Curriculum::Sample(int n, std::mt19937_64& rng) const {
  if (n < 0) Fail("curriculum: cannot sample {} goals", n);
  std::array<double, kZones> mass{};
  double total = 0;
  for (Zone z : kAllZones) {
    const auto i = static_cast<size_t>(z);
    mass[i] = Weight(z) * static_cast<double>(counts().zone_bins[i]);
    total += mass[i];
  }
  if (n > 0 && !(total > 0)) {
    Fail(
        "curriculum: every bin has weight 0 ({} refine, {} explore, {} frontier bins; weights "
        "{}, {}, {}): nothing to sample",
        counts().zone_bins[0], counts().zone_bins[1], counts().zone_bins[2], options_.w_ref,
        options_.w_exp, options_.w_frontier);
  }
  const tasks::BinGrid& grid = field_.grid();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SampledGoal> out;
  out.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    // A zone by its mass, then a bin uniformly inside it: P(b) = w_zone(b) / total.
    const double u = unit(rng) * total;
    size_t zi = 0;
    double acc = 0;
    for (; zi < kZones; ++zi) {
      acc += mass[zi];
      if (u < acc) break;
    }
    while (zi >= kZones || mass[zi] <= 0) --zi;  // u rounded to the total: the last zone with mass
    const std::vector<int64_t>& bins = field_.BinsIn(static_cast<Zone>(zi));
    std::uniform_int_distribution<size_t> pick(0, bins.size() - 1);
    const int64_t bin = bins[pick(rng)];
    const std::vector<int> cell = grid.Unflatten(bin);
    Eigen::VectorXd goal(grid.dims());
    for (int a = 0; a < grid.dims(); ++a) {
      const tasks::GoalAxis& axis = grid.axes()[static_cast<size_t>(a)];
      const double lo = axis.min + cell[static_cast<size_t>(a)] * axis.resolution;
      const double hi = std::min(axis.max, lo + axis.resolution);
      goal[a] = lo + unit(rng) * (hi - lo);
      // A draw that rounds onto the next bin's edge is moved to the bin's centre on that axis.
      if (static_cast<int>(std::floor((goal[a] - axis.min) / axis.resolution)) !=
              cell[static_cast<size_t>(a)] &&
          cell[static_cast<size_t>(a)] != grid.BinsOnAxis(a) - 1) {
        goal[a] = 0.5 * (lo + hi);
      }
    }
    out.push_back({goal, bin, static_cast<Zone>(zi)});
  }
  return out;
}

}  // namespace dart::curriculum
