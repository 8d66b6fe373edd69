// The distance field: exact against brute force, zones and coverage on known layouts, goals that
// leave the grid, and how little work one more elite costs.
#include "dart/curriculum/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dart/curriculum/curriculum.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"

namespace dart::curriculum {
namespace {

using test_support::ExpectError;

tasks::BinGrid Grid(double xmin, double xmax, double ymin, double ymax, double res,
                    tasks::OutOfRange policy = tasks::OutOfRange::kReject) {
  return tasks::BinGrid("test", {{"x", "m", "", xmin, xmax, res}, {"y", "m", "", ymin, ymax, res}},
                        policy);
}

tasks::TargetRegion Whole(const tasks::BinGrid& g) {
  tasks::TargetRegion t;
  t.min.resize(g.dims());
  t.max.resize(g.dims());
  for (int a = 0; a < g.dims(); ++a) {
    t.min[a] = g.axes()[a].min;
    t.max[a] = g.axes()[a].max;
  }
  return t;
}

Eigen::VectorXd RandomGoal(const tasks::BinGrid& g, std::mt19937_64& rng) {
  Eigen::VectorXd v(g.dims());
  for (int a = 0; a < g.dims(); ++a) {
    v[a] = std::uniform_real_distribution<double>(g.axes()[a].min, g.axes()[a].max)(rng);
  }
  return v;
}

// Brute force from the definition, for one bin.
double BruteDistance(const tasks::BinGrid& g, int64_t bin, const std::vector<Eigen::VectorXd>& e) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd c = g.Normalise(g.Centre(bin));
  for (const auto& m : e) best = std::min(best, (c - g.Normalise(m)).norm());
  return best;
}

TEST(DistanceField, StartsAllFrontierAndMatchesBruteForceAfterEveryInsert) {
  const tasks::BinGrid g = Grid(-1.0, 1.5, -0.7, 0.9, 0.05);  // 50 x 32, last row short
  DistanceField field(g, Whole(g), 0.05, 0.2);
  EXPECT_EQ(field.counts().zone_bins[2], g.NumBins());
  EXPECT_TRUE(std::isinf(field.Distance(0)));
  std::mt19937_64 rng(3);
  std::vector<Eigen::VectorXd> elites;
  for (int i = 0; i < 60; ++i) {
    elites.push_back(RandomGoal(g, rng));
    field.Insert(elites.back());
    if (i % 10 != 9) continue;
    for (int64_t b = 0; b < g.NumBins(); ++b) {
      ASSERT_NEAR(field.Distance(b), BruteDistance(g, b, elites), 1e-12) << "bin " << b;
      const double d = field.Distance(b);
      const Zone want = d < 0.05 ? Zone::kRefine : d < 0.2 ? Zone::kExplore : Zone::kFrontier;
      ASSERT_EQ(field.ZoneOf(b), want) << "bin " << b;
    }
  }
  // Zone lists agree with the per-bin zones and the counts.
  int64_t total = 0;
  for (Zone z : kAllZones) {
    const auto& bins = field.BinsIn(z);
    EXPECT_EQ(static_cast<int64_t>(bins.size()), field.counts().zone_bins[static_cast<size_t>(z)]);
    for (int64_t b : bins) EXPECT_EQ(field.ZoneOf(b), z);
    total += static_cast<int64_t>(bins.size());
  }
  EXPECT_EQ(total, g.NumBins());
}

TEST(DistanceField, IncrementalEqualsFullRecomputationBitForBit) {
  const auto task = tasks::LoadTask("pick_place");
  DistanceField inc(task->bins(), task->spec().target, 0.01, 0.05);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 300; ++i) inc.Insert(RandomGoal(task->bins(), rng));
  DistanceField full = inc;
  full.Recompute();
  for (int64_t b = 0; b < task->bins().NumBins(); ++b) {
    ASSERT_EQ(inc.Distance(b), full.Distance(b)) << "bin " << b;
    ASSERT_EQ(inc.ZoneOf(b), full.ZoneOf(b));
  }
  EXPECT_EQ(inc.counts().covered_bins, full.counts().covered_bins);
  EXPECT_EQ(inc.counts().zone_bins, full.counts().zone_bins);
}

TEST(DistanceField, OneMoreEliteScansOnlyTheBinsItCanChange) {
  // The paper's scale: the pick-and-place grid (120,000 bins), here with 2,000 elites.
  const auto task = tasks::LoadTask("pick_place");
  ASSERT_EQ(task->bins().NumBins(), 120000);
  DistanceField field(task->bins(), task->spec().target, 0.01, 0.05);
  std::mt19937_64 rng(5);
  const InsertResult first = field.Insert(RandomGoal(task->bins(), rng));
  EXPECT_EQ(first.changed_bins, 120000);  // every distance was infinite
  for (int i = 0; i < 2000; ++i) field.Insert(RandomGoal(task->bins(), rng));
  int64_t scanned = 0, changed = 0;
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd goal = RandomGoal(task->bins(), rng);
    DistanceField before = field;
    const InsertResult r = field.Insert(goal);
    int64_t really_changed = 0;
    for (int64_t b = 0; b < 120000; ++b) really_changed += field.Distance(b) < before.Distance(b);
    EXPECT_EQ(r.changed_bins, really_changed);
    scanned += r.scanned_bins;
    changed += r.changed_bins;
  }
  // With 2,000 elites the nearest one is ~0.01 away in normalised units: an insert changes a few
  // dozen bins and scans a few tiles of 256. Measured: 948 bins scanned, 56 changed per insert.
  std::printf("bins scanned per insert: %lld, changed: %lld\n",
              static_cast<long long>(scanned / 50), static_cast<long long>(changed / 50));
  EXPECT_LT(scanned / 50, 3000);
  EXPECT_GT(changed, 0);
}

TEST(DistanceField, CoverageOfAKnownLayout) {
  // 1 m x 1 m at 0.1 m: 100 bins; target x in [0, 0.5]: 50 bins.
  const tasks::BinGrid g = Grid(0, 1, 0, 1, 0.1);
  tasks::TargetRegion target = Whole(g);
  target.max[0] = 0.5;
  DistanceField field(g, target, 0.15, 0.3);
  EXPECT_EQ(field.counts().target_bins, 50);
  std::vector<int64_t> newly;
  // An elite at the centre of bin (2, 2): its own bin (d = 0) and the 4 neighbours at 0.1 are
  // within 0.15; the diagonals (0.141) too: 9 bins, all in the target.
  const InsertResult r = field.Insert(Eigen::Vector2d(0.25, 0.25), &newly);
  EXPECT_EQ(r.bin, 2 * 10 + 2);
  EXPECT_EQ(r.newly_covered, 9);
  EXPECT_EQ(newly.size(), 9u);
  EXPECT_EQ(field.counts().covered_bins, 9);
  EXPECT_EQ(field.counts().occupied_bins, 1);
  EXPECT_DOUBLE_EQ(field.counts().Coverage(), 9.0 / 50.0);
  // One at (0.75, 0.75): outside the target, it refines 9 bins but covers none.
  newly.clear();
  EXPECT_EQ(field.Insert(Eigen::Vector2d(0.75, 0.75), &newly).newly_covered, 0);
  EXPECT_EQ(newly.size(), 9u);
  EXPECT_EQ(field.counts().covered_bins, 9);
  EXPECT_EQ(field.counts().occupied_bins, 2);
  EXPECT_EQ(field.counts().occupied_target_bins, 1);
  EXPECT_EQ(field.counts().zone_bins[0], 18);
  // A second elite in the same bin changes no coverage.
  const InsertResult again = field.Insert(Eigen::Vector2d(0.26, 0.24));
  EXPECT_EQ(again.newly_covered, 0);
  EXPECT_EQ(field.ElitesIn(22), 2);
  EXPECT_EQ(field.counts().occupied_bins, 2);
  EXPECT_EQ(field.counts().elites, 3);
}

TEST(DistanceField, FourSeedsOnThePickAndPlaceGridCoverAboutOnePerMille) {
  // The paper: coverage starts at 0.1 % from four seeds on this grid. Our default seed goals.
  const auto task = tasks::LoadTask("pick_place");
  const CurriculumOptions o = CurriculumOptions::LoadDefault("pick_place");
  DistanceField field(task->bins(), task->spec().target, o.delta_ref, o.delta_exp);
  for (const Eigen::Vector2d& g : {Eigen::Vector2d(0.94, 0.34), Eigen::Vector2d(1.15, -0.67),
                                   Eigen::Vector2d(1.64, 0.29), Eigen::Vector2d(1.93, -0.52)}) {
    field.Insert(g);
  }
  // pi * 0.01^2 * 120,000 = 37.7 bins per seed, 4 apart.
  EXPECT_GE(field.counts().covered_bins, 4 * 34);
  EXPECT_LE(field.counts().covered_bins, 4 * 42);
  EXPECT_NEAR(100 * field.counts().Coverage(), 0.126, 0.015);
  EXPECT_EQ(field.counts().occupied_bins, 4);
}

TEST(DistanceField, EveryTaskCoversTheBinOfAnEliteWithTheShippedOptions) {
  for (const std::string& name : tasks::TaskNames()) {
    const auto task = tasks::LoadTask(name);
    const CurriculumOptions o = CurriculumOptions::LoadDefault(name);
    DistanceField field(task->bins(), task->spec().target, o.delta_ref, o.delta_exp);
    // A goal at the corner of a bin, the farthest place from its centre.
    Eigen::VectorXd corner(task->dims());
    for (int a = 0; a < task->dims(); ++a) {
      corner[a] = task->spec().axes[a].min + 3 * task->spec().axes[a].resolution + 1e-9;
    }
    const InsertResult r = field.Insert(corner);
    EXPECT_EQ(field.ZoneOf(r.bin), Zone::kRefine) << name;
  }
}

TEST(DistanceField, GoalsThatLeaveTheGrid) {
  const tasks::BinGrid reject = Grid(0, 1, 0, 1, 0.1);
  DistanceField a(reject, Whole(reject), 0.15, 0.3);
  const InsertResult r = a.Insert(Eigen::Vector2d(1.2, 0.5));
  EXPECT_EQ(r.bin, -1);
  EXPECT_EQ(a.counts().out_of_grid, 1);
  EXPECT_EQ(a.counts().elites, 0);
  EXPECT_EQ(a.counts().zone_bins[2], 100);  // nothing moved
  const tasks::BinGrid clamp = Grid(0, 1, 0, 1, 0.1, tasks::OutOfRange::kClamp);
  DistanceField b(clamp, Whole(clamp), 0.15, 0.3);
  EXPECT_EQ(b.Insert(Eigen::Vector2d(1.2, 0.55)).bin, 9 * 10 + 5);  // the edge bin
  EXPECT_EQ(b.counts().out_of_grid, 0);
  ExpectError([&] { a.Insert(Eigen::Vector3d(0.1, 0.1, 0.1)); }, {"3 values", "2 axes"});
  ExpectError([&] { a.Insert(Eigen::Vector2d(NAN, 0.1)); }, {"not finite"});
  ExpectError([&] { DistanceField(reject, Whole(reject), 0.3, 0.3); }, {"0 < delta_ref"});
  ExpectError([&] { a.Distance(100); }, {"bin 100 is outside [0, 100)"});
}

TEST(DistanceField, OneAndThreeAxes) {
  const tasks::BinGrid line("line", {{"h", "m", "", 0.0, 1.0, 0.01}});
  tasks::TargetRegion t;
  t.min = Eigen::VectorXd::Constant(1, 0.0);
  t.max = Eigen::VectorXd::Constant(1, 1.0);
  DistanceField f1(line, t, 0.02, 0.1);
  f1.Insert(Eigen::VectorXd::Constant(1, 0.505));
  EXPECT_EQ(f1.counts().covered_bins,
            3);  // centres 0.495, 0.505, 0.515 (0.485: d = 0.02, not < 0.02)
  const tasks::BinGrid cube(
      "cube", {{"a", "", "", 0, 1, 0.1}, {"b", "", "", 0, 1, 0.1}, {"c", "", "", 0, 1, 0.1}});
  tasks::TargetRegion t3;
  t3.min = Eigen::VectorXd::Zero(3);
  t3.max = Eigen::VectorXd::Ones(3);
  DistanceField f3(cube, t3, 0.15, 0.3);
  std::mt19937_64 rng(1);
  std::vector<Eigen::VectorXd> e;
  for (int i = 0; i < 20; ++i) {
    e.push_back(RandomGoal(cube, rng));
    f3.Insert(e.back());
  }
  for (int64_t b = 0; b < cube.NumBins(); ++b) {
    ASSERT_NEAR(f3.Distance(b), BruteDistance(cube, b, e), 1e-12);
  }
}

}  // namespace
}  // namespace dart::curriculum
