// Generator throughput as ratios to this machine's libtorch float32 matmul rate, in one run:
// training (tokens/s; model FLOPs = 3 x Generator::ForwardFlopsPerWindow per window, forward +
// backward) and DDIM-10 sampling with CFG of batches of 1-64 candidate windows in one run
// (Generator::SampleWindows; windows/s; 2 passes x 10 steps x the forward FLOPs per window), in
// runs of the default sample.max_batch (8) windows and, for comparison, in one run (max_batch =
// batch).
// `of_matmul` is the achieved model FLOP rate over the 512 x 512 matmul rate measured right before
// and right after the same benchmark (their mean, `matmul_GFLOP/s`), both on the wall clock (the
// work runs on every core): the share of the machine's dense-matmul speed the generator reaches.
// Model: the default windows (h 10, H 40) with a small network (width 64, 2 + 2 layers), on the
// shared demo. Skips when the demo is not there. `peak_rss_MB`: the process's peak resident
// memory after each benchmark (training runs first). 5 repetitions; read the medians.
//
// `threads`: the generator's `threads` option (0: the machine's cores, the default; 1: the whole
// batch on one thread): the batch cut into one shard per thread, each with single-threaded BLAS.
//
// With the generator commands' malloc settings (generator::TuneMallocForTensors; set
// DART_BENCH_DEFAULT_MALLOC=1 for glibc's defaults).
//
//   build/release/benchmarks/generator_bench
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "bench_clock.h"
#include "dart/core/paths.h"
#include "dart/generator/allocator.h"
#include "dart/generator/generator.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"

namespace {

namespace gen = dart::generator;

std::filesystem::path DemoPath() {
  return dart::SharedDir() / "data/demos/omomo_sub3_largebox_003_g1.npz";
}

// Peak resident memory of the process so far (MB): training and sampling set it in turn.
double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double MatmulGflops() { return gen::MeasureMatmulGflops(512, 0.5); }

gen::GeneratorOptions BenchOptions() {
  gen::GeneratorOptions o;
  o.model.width = 64;
  o.model.global_layers = 2;
  o.model.local_layers = 2;
  o.train.batch = 16;
  o.train.steps = 5;
  return o;
}

// What both generator benchmarks start from: the shared demo, its task and the robot's feature
// codec; nullopt (the benchmark skipped) when the demo is not there.
struct BenchInputs {
  dart::motion::Clip clip;
  std::unique_ptr<dart::tasks::Task> task;
  dart::motion::FrameFeatures codec;
};

std::optional<BenchInputs> LoadInputs(benchmark::State& state) {
  if (!std::filesystem::exists(DemoPath())) {
    state.SkipWithError("shared demo not found");
    return std::nullopt;
  }
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  return BenchInputs{dart::motion::ReadClip(DemoPath()), dart::tasks::LoadTask("pick_place"),
                     dart::motion::FrameFeatures::FromJointTable(robot.joints())};
}

void BM_TrainTokens(benchmark::State& state) {
  const std::optional<BenchInputs> in = LoadInputs(state);
  if (!in) {
    return;
  }
  const dart::motion::Clip& clip = in->clip;
  const dart::tasks::Task* task = in->task.get();
  gen::GeneratorOptions o = BenchOptions();
  o.threads = static_cast<int>(state.range(0));
  const double o_rows = o.history + o.horizon;
  gen::Generator g(o, in->codec, *task);
  g.Train({clip}, *task);  // warm-up (and the statistics)
  const double matmul_before = MatmulGflops();
  int64_t tokens = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const gen::TrainReport r = g.Train({clip}, *task);
    tokens += r.tokens;
    seconds += r.seconds;
  }
  const double windows = static_cast<double>(tokens) / (o_rows * 7.0);  // 7 groups per frame
  const double model_gflops = 3.0 * g.ForwardFlopsPerWindow() * windows / seconds / 1e9;
  const double matmul = 0.5 * (matmul_before + MatmulGflops());
  state.counters["tokens/s"] = tokens / seconds;
  state.counters["model_GFLOP/s"] = model_gflops;
  state.counters["matmul_GFLOP/s"] = matmul;
  state.counters["of_matmul"] = model_gflops / matmul;
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_TrainTokens)
    ->ArgNames({"threads"})
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_SampleDdim10(benchmark::State& state) {
  const std::optional<BenchInputs> in = LoadInputs(state);
  if (!in) {
    return;
  }
  const dart::motion::Clip& clip = in->clip;
  const dart::tasks::Task* task = in->task.get();
  gen::GeneratorOptions o = BenchOptions();
  o.train.steps = 1;
  // state.range(1): windows per denoiser call (sample.max_batch); 0 = the default.
  if (state.range(1) > 0) {
    o.sample.max_batch = static_cast<int>(state.range(1));
  }
  o.threads = static_cast<int>(state.range(2));
  gen::Generator g(o, in->codec, *task);
  g.Train({clip}, *task);
  const auto windows = dart::motion::SegmentClip(clip, g.codec(), o.TrainWindows());
  const auto& w = windows[windows.size() / 2];
  const Eigen::VectorXd cond =
      gen::WindowCondition(*task, task->AchievedGoal(clip), clip, w.anchor_frame);
  const dart::motion::RowMatrix hist = w.features.topRows(o.history);
  // A batch of candidates: state.range(0) windows per DDIM run, each with its own seed.
  const auto batch = static_cast<size_t>(state.range(0));
  const std::vector<dart::motion::RowMatrix> hists(batch, hist);
  const std::vector<Eigen::VectorXd> conds(batch, cond);
  std::vector<uint64_t> seeds(batch);
  uint64_t seed = 0;
  int64_t count = 0;
  const double matmul_before = MatmulGflops();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (uint64_t& s : seeds) {
      s = ++seed;
    }
    benchmark::DoNotOptimize(g.SampleWindows(hists, conds, seeds));
    count += static_cast<int64_t>(batch);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double per_window = 2.0 * o.diffusion.ddim_steps * g.ForwardFlopsPerWindow();
  const double model_gflops = per_window * static_cast<double>(count) / seconds / 1e9;
  const double matmul = 0.5 * (matmul_before + MatmulGflops());
  state.counters["windows/s"] = static_cast<double>(count) / seconds;
  state.counters["model_GFLOP/s"] = model_gflops;
  state.counters["matmul_GFLOP/s"] = matmul;
  state.counters["of_matmul"] = model_gflops / matmul;
  state.counters["peak_rss_MB"] = PeakRssMb();
}
BENCHMARK(BM_SampleDdim10)
    ->ArgNames({"batch", "max_batch", "threads"})
    ->Args({1, 0, 0})
    ->Args({8, 0, 0})
    ->Args({8, 0, 1})
    ->Args({16, 0, 0})
    ->Args({32, 0, 0})
    ->Args({64, 0, 0})
    ->Args({16, 16, 0})
    ->Args({64, 64, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

// The malloc settings the generator commands and services run with (docs/generator.md, "Speed");
// DART_BENCH_DEFAULT_MALLOC=1 leaves glibc's defaults, for comparison.
int main(int argc, char** argv) {
  if (std::getenv("DART_BENCH_DEFAULT_MALLOC") == nullptr) gen::TuneMallocForTensors();
  return dart::bench::RunBenchmarks(argc, argv);
}
