// The rollout engine's overhead: RunRollout with the playback tracker against a bare loop of
// mj_step with the same PD law written by hand, on the same scene and the same standing
// reference (1 s at 50 fps, kp x10 so that both stand and see the same contacts). The rollout
// adds the tracker, the recording of every frame, contact queries and fall checks.
// items_per_second = physics steps per second; the ratio of the two is the engine's efficiency
// (issue target >= 0.9). BM_RolloutWbc runs the whole-body controller (tracker "wbc", the real
// gains) on the same reference: its ratio to the bare loop is the controller's cost (issue
// target: at most 5x slower). The /threads:2 variants run one independent rollout per thread
// on the two cores (items = physics steps of all threads per wall second). Measure in one run:
//
//   build/release/benchmarks/rollout_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <vector>

#include "dart/core/paths.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/scene.h"
#include "dart/tracking/playback_tracker.h"
#include "dart/tracking/rollout.h"
#include "dart/tracking/wbc_tracker.h"

namespace {

constexpr int kFrames = 51;  // 1 s at 50 fps
constexpr double kKpScale = 10.0;

dart::motion::Clip StandingReference() {
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  const Eigen::VectorXd qpos = robot.DefaultQpos();
  dart::motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(kFrames, 3);
  clip.root_quat.resize(kFrames, 4);
  clip.joint_pos.resize(kFrames, 29);
  clip.object_pos.resize(kFrames, 3);
  clip.object_quat.resize(kFrames, 4);
  for (int t = 0; t < kFrames; ++t) {
    clip.root_pos.row(t) = qpos.segment<3>(0).transpose();
    clip.root_quat.row(t) = qpos.segment<4>(3).transpose();
    clip.joint_pos.row(t) = qpos.segment<29>(7).transpose();
    clip.object_pos.row(t) << 0.6, 0.0, 0.15;
    clip.object_quat.row(t) << 1, 0, 0, 0;
  }
  return clip;
}

void BM_BareMjStepWithPd(benchmark::State& state) {
  const dart::motion::Clip reference = StandingReference();
  dart::sim::Scene scene;
  const mjModel* m = scene.model();
  mjData* d = scene.mutable_data();
  const auto& joints = scene.joints();
  const int decimation = scene.options().decimation;
  int64_t steps = 0;
  for (auto _ : state) {
    scene.SetState(reference, 0);
    for (int frame = 1; frame < kFrames; ++frame) {
      for (int k = 0; k < decimation; ++k) {
        for (const auto& j : joints) {
          const double tau =
              kKpScale * j.kp * (reference.joint_pos(frame, j.index) - d->qpos[j.qpos_adr]) -
              j.kd * d->qvel[j.dof_adr];
          d->ctrl[j.actuator_id] = std::clamp(tau, -j.effort, j.effort);
        }
        mj_step(m, d);
        ++steps;
      }
    }
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_BareMjStepWithPd)
    ->Unit(benchmark::kMillisecond)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime();

void BM_RolloutPlayback(benchmark::State& state) {
  const dart::motion::Clip reference = StandingReference();
  dart::sim::Scene scene;
  dart::tracking::PlaybackOptions options;
  options.kp_scale = kKpScale;
  dart::tracking::PlaybackTracker tracker(options);
  int64_t steps = 0;
  for (auto _ : state) {
    const auto result = dart::tracking::RunRollout(scene, tracker, reference);
    if (!result.completed) state.SkipWithError(result.reason.c_str());
    steps += static_cast<int64_t>(result.frames - 1) * scene.options().decimation;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_RolloutPlayback)->Unit(benchmark::kMillisecond);

void BM_RolloutWbc(benchmark::State& state) {
  const dart::motion::Clip reference = StandingReference();
  dart::sim::Scene scene;
  // The controller alone: the dynamics filter runs once per reference in Reset and is measured
  // by BM_FilterDemo.
  dart::tracking::WbcTracker tracker(dart::tracking::WbcTrackerOptions::FromConfig(
      dart::Config::Parse("filter: false\n", "<bench>")));
  int64_t steps = 0;
  for (auto _ : state) {
    const auto result = dart::tracking::RunRollout(scene, tracker, reference);
    if (!result.completed) state.SkipWithError(result.reason.c_str());
    steps += static_cast<int64_t>(result.frames - 1) * scene.options().decimation;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_RolloutWbc)->Unit(benchmark::kMillisecond)->Threads(1)->Threads(2)->UseRealTime();

// The dynamics filter on the shared demo (325 frames, 6.5 s): items = reference frames.
void BM_FilterDemo(benchmark::State& state) {
  const dart::motion::Clip demo =
      dart::motion::ReadClip(dart::SharedDir() / "data/demos/omomo_sub3_largebox_003_g1.npz");
  const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
  const dart::filter::FilterOptions options = dart::filter::FilterOptions::FromConfig(
      dart::Config::Load(dart::ConfigPath("filter/default.yaml").string()));
  const dart::tasks::BoxSpec box;
  int64_t frames = 0;
  for (auto _ : state) {
    const auto result = dart::filter::FilterReference(demo, robot, options, box);
    benchmark::DoNotOptimize(result.clip.joint_pos.data());
    frames += demo.frames();
  }
  state.SetItemsProcessed(frames);
}
BENCHMARK(BM_FilterDemo)->Unit(benchmark::kMillisecond);

// Resident memory of this process (bytes), from /proc/self/statm.
double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// Memory per rollout worker: what one more scene + tracker + a finished rollout (its recorded
// clip) adds to the resident set, averaged over 8 workers held at once.
void BM_WorkerMemory(benchmark::State& state) {
  const dart::motion::Clip reference = StandingReference();
  constexpr int kWorkers = 8;
  double per_worker = 0;
  for (auto _ : state) {
    const double before = ResidentBytes();
    std::vector<std::unique_ptr<dart::sim::Scene>> scenes;
    std::vector<dart::tracking::RolloutResult> results;
    for (int i = 0; i < kWorkers; ++i) {
      scenes.push_back(std::make_unique<dart::sim::Scene>());
      dart::tracking::PlaybackOptions options;
      options.kp_scale = kKpScale;
      dart::tracking::PlaybackTracker tracker(options);
      results.push_back(dart::tracking::RunRollout(*scenes.back(), tracker, reference));
    }
    per_worker = (ResidentBytes() - before) / kWorkers;
    benchmark::DoNotOptimize(results.data());
  }
  state.counters["rss_bytes_per_worker"] = per_worker;
}
BENCHMARK(BM_WorkerMemory)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
