// The deploy's loop timing: PeriodicClock (clock_nanosleep on an absolute schedule) at 500 Hz,
// each cycle doing what the deploy's cycle does (a state machine step, a LowCmd built and its
// CRC checked), wake-up latency after each deadline as p50 / p99 / max (us) and missed
// deadlines. --benchmark_min_time sets the duration (docs/benchmarks.md: 60 s). Reports what it
// got: mlockall, SCHED_FIFO and the CPU pin need privileges (counters memory_locked, fifo).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "dart/deploy/low_cmd.h"
#include "dart/deploy/realtime.h"
#include "dart/deploy/state_machine.h"
#include "dart/robot/robot_model.h"

namespace {

using namespace dart::deploy;

void BM_Loop500Hz(benchmark::State& state) {
  const dart::robot::RobotModel model = dart::robot::RobotModel::Load();
  dart::motion::Clip clip;
  clip.root_pos = dart::motion::RowMatrix::Zero(2, 3);
  clip.root_quat = dart::motion::RowMatrix::Zero(2, 4);
  clip.root_quat.col(0).setOnes();
  clip.joint_pos = dart::motion::RowMatrix::Zero(2, 29);
  for (int j = 0; j < 29; ++j) clip.joint_pos.col(j).setConstant(model.joints()[j].default_q);
  DeployConfig config;
  config.loop.lock_memory = true;
  config.loop.fifo_priority = static_cast<int>(state.range(0));
  config.loop.cpu = static_cast<int>(state.range(1));
  config.phases.wait_state_s = 1e9;
  const RealtimeReport rt = PrepareRealtime(config.loop);
  const JointReference reference(clip, model.joints(), 0.05);
  StateMachine machine(config, model.joints(), reference);
  RobotState robot;
  for (int j = 0; j < 29; ++j) robot.q[static_cast<size_t>(j)] = model.joints()[j].default_q;
  unitree_hg::msg::dds_::LowCmd_ cmd;
  std::vector<int64_t> latency;
  latency.reserve(1 << 20);
  PeriodicClock clock(500);
  clock.Start();
  uint32_t tick = 0;
  for (auto _ : state) {
    clock.Wait();
    const double now = MonotonicSeconds();
    robot.tick = ++tick;
    machine.OnLowState(now, robot);
    const Output& out = machine.Step(now, {});
    BuildLowCmd(out.targets, 5, cmd);
    benchmark::DoNotOptimize(LowCmdCrcOk(cmd));
    if (latency.size() < latency.capacity()) latency.push_back(clock.last_latency_ns());
  }
  std::sort(latency.begin(), latency.end());
  auto pct = [&](double p) {
    return latency.empty()
               ? 0.0
               : latency[static_cast<size_t>(p * static_cast<double>(latency.size() - 1))] / 1e3;
  };
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = latency.empty() ? 0.0 : latency.back() / 1e3;
  state.counters["missed"] = static_cast<double>(clock.overruns());
  state.counters["memory_locked"] = rt.memory_locked;
  state.counters["fifo"] = rt.fifo;
}
// (SCHED_FIFO priority, CPU): the normal scheduler unpinned; FIFO 80 pinned to CPU 1.
BENCHMARK(BM_Loop500Hz)->Args({0, -1})->Args({80, 1})->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
