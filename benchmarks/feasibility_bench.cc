// Throughput of the feasibility score (frames/s) on the shared demo, with the model's bare
// mj_inverse rate on the same frames as the yardstick: the score runs one inverse-dynamics call
// per frame plus the contact-wrench NNLS, so score rate / mj_inverse rate says what the rest
// costs. Skips when the shared demo is not there. BM_FeasibilityOverInverse runs both in each
// iteration on the thread's CPU clock and prints `ratio` = the score's time over the time of
// one mj_inverse per frame (what a frame's score costs, in mj_inverse calls). 5 repetitions;
// read the medians.
//
//   build/release/benchmarks/feasibility_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bench_clock.h"
#include "dart/core/paths.h"
#include "dart/feasibility/clip_feasibility.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"

namespace {

std::filesystem::path DemoPath() {
  return dart::SharedDir() / "data/demos/omomo_sub3_largebox_003_g1.npz";
}

void BM_FeasibilityScore(benchmark::State& state) {
  if (!std::filesystem::exists(DemoPath())) {
    state.SkipWithError("shared demo not found");
    return;
  }
  const dart::motion::Clip clip = dart::motion::ReadClip(DemoPath());
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  const dart::feasibility::FeasibilityOptions options;
  int64_t frames = 0;
  for (auto _ : state) {
    const auto report = dart::feasibility::ScoreClip(clip, robot, options, "demo");
    benchmark::DoNotOptimize(report.summary);
    frames += clip.frames();
  }
  state.SetItemsProcessed(frames);
}
BENCHMARK(BM_FeasibilityScore)->Unit(benchmark::kMillisecond);

void BM_BareMjInverse(benchmark::State& state) {
  if (!std::filesystem::exists(DemoPath())) {
    state.SkipWithError("shared demo not found");
    return;
  }
  const dart::motion::Clip clip = dart::motion::ReadClip(DemoPath());
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  mjModel* m = mj_copyModel(nullptr, robot.model());
  m->opt.disableflags |= mjDSBL_CONTACT;
  mjData* d = mj_makeData(m);
  int64_t frames = 0;
  for (auto _ : state) {
    for (int t = 0; t < clip.frames(); ++t) {
      for (int k = 0; k < 3; ++k) {
        d->qpos[k] = clip.root_pos(t, k);
      }
      for (int k = 0; k < 4; ++k) {
        d->qpos[3 + k] = clip.root_quat(t, k);
      }
      for (int j = 0; j < 29; ++j) {
        d->qpos[7 + j] = clip.joint_pos(t, j);
      }
      mj_inverse(m, d);
      benchmark::DoNotOptimize(d->qfrc_inverse[0]);
    }
    frames += clip.frames();
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  state.SetItemsProcessed(frames);
}
BENCHMARK(BM_BareMjInverse)->Unit(benchmark::kMillisecond);

// Both in one iteration: the score of the demo, then one mj_inverse per demo frame.
void BM_FeasibilityOverInverse(benchmark::State& state) {
  if (!std::filesystem::exists(DemoPath())) {
    state.SkipWithError("shared demo not found");
    return;
  }
  const dart::motion::Clip clip = dart::motion::ReadClip(DemoPath());
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  const dart::feasibility::FeasibilityOptions options;
  mjModel* m = mj_copyModel(nullptr, robot.model());
  m->opt.disableflags |= mjDSBL_CONTACT;
  mjData* d = mj_makeData(m);
  double score_s = 0, inverse_s = 0;
  for (auto _ : state) {
    const double t0 = dart::bench::ThreadSeconds();
    const auto report = dart::feasibility::ScoreClip(clip, robot, options, "demo");
    benchmark::DoNotOptimize(report.summary);
    const double t1 = dart::bench::ThreadSeconds();
    for (int t = 0; t < clip.frames(); ++t) {
      for (int k = 0; k < 3; ++k) {
        d->qpos[k] = clip.root_pos(t, k);
      }
      for (int k = 0; k < 4; ++k) {
        d->qpos[3 + k] = clip.root_quat(t, k);
      }
      for (int j = 0; j < 29; ++j) {
        d->qpos[7 + j] = clip.joint_pos(t, j);
      }
      mj_inverse(m, d);
      benchmark::DoNotOptimize(d->qfrc_inverse[0]);
    }
    const double t2 = dart::bench::ThreadSeconds();
    score_s += t1 - t0;
    inverse_s += t2 - t1;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  const double frames = static_cast<double>(state.iterations()) * clip.frames();
  state.counters["score_frames/s"] = frames / score_s;
  state.counters["inverse_calls/s"] = frames / inverse_s;
  state.counters["ratio"] = score_s / inverse_s;  // a frame's score in mj_inverse calls
}
BENCHMARK(BM_FeasibilityOverInverse)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return dart::bench::RunBenchmarks(argc, argv); }
