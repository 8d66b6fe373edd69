// Throughput of the feasibility score (frames/s) on the shared demo, with the model's bare
// mj_inverse rate on the same frames as the yardstick: the score runs one inverse-dynamics call
// per frame plus the contact-wrench NNLS, so score rate / mj_inverse rate says what the rest
// costs. Skips when the shared demo is not there.
//
//   build/release/benchmarks/feasibility_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <filesystem>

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
      for (int k = 0; k < 3; ++k) d->qpos[k] = clip.root_pos(t, k);
      for (int k = 0; k < 4; ++k) d->qpos[3 + k] = clip.root_quat(t, k);
      for (int j = 0; j < 29; ++j) d->qpos[7 + j] = clip.joint_pos(t, j);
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

}  // namespace

BENCHMARK_MAIN();
