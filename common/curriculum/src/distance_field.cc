#include "dart/curriculum/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dart/core/error.h"

namespace dart::curriculum {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int64_t kMaxBins = 50'000'000;
constexpr double kBinsPerTile = 256;

}  // namespace

const char* ToString(Zone zone) {
  switch (zone) {
    case Zone::kRefine:
      return "refine";
    case Zone::kExplore:
      return "explore";
    case Zone::kFrontier:
      return "frontier";
  }
  return "?";
}

Zone ZoneFromString(const std::string& name) {
  for (Zone z : kAllZones) {
    if (name == ToString(z)) return z;
  }
  Fail("unknown curriculum zone '{}'; the zones are refine, explore, frontier", name);
}

double CoverageCounts::Coverage() const {
  return target_bins > 0 ? static_cast<double>(covered_bins) / static_cast<double>(target_bins)
                         : 0.0;
}

DistanceField::DistanceField(tasks::BinGrid grid, tasks::TargetRegion target, double delta_ref,
                             double delta_exp)
    : grid_(std::move(grid)),
      target_(std::move(target)),
      delta_ref_(delta_ref),
      delta_exp_(delta_exp),
      ref2_(delta_ref * delta_ref),
      exp2_(delta_exp * delta_exp),
      dims_(grid_.dims()) {
  if (!(delta_ref > 0) || !(delta_exp > delta_ref) || !std::isfinite(delta_exp)) {
    Fail("curriculum: the thresholds must satisfy 0 < delta_ref < delta_exp, got {} and {}",
         delta_ref, delta_exp);
  }
  if (target_.min.size() != dims_ || target_.max.size() != dims_) {
    Fail("curriculum: the target region has {} axes, the goal space {}", target_.min.size(), dims_);
  }
  const int64_t bins = grid_.NumBins();
  if (bins > kMaxBins) {
    Fail("curriculum: the goal grid has {} bins, more than the {} a distance field holds", bins,
         kMaxBins);
  }
  strides_.assign(static_cast<size_t>(dims_), 1);
  for (int a = dims_ - 2; a >= 0; --a) {
    strides_[static_cast<size_t>(a)] =
        strides_[static_cast<size_t>(a) + 1] * grid_.BinsOnAxis(a + 1);
  }
  centre_.resize(static_cast<size_t>(dims_));
  points_.resize(static_cast<size_t>(dims_));
  for (int a = 0; a < dims_; ++a) {
    const tasks::GoalAxis& axis = grid_.axes()[static_cast<size_t>(a)];
    auto& c = centre_[static_cast<size_t>(a)];
    c.resize(static_cast<size_t>(grid_.BinsOnAxis(a)));
    for (int i = 0; i < grid_.BinsOnAxis(a); ++i) {
      // As BinGrid::Centre: the middle of the bin as cut at max, then normalised.
      const double lo = axis.min + i * axis.resolution;
      const double hi = std::min(axis.max, lo + axis.resolution);
      c[static_cast<size_t>(i)] = (0.5 * (lo + hi) - axis.min) / (axis.max - axis.min);
    }
  }

  const auto n = static_cast<size_t>(bins);
  d2_.assign(n, kInf);
  zone_.assign(n, static_cast<uint8_t>(Zone::kFrontier));
  slot_.resize(n);
  in_target_.assign(n, 0);
  elites_in_.assign(n, 0);
  auto& frontier = zone_lists_[static_cast<size_t>(Zone::kFrontier)];
  frontier.resize(n);
  counts_.bins = bins;
  for (int64_t b = 0; b < bins; ++b) {
    frontier[static_cast<size_t>(b)] = b;
    slot_[static_cast<size_t>(b)] = b;
    if (target_.Contains(grid_.Centre(b))) {
      in_target_[static_cast<size_t>(b)] = 1;
      ++counts_.target_bins;
    }
  }
  counts_.zone_bins[static_cast<size_t>(Zone::kFrontier)] = bins;
  BuildTiles();
}

void DistanceField::BuildTiles() {
  const int edge = std::max(
      1, static_cast<int>(std::lround(std::pow(kBinsPerTile, 1.0 / static_cast<double>(dims_)))));
  std::vector<int> tiles_on(static_cast<size_t>(dims_));
  num_tiles_ = 1;
  for (int a = 0; a < dims_; ++a) {
    tiles_on[static_cast<size_t>(a)] = (grid_.BinsOnAxis(a) + edge - 1) / edge;
    num_tiles_ *= tiles_on[static_cast<size_t>(a)];
  }
  const auto n = static_cast<size_t>(num_tiles_) * static_cast<size_t>(dims_);
  tile_first_.resize(n);
  tile_last_.resize(n);
  tile_lo_.resize(n);
  tile_hi_.resize(n);
  tile_max_.assign(static_cast<size_t>(num_tiles_), kInf);
  for (int64_t t = 0; t < num_tiles_; ++t) {
    int64_t rest = t;
    for (int a = dims_ - 1; a >= 0; --a) {
      const int on = tiles_on[static_cast<size_t>(a)];
      const int ta = static_cast<int>(rest % on);
      rest /= on;
      const size_t k = static_cast<size_t>(t) * static_cast<size_t>(dims_) + static_cast<size_t>(a);
      tile_first_[k] = ta * edge;
      tile_last_[k] = std::min(grid_.BinsOnAxis(a), (ta + 1) * edge) - 1;
      tile_lo_[k] = centre_[static_cast<size_t>(a)][static_cast<size_t>(tile_first_[k])];
      tile_hi_[k] = centre_[static_cast<size_t>(a)][static_cast<size_t>(tile_last_[k])];
    }
  }
}

Zone DistanceField::ZoneOfSquared(double d2) const {
  if (d2 < ref2_) return Zone::kRefine;
  if (d2 < exp2_) return Zone::kExplore;
  return Zone::kFrontier;
}

void DistanceField::Move(int64_t bin, Zone from, Zone to) {
  auto& src = zone_lists_[static_cast<size_t>(from)];
  auto& dst = zone_lists_[static_cast<size_t>(to)];
  const int64_t slot = slot_[static_cast<size_t>(bin)];
  const int64_t last = src.back();
  src[static_cast<size_t>(slot)] = last;
  slot_[static_cast<size_t>(last)] = slot;
  src.pop_back();
  slot_[static_cast<size_t>(bin)] = static_cast<int64_t>(dst.size());
  dst.push_back(bin);
  --counts_.zone_bins[static_cast<size_t>(from)];
  ++counts_.zone_bins[static_cast<size_t>(to)];
  zone_[static_cast<size_t>(bin)] = static_cast<uint8_t>(to);
}

void DistanceField::SetSquared(int64_t bin, double d2, std::vector<int64_t>* newly_refined,
                               InsertResult& result) {
  const auto b = static_cast<size_t>(bin);
  d2_[b] = d2;
  ++result.changed_bins;
  const Zone from = static_cast<Zone>(zone_[b]);
  const Zone to = ZoneOfSquared(d2);
  if (to == from) return;
  Move(bin, from, to);
  // Distances only shrink, so a bin only ever moves towards refine and is covered once.
  if (to != Zone::kRefine) return;
  if (newly_refined) newly_refined->push_back(bin);
  if (in_target_[b]) {
    ++counts_.covered_bins;
    ++result.newly_covered;
  }
}

InsertResult DistanceField::Insert(const Eigen::VectorXd& goal,
                                   std::vector<int64_t>* newly_refined) {
  InsertResult result;
  if (goal.size() != dims_) {
    Fail("curriculum: an achieved goal has {} values, the goal space has {} axes", goal.size(),
         dims_);
  }
  if (!grid_.Contains(goal)) {
    for (int a = 0; a < dims_; ++a) {
      if (!std::isfinite(goal[a])) Fail("curriculum: an achieved goal is not finite");
    }
    if (grid_.policy() == tasks::OutOfRange::kReject) {
      ++counts_.out_of_grid;
      return result;
    }
  }
  const Eigen::VectorXd inside = grid_.Clamp(goal);
  const Eigen::VectorXd p = grid_.Normalise(inside);
  result.bin = grid_.BinIndex(inside);
  const auto bin = static_cast<size_t>(result.bin);
  if (elites_in_[bin]++ == 0) {
    ++counts_.occupied_bins;
    if (in_target_[bin]) ++counts_.occupied_target_bins;
  }
  ++counts_.elites;
  for (int a = 0; a < dims_; ++a) points_[static_cast<size_t>(a)].push_back(p[a]);

  const int last_axis = dims_ - 1;
  const std::vector<double>& last_centres = centre_[static_cast<size_t>(last_axis)];
  std::vector<int> cell(static_cast<size_t>(dims_));
  for (int64_t t = 0; t < num_tiles_; ++t) {
    const auto ts = static_cast<size_t>(t);
    const size_t k0 = ts * static_cast<size_t>(dims_);
    double lower = 0;  // squared distance from p to the tile's box of centres
    for (int a = 0; a < dims_; ++a) {
      const size_t k = k0 + static_cast<size_t>(a);
      const double gap = p[a] < tile_lo_[k]   ? tile_lo_[k] - p[a]
                         : p[a] > tile_hi_[k] ? p[a] - tile_hi_[k]
                                              : 0.0;
      lower += gap * gap;
    }
    if (lower >= tile_max_[ts]) continue;  // no bin of the tile can get closer

    // Scan the tile: an odometer over the leading axes, the last axis contiguous.
    for (int a = 0; a < dims_; ++a)
      cell[static_cast<size_t>(a)] = tile_first_[k0 + static_cast<size_t>(a)];
    const int first_last = tile_first_[k0 + static_cast<size_t>(last_axis)];
    const int end_last = tile_last_[k0 + static_cast<size_t>(last_axis)] + 1;
    double tile_max = 0;
    while (true) {
      double outer = 0;
      int64_t base = 0;
      for (int a = 0; a < last_axis; ++a) {
        const int c = cell[static_cast<size_t>(a)];
        const double diff = centre_[static_cast<size_t>(a)][static_cast<size_t>(c)] - p[a];
        outer += diff * diff;
        base += c * strides_[static_cast<size_t>(a)];
      }
      const double pl = p[last_axis];
      for (int c = first_last; c < end_last; ++c) {
        const double diff = last_centres[static_cast<size_t>(c)] - pl;
        const double d2 = outer + diff * diff;
        const int64_t b = base + c;
        if (d2 < d2_[static_cast<size_t>(b)]) SetSquared(b, d2, newly_refined, result);
        tile_max = std::max(tile_max, d2_[static_cast<size_t>(b)]);
      }
      result.scanned_bins += end_last - first_last;
      int a = last_axis - 1;
      for (; a >= 0; --a) {
        const size_t k = k0 + static_cast<size_t>(a);
        if (++cell[static_cast<size_t>(a)] <= tile_last_[k]) break;
        cell[static_cast<size_t>(a)] = tile_first_[k];
      }
      if (a < 0) break;
    }
    tile_max_[ts] = tile_max;
  }
  return result;
}

double DistanceField::Distance(int64_t bin) const {
  if (bin < 0 || bin >= counts_.bins) {
    Fail("curriculum: bin {} is outside [0, {})", bin, counts_.bins);
  }
  return std::sqrt(d2_[static_cast<size_t>(bin)]);
}

Zone DistanceField::ZoneOf(int64_t bin) const {
  if (bin < 0 || bin >= counts_.bins) {
    Fail("curriculum: bin {} is outside [0, {})", bin, counts_.bins);
  }
  return static_cast<Zone>(zone_[static_cast<size_t>(bin)]);
}

bool DistanceField::InTarget(int64_t bin) const {
  if (bin < 0 || bin >= counts_.bins) {
    Fail("curriculum: bin {} is outside [0, {})", bin, counts_.bins);
  }
  return in_target_[static_cast<size_t>(bin)] != 0;
}

int32_t DistanceField::ElitesIn(int64_t bin) const {
  if (bin < 0 || bin >= counts_.bins) {
    Fail("curriculum: bin {} is outside [0, {})", bin, counts_.bins);
  }
  return elites_in_[static_cast<size_t>(bin)];
}

void DistanceField::Recompute() {
  const size_t elites = points_.empty() ? 0 : points_[0].size();
  std::vector<int> cell(static_cast<size_t>(dims_));
  for (auto& list : zone_lists_) list.clear();
  counts_.zone_bins = {};
  counts_.covered_bins = 0;
  for (int64_t b = 0; b < counts_.bins; ++b) {
    int64_t rest = b;
    for (int a = dims_ - 1; a >= 0; --a) {
      cell[static_cast<size_t>(a)] = static_cast<int>(rest % grid_.BinsOnAxis(a));
      rest /= grid_.BinsOnAxis(a);
    }
    double best = kInf;
    for (size_t e = 0; e < elites; ++e) {
      double d2 = 0;
      for (int a = 0; a < dims_; ++a) {
        const double diff =
            centre_[static_cast<size_t>(a)][static_cast<size_t>(cell[static_cast<size_t>(a)])] -
            points_[static_cast<size_t>(a)][e];
        d2 += diff * diff;
      }
      best = std::min(best, d2);
    }
    const auto bs = static_cast<size_t>(b);
    d2_[bs] = best;
    const Zone z = ZoneOfSquared(best);
    zone_[bs] = static_cast<uint8_t>(z);
    auto& list = zone_lists_[static_cast<size_t>(z)];
    slot_[bs] = static_cast<int64_t>(list.size());
    list.push_back(b);
    ++counts_.zone_bins[static_cast<size_t>(z)];
    if (z == Zone::kRefine && in_target_[bs]) ++counts_.covered_bins;
  }
  for (int64_t t = 0; t < num_tiles_; ++t) {
    const size_t k0 = static_cast<size_t>(t) * static_cast<size_t>(dims_);
    double tile_max = 0;
    // The tile's bins: the same odometer as Insert.
    for (int a = 0; a < dims_; ++a)
      cell[static_cast<size_t>(a)] = tile_first_[k0 + static_cast<size_t>(a)];
    while (true) {
      int64_t b = 0;
      for (int a = 0; a < dims_; ++a)
        b += cell[static_cast<size_t>(a)] * strides_[static_cast<size_t>(a)];
      tile_max = std::max(tile_max, d2_[static_cast<size_t>(b)]);
      int a = dims_ - 1;
      for (; a >= 0; --a) {
        const size_t k = k0 + static_cast<size_t>(a);
        if (++cell[static_cast<size_t>(a)] <= tile_last_[k]) break;
        cell[static_cast<size_t>(a)] = tile_first_[k];
      }
      if (a < 0) break;
    }
    tile_max_[static_cast<size_t>(t)] = tile_max;
  }
}

}  // namespace dart::curriculum
