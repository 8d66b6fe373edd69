// The deploy's loop timing: PeriodicClock (clock_nanosleep on an absolute schedule) at 500 Hz,
// each cycle doing what the deploy's cycle does (a state machine step, a LowCmd built and its
// CRC checked), wake-up latency after each deadline as p50 / p99 / max (us) and missed
// deadlines. --benchmark_min_time sets the duration (docs/benchmarks.md: 60 s). Reports what it
// got: mlockall, SCHED_FIFO and the CPU pin need privileges (counters memory_locked, fifo).
//
// And the latency from a LowCmd's write to the sim-bridge's physics step that applies it
// (BM_LowCmdWriteToApply): a writer at 500 Hz on `rt/lowcmd` and a SimBridge (the standing G1,
// its own thread) in this process on the loopback profile, both on one monotonic clock: the write
// time travels in the command's reserve words, the bridge reports arrival and apply times
// (SimBridgeOptions::on_apply). p50 / p99 / max of write->arrival (DDS) and write->apply (DDS plus
// the wait for the next physics step: the bridge steps physics every `timestep`), per timestep.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/dds/unitree_crc.h"
#include "dart/deploy/low_cmd.h"
#include "dart/deploy/realtime.h"
#include "dart/deploy/sim_bridge.h"
#include "dart/deploy/state_machine.h"
#include "dart/robot/robot_model.h"
#include "unitree_hgPubSubTypes.h"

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

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

// range(0): the bridge's physics timestep in us; range(1): seconds of commands.
void BM_LowCmdWriteToApply(benchmark::State& state) {
  const dart::robot::RobotModel model = dart::robot::RobotModel::Load();
  // A domain of its own (benchmarks run beside tests): 200 + pid % 30.
  const int domain = 200 + static_cast<int>(getpid() % 30);
  auto participant = dart::dds::Participant::Create(
      {.domain_id = domain, .profile = "loopback", .name = "deploy_bench"});
  std::mutex mutex;
  std::vector<double> to_arrival, to_apply;
  SimBridgeOptions options;
  options.scene.timestep = static_cast<double>(state.range(0)) * 1e-6;
  options.on_apply = [&](const std::array<uint32_t, 4>& reserve, double arrival, double applied) {
    const double written =
        static_cast<double>((static_cast<uint64_t>(reserve[0]) << 32) | reserve[1]) * 1e-9;
    std::lock_guard<std::mutex> lock(mutex);
    to_arrival.push_back(arrival - written);
    to_apply.push_back(applied - written);
  };
  SimBridge bridge(participant, options);
  std::atomic<bool> stop{false};
  SimBridgeStats stats;
  std::thread physics([&] { stats = bridge.Run(stop); });
  dart::dds::Publisher<unitree_hg::msg::dds_::LowCmd_PubSubType> writer(
      participant, dart::dds::topics::kLowCmd, dart::dds::TopicClass::kRealtime);
  writer.WaitForReaders(1, std::chrono::milliseconds(5000));
  MotorTargets targets;
  for (int j = 0; j < kNumMotors; ++j) {
    targets.q[static_cast<size_t>(j)] = model.joints()[j].default_q;
    targets.kp[static_cast<size_t>(j)] = model.joints()[j].kp;
    targets.kd[static_cast<size_t>(j)] = model.joints()[j].kd;
  }
  unitree_hg::msg::dds_::LowCmd_ cmd;
  int written = 0;
  for (auto _ : state) {
    PeriodicClock clock(500);
    clock.Start();
    const int n = static_cast<int>(state.range(1)) * 500;
    for (int i = 0; i < n; ++i) {
      clock.Wait();
      BuildLowCmd(targets, 5, cmd);
      const auto ns = static_cast<uint64_t>(MonotonicSeconds() * 1e9);
      cmd.reserve()[0] = static_cast<uint32_t>(ns >> 32);
      cmd.reserve()[1] = static_cast<uint32_t>(ns & 0xffffffffu);
      dart::dds::SetCrc(cmd);
      writer.Write(cmd);
      ++written;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stop = true;
  physics.join();
  std::lock_guard<std::mutex> lock(mutex);
  state.counters["written"] = written;
  state.counters["applied"] = static_cast<double>(to_apply.size());
  state.counters["arrival_p50_us"] = Percentile(to_arrival, 0.5) * 1e6;
  state.counters["arrival_p99_us"] = Percentile(to_arrival, 0.99) * 1e6;
  state.counters["apply_p50_us"] = Percentile(to_apply, 0.5) * 1e6;
  state.counters["apply_p99_us"] = Percentile(to_apply, 0.99) * 1e6;
  state.counters["apply_max_us"] = Percentile(to_apply, 1.0) * 1e6;
  state.counters["late_cycles"] = static_cast<double>(stats.late_cycles);
}
// The evaluator's 5 ms step (what `dart sim-bridge` uses unless told) and unitree_mujoco's 2 ms,
// 10 s of commands each.
BENCHMARK(BM_LowCmdWriteToApply)
    ->Args({5000, 10})
    ->Args({2000, 10})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
