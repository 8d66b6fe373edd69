// Training throughput of the tracking policy (issue 21), at 1 and 2 threads, on real references
// (the default pick-and-place seed pick_place_00, the shared LAFAN1 walk's first 10 s) and the
// synthetic standing reference:
//   BM_Ppo     PPO iterations (16 envs x 24 steps, the 512/256/128 actor of configs/policy/
//              dagger.yaml on 154 inputs, the 512/256/128 critic): env steps per wall second,
//              and the shares of the wall time spent stepping physics (with the observations
//              and rewards), in the networks while collecting, and in the update;
//   BM_Dagger  DAgger rounds (16 episodes of at most 100 frames, 20 epochs): labelled samples
//              per wall second (physics with the wbc teacher and the student, then the fit).
// Both on the wall clock: the work runs on every thread asked for. Read the 1-thread vs 2-thread
// ratio from one run (`speedup_vs_1` is printed on the 2-thread rows).
//
//   build/release/benchmarks/policy_train_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string>

#include "bench_references.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy_train/dagger.h"
#include "dart/policy_train/ppo.h"
#include "dart/sim/scene.h"

namespace {

using dart::bench::GetReference;
namespace pt = dart::policy_train;

const std::vector<std::string>& Names() {
  static const std::vector<std::string> names = {"standing", "walk_0_10", "pick_place_00"};
  return names;
}

pt::TrainingClip Clip(const std::string& name) {
  const auto& r = GetReference(name);
  pt::TrainingClip c;
  c.name = name;
  c.clip = r.clip;
  c.scene = r.scene;
  c.task = dart::tasks::LoadTask(r.task);
  return c;
}

dart::policy::MlpPolicy Actor(const pt::TrainingClip& c) {
  return dart::policy::MlpPolicy::Init(dart::policy::ObservationSet::kNoStateEstimation,
                                       {512, 256, 128}, dart::sim::Scene(c.scene).joints(), 1);
}

std::map<std::string, double>& OneThreadRate() {
  static std::map<std::string, double> rates;
  return rates;
}

void Speedup(benchmark::State& state, const std::string& key, int threads, double rate) {
  if (threads == 1) OneThreadRate()[key] = rate;
  if (threads > 1 && OneThreadRate().count(key)) {
    state.counters["speedup_vs_1"] = rate / OneThreadRate()[key];
  }
}

void BM_Ppo(benchmark::State& state) {
  const std::string& name = Names()[static_cast<size_t>(state.range(0))];
  const int threads = static_cast<int>(state.range(1));
  const pt::TrainingClip clip = Clip(name);
  pt::PpoOptions o;
  o.iterations = 4;
  o.critic_pretrain_iterations = 1;
  o.threads = threads;
  double steps = 0, wall = 0, physics = 0, network = 0, update = 0;
  for (auto _ : state) {
    dart::policy::MlpPolicy p = Actor(clip);
    const std::vector<pt::PpoIteration> rows = pt::TrainPpo(p, {clip}, o);
    for (const pt::PpoIteration& r : rows) {
      steps += o.envs * o.steps;
      wall += r.wall_s;
      physics += r.physics_s;
      network += r.network_s;
      update += r.update_s;
    }
  }
  state.SetLabel(name);
  state.counters["env_steps_per_s"] = steps / wall;
  state.counters["physics_share"] = physics / wall;
  state.counters["network_share"] = network / wall;
  state.counters["update_share"] = update / wall;
  Speedup(state, "ppo " + name, threads, steps / wall);
}

void BM_Dagger(benchmark::State& state) {
  const std::string& name = Names()[static_cast<size_t>(state.range(0))];
  const int threads = static_cast<int>(state.range(1));
  const pt::TrainingClip clip = Clip(name);
  pt::DaggerOptions o;
  o.rounds = 2;
  o.episodes = 16;
  o.max_episode_frames = 100;
  o.threads = threads;
  double samples = 0, wall = 0;
  for (auto _ : state) {
    dart::policy::MlpPolicy p = Actor(clip);
    const std::vector<pt::DaggerRound> rows = pt::TrainDagger(p, {clip}, o);
    samples += rows.back().samples;
    for (const pt::DaggerRound& r : rows) wall += r.wall_s;
  }
  state.SetLabel(name);
  state.counters["samples_per_s"] = samples / wall;
  Speedup(state, "dagger " + name, threads, samples / wall);
}

void Args(benchmark::internal::Benchmark* b) {
  for (int r = 0; r < static_cast<int>(Names().size()); ++r) {
    for (int threads : {1, 2}) b->Args({r, threads});
  }
}

BENCHMARK(BM_Ppo)->Apply(Args)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Dagger)->Apply(Args)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
