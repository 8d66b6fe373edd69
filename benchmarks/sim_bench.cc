// Physics throughput of the evaluator scene (G1 + 2 kg box, dt 0.005, implicit): bare mj_step
// against Scene::Step with the PD law applied every physics step and the state checks. Every
// variant restarts from the default pose after one simulated second so that all see similar
// contact counts. items_per_second = physics steps per CPU second (all three on the CPU clock).
// BM_SceneStepOverInlinePd runs both sides of the ratio that matters in each iteration (one
// episode of inline PD, then the same episode through Scene::Step, from the same reset state and
// with the same command) on the thread's CPU clock and prints it: `ratio` = Scene::Step time /
// inline PD time (1: no overhead). 5 repetitions; read the medians.
//
//   build/release/benchmarks/sim_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "bench_clock.h"
#include "dart/sim/pd_control.h"
#include "dart/sim/scene.h"

namespace {

using dart::sim::PdCommand;
using dart::sim::Scene;
using dart::sim::SceneOptions;

constexpr int kStepsPerEpisode = 200;  // 1 s at dt 0.005

SceneOptions BenchOptions() {
  SceneOptions o;
  o.robot_file = std::string(DART_SOURCE_DIR) + "/configs/robots/g1_29dof_robot.xml";
  o.box_pos = {0.6, 0.0, 0.15};  // on the floor in front of the robot
  return o;
}

// Legs and waist at 3x the table's gains: the default pose stands, as in the tests.
PdCommand StandCommand(const Scene& scene) {
  PdCommand cmd = PdCommand::HoldDefault(scene.joints());
  for (int i = 0; i < 15; ++i) {
    cmd.kp[i] *= 3.0;
    cmd.kd[i] *= 3.0;
  }
  return cmd;
}

// mj_step alone, ctrl zero (the robot collapses within the second).
void BM_BareMjStep(benchmark::State& state) {
  Scene scene(BenchOptions());
  const mjModel* m = scene.model();
  mjData* d = scene.mutable_data();
  int64_t steps = 0;
  for (auto _ : state) {
    if (steps % kStepsPerEpisode == 0) {
      scene.ResetToDefault();
    }
    mj_step(m, d);
    ++steps;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_BareMjStep);

// mj_step with the PD torque written to ctrl by hand (no Scene bookkeeping).
void BM_MjStepInlinePd(benchmark::State& state) {
  Scene scene(BenchOptions());
  const mjModel* m = scene.model();
  mjData* d = scene.mutable_data();
  const PdCommand cmd = StandCommand(scene);
  const auto& joints = scene.joints();
  int64_t steps = 0;
  for (auto _ : state) {
    if (steps % kStepsPerEpisode == 0) {
      scene.ResetToDefault();
    }
    for (const auto& j : joints) {
      const double tau = cmd.kp[j.index] * (cmd.q[j.index] - d->qpos[j.qpos_adr]) -
                         cmd.kd[j.index] * d->qvel[j.dof_adr];
      d->ctrl[j.actuator_id] = std::clamp(tau, -j.effort, j.effort);
    }
    mj_step(m, d);
    ++steps;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_MjStepInlinePd);

// Scene::Step: decimation 4 physics steps per call, PD every step, NaN/explosion checks.
void BM_SceneStep(benchmark::State& state) {
  Scene scene(BenchOptions());
  const PdCommand cmd = StandCommand(scene);
  const int decimation = scene.options().decimation;
  int64_t steps = 0;
  for (auto _ : state) {
    if (steps % kStepsPerEpisode == 0) {
      scene.ResetToDefault();
    }
    const auto r = scene.Step(cmd);
    if (!r.status.ok()) {
      state.SkipWithError(r.status.message.c_str());
    }
    steps += decimation;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_SceneStep);

// Both in one iteration: an episode (1 s) of inline PD + mj_step, then the same episode through
// Scene::Step, each timed on the thread's CPU clock.
void BM_SceneStepOverInlinePd(benchmark::State& state) {
  Scene scene(BenchOptions());
  const mjModel* m = scene.model();
  mjData* d = scene.mutable_data();
  const PdCommand cmd = StandCommand(scene);
  const auto& joints = scene.joints();
  const int decimation = scene.options().decimation;
  double inline_s = 0, scene_s = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    scene.ResetToDefault();
    const double t0 = dart::bench::ThreadSeconds();
    for (int k = 0; k < kStepsPerEpisode; ++k) {
      for (const auto& j : joints) {
        const double tau = cmd.kp[j.index] * (cmd.q[j.index] - d->qpos[j.qpos_adr]) -
                           cmd.kd[j.index] * d->qvel[j.dof_adr];
        d->ctrl[j.actuator_id] = std::clamp(tau, -j.effort, j.effort);
      }
      mj_step(m, d);
    }
    const double t1 = dart::bench::ThreadSeconds();
    scene.ResetToDefault();
    const double t2 = dart::bench::ThreadSeconds();
    for (int k = 0; k < kStepsPerEpisode / decimation; ++k) {
      const auto r = scene.Step(cmd);
      if (!r.status.ok()) {
        state.SkipWithError(r.status.message.c_str());
      }
    }
    const double t3 = dart::bench::ThreadSeconds();
    inline_s += t1 - t0;
    scene_s += t3 - t2;
    steps += 2 * kStepsPerEpisode;
  }
  state.counters["inline_steps/s"] =
      static_cast<double>(state.iterations()) * kStepsPerEpisode / inline_s;
  state.counters["scene_steps/s"] =
      static_cast<double>(state.iterations()) * kStepsPerEpisode / scene_s;
  state.counters["ratio"] = scene_s / inline_s;
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_SceneStepOverInlinePd)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return dart::bench::RunBenchmarks(argc, argv); }
