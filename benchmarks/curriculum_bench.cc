// The curriculum at the paper's scale: the pick-and-place grid (x in [-3, 5], y in [-4.4, 1.6] at
// 0.02 m: 120,000 bins) holding 100,000 elites (achieved goals uniform over the grid), and
// N_sampled = 3,000 goals per iteration.
//
//   BM_InsertOneElite      one more elite, incremental (only the tiles it can change)
//   BM_FullRecompute       every d(b) again from every elite by brute force (bins x elites)
//   BM_RebuildByInserting  the field built from nothing by inserting the 100,000 elites
//   BM_Sample3000          3,000 goals from the zone lists (a zone by mass, a bin in it)
//   BM_Sample3000Cumulative the same draw from cumulative weights over all 120,000 bins,
//                          recomputed for the batch (std::discrete_distribution)
//   BM_Ratios              both sides of each comparison timed in one function on the same
//                          clock (steady_clock), ratios printed as counters
//
//   build/release/benchmarks/curriculum_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>

#include "dart/curriculum/curriculum.h"
#include "dart/tasks/task_registry.h"

namespace {

using dart::curriculum::Curriculum;
using dart::curriculum::CurriculumOptions;
using dart::curriculum::DistanceField;
using dart::curriculum::SampledGoal;
using dart::curriculum::Zone;

constexpr int kElites = 100000;
constexpr int kGoals = 3000;

std::vector<Eigen::VectorXd> RandomGoals(const dart::tasks::BinGrid& grid, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd g(grid.dims());
    for (int a = 0; a < grid.dims(); ++a) {
      g[a] = std::uniform_real_distribution<double>(grid.axes()[a].min, grid.axes()[a].max)(rng);
    }
    out.push_back(g);
  }
  return out;
}

// The pick-and-place curriculum with 100,000 elites, built once.
const Curriculum& Full() {
  static const std::unique_ptr<Curriculum> cur = [] {
    const auto task = dart::tasks::LoadTask("pick_place");
    auto c = std::make_unique<Curriculum>(*task, CurriculumOptions::LoadDefault("pick_place"));
    for (const auto& g : RandomGoals(task->bins(), kElites, 1)) c->AddElite(g);
    return c;
  }();
  return *cur;
}

// The naive sampler: P(b) for every bin recomputed, then n draws.
std::vector<SampledGoal> SampleCumulative(const Curriculum& cur, int n, std::mt19937_64& rng) {
  const DistanceField& field = cur.field();
  const int64_t bins = field.grid().NumBins();
  std::vector<double> w(static_cast<size_t>(bins));
  for (int64_t b = 0; b < bins; ++b) w[static_cast<size_t>(b)] = cur.Weight(field.ZoneOf(b));
  std::discrete_distribution<int64_t> pick(w.begin(), w.end());
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<SampledGoal> out;
  out.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const int64_t bin = pick(rng);
    Eigen::VectorXd goal = field.grid().Centre(bin);
    for (int a = 0; a < goal.size(); ++a) goal[a] += (unit(rng) - 0.5) * 0.02;
    out.push_back({goal, bin, field.ZoneOf(bin)});
  }
  return out;
}

void BM_InsertOneElite(benchmark::State& state) {
  Curriculum cur = Full();  // a copy: the inserts below do not grow the shared one
  const auto goals = RandomGoals(cur.field().grid(), 1 << 16, 2);
  size_t i = 0;
  int64_t scanned = 0;
  for (auto _ : state) {
    scanned += cur.AddElite(goals[i++ % goals.size()]).scanned_bins;
  }
  state.counters["bins_scanned_per_insert"] =
      static_cast<double>(scanned) / static_cast<double>(state.iterations());
  state.counters["coverage_pct"] = 100 * cur.counts().Coverage();
}
BENCHMARK(BM_InsertOneElite)->Unit(benchmark::kMicrosecond);

void BM_FullRecompute(benchmark::State& state) {
  Curriculum cur = Full();
  for (auto _ : state) {
    DistanceField field = cur.field();
    field.Recompute();
    benchmark::DoNotOptimize(field.counts().covered_bins);
  }
}
BENCHMARK(BM_FullRecompute)->Unit(benchmark::kSecond)->Iterations(1);

void BM_RebuildByInserting(benchmark::State& state) {
  const auto task = dart::tasks::LoadTask("pick_place");
  const auto goals = RandomGoals(task->bins(), kElites, 1);
  for (auto _ : state) {
    Curriculum cur(*task, CurriculumOptions::LoadDefault("pick_place"));
    for (const auto& g : goals) cur.AddElite(g);
    benchmark::DoNotOptimize(cur.counts().covered_bins);
  }
}
BENCHMARK(BM_RebuildByInserting)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Sample3000(benchmark::State& state) {
  const Curriculum& cur = Full();
  std::mt19937_64 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(cur.Sample(kGoals, rng));
}
BENCHMARK(BM_Sample3000)->Unit(benchmark::kMicrosecond);

void BM_Sample3000Cumulative(benchmark::State& state) {
  const Curriculum& cur = Full();
  std::mt19937_64 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(SampleCumulative(cur, kGoals, rng));
}
BENCHMARK(BM_Sample3000Cumulative)->Unit(benchmark::kMicrosecond);

template <typename Fn>
double Seconds(int repeats, Fn fn) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / repeats;
}

void BM_Ratios(benchmark::State& state) {
  for (auto _ : state) {
    Curriculum cur = Full();
    const auto goals = RandomGoals(cur.field().grid(), 2000, 4);
    size_t i = 0;
    const double insert_s = Seconds(2000, [&] { cur.AddElite(goals[i++]); });
    const double recompute_s = Seconds(1, [&] {
      DistanceField field = cur.field();
      field.Recompute();
      benchmark::DoNotOptimize(field.counts().covered_bins);
    });
    std::mt19937_64 rng(5);
    const double sample_s = Seconds(20, [&] { benchmark::DoNotOptimize(cur.Sample(kGoals, rng)); });
    const double cumulative_s =
        Seconds(20, [&] { benchmark::DoNotOptimize(SampleCumulative(cur, kGoals, rng)); });
    state.counters["insert_us"] = insert_s * 1e6;
    state.counters["full_recompute_s"] = recompute_s;
    state.counters["recompute_over_insert"] = recompute_s / insert_s;
    state.counters["sample3000_us"] = sample_s * 1e6;
    state.counters["cumulative3000_us"] = cumulative_s * 1e6;
    state.counters["cumulative_over_zone_lists"] = cumulative_s / sample_s;
  }
}
BENCHMARK(BM_Ratios)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
