// The curriculum's distance field over a task's bin grid (paper, "Frontier Target Sampling"):
// for every bin b, d(b) = min_e || c~_b - m~_e ||, the distance in normalised goal coordinates
// (tasks::BinGrid::Normalise: each axis scaled by its range) from the bin's centre to the
// nearest elite's achieved goal; d(b) puts the bin in a zone:
//
//   refine    d(b) <  delta_ref                (and, inside the target region, covered)
//   explore   delta_ref <= d(b) < delta_exp
//   frontier  d(b) >= delta_exp                (every bin before the first elite: d = inf)
//
// Adding an elite touches only the bins it can change: the grid is cut into tiles of about 256
// bins that each keep the largest d(b) they hold; a tile whose nearest point to the new elite is
// no closer than that is skipped, the others are scanned. Every bin keeps its exact distance.
// Zone membership is kept as one list of bins per zone (constant-time moves), so that counts are
// always current and a bin can be drawn uniformly from a zone in constant time.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dart/tasks/bin_grid.h"
#include "dart/tasks/task.h"

namespace dart::curriculum {

enum class Zone : uint8_t { kRefine = 0, kExplore = 1, kFrontier = 2 };
inline constexpr int kZones = 3;
inline constexpr std::array<Zone, kZones> kAllZones = {Zone::kRefine, Zone::kExplore,
                                                       Zone::kFrontier};
const char* ToString(Zone zone);  // "refine", "explore", "frontier"
// Throws dart::Error naming the valid zones.
Zone ZoneFromString(const std::string& name);

// What the field holds, kept current by every insertion.
struct CoverageCounts {
  int64_t bins = 0;                         // every bin of the grid
  int64_t target_bins = 0;                  // bins whose centre lies in the target region
  int64_t covered_bins = 0;                 // target bins with d(b) < delta_ref
  int64_t occupied_bins = 0;                // bins holding at least one elite's achieved goal
  int64_t occupied_target_bins = 0;         // of those, bins in the target region
  int64_t elites = 0;                       // achieved goals in the field
  int64_t out_of_grid = 0;                  // goals offered that left the grid (rejected: no bin)
  std::array<int64_t, kZones> zone_bins{};  // bins per zone, over the whole grid

  // covered_bins / target_bins (0 for an empty target).
  double Coverage() const;
};

struct InsertResult {
  int64_t bin = -1;           // the bin of the achieved goal; -1 when it left the grid
  int64_t changed_bins = 0;   // bins whose d(b) decreased
  int64_t scanned_bins = 0;   // bins whose distance was computed (the work done)
  int64_t newly_covered = 0;  // target bins that entered refine with this elite
};

class DistanceField {
 public:
  // Throws dart::Error unless 0 < delta_ref < delta_exp, the target has the grid's dimensions,
  // and the grid has at most 5e7 bins.
  DistanceField(tasks::BinGrid grid, tasks::TargetRegion target, double delta_ref,
                double delta_exp);

  // Adds an elite's achieved goal. A goal outside the grid is clamped into it when the grid's
  // policy is kClamp; with kReject it enters no bin and changes nothing but counts().out_of_grid.
  // `newly_refined`, when given, receives every bin that entered refine with this elite (those
  // in the target region are the newly covered ones; the report colours them all).
  InsertResult Insert(const Eigen::VectorXd& goal, std::vector<int64_t>* newly_refined = nullptr);

  const tasks::BinGrid& grid() const { return grid_; }
  const tasks::TargetRegion& target() const { return target_; }
  double delta_ref() const { return delta_ref_; }
  double delta_exp() const { return delta_exp_; }

  // d(b); +inf before the first elite. Throws for a bin outside the grid.
  double Distance(int64_t bin) const;
  Zone ZoneOf(int64_t bin) const;
  bool InTarget(int64_t bin) const;
  // Elites whose achieved goal lies in the bin.
  int32_t ElitesIn(int64_t bin) const;
  // The bins of a zone, in no particular order.
  const std::vector<int64_t>& BinsIn(Zone zone) const {
    return zone_lists_[static_cast<size_t>(zone)];
  }
  const CoverageCounts& counts() const { return counts_; }

  // Recomputes every d(b) from every elite by brute force (|bins| x |elites| distances) and
  // rebuilds the zones: the reference the incremental update is tested and benchmarked against.
  void Recompute();

 private:
  void BuildTiles();
  Zone ZoneOfSquared(double d2) const;
  void SetSquared(int64_t bin, double d2, std::vector<int64_t>* newly_refined,
                  InsertResult& result);
  void Move(int64_t bin, Zone from, Zone to);

  tasks::BinGrid grid_;
  tasks::TargetRegion target_;
  double delta_ref_, delta_exp_;
  double ref2_, exp2_;  // squared thresholds
  int dims_;
  std::vector<int64_t> strides_;             // row-major, last axis fastest
  std::vector<std::vector<double>> centre_;  // [axis][index]: normalised bin centre

  std::vector<double> d2_;     // squared distance per bin
  std::vector<uint8_t> zone_;  // Zone per bin
  std::vector<int64_t> slot_;  // position of the bin in its zone's list
  std::vector<uint8_t> in_target_;
  std::vector<int32_t> elites_in_;
  std::array<std::vector<int64_t>, kZones> zone_lists_;

  // Tiles: per-axis cell ranges [first, last] and normalised centre bounds, and the largest d^2.
  int64_t num_tiles_ = 0;
  std::vector<int> tile_first_, tile_last_;  // [tile * dims + axis]
  std::vector<double> tile_lo_, tile_hi_;    // [tile * dims + axis]
  std::vector<double> tile_max_;             // [tile]

  std::vector<std::vector<double>> points_;  // [axis][elite]: normalised achieved goals
  CoverageCounts counts_;
};

}  // namespace dart::curriculum
