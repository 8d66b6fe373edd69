// What a rollout costs over the bare physics of the same motion, per reference and tracker, in
// one process and on one clock (bench_references.h has the references and the yardstick).
//
// BM_Track/<reference>/<tracker>: each iteration replays the bare physics of the rollout (the
// tracker's recorded commands, PD by hand + mj_step, from the same start state), then runs the
// rollout itself (tracking::RunRollout: Reset, the tracker, recording every frame, contact
// queries, fall checks); both are timed on the thread's CPU clock (and the wall clock, for
// comparison) in the same iteration, so load that comes and goes hits both sides alike.
// Trackers:
//   playback  PD to the reference (the joint table's gains; x10 kp on `standing`, so that it
//             stands through the second): the rollout engine's own overhead (target >= 0.9 in
//             steps/s, i.e. ratio <= 1.11)
//   wbc       the whole-body controller alone (filter: false) on the reference the evaluator's
//             wbc tracks, i.e. after the dynamics filter (filtered once, outside the timing):
//             the controller's cost (goal <= 2x bare physics)
//   wbc_eval  the tracker as `dart eval --tracker wbc` runs it (the defaults: the dynamics filter
//             in every Reset, then the controller)
//   policy    the `policy` tracker with BeyondMimic's actor size (160 -> 512, 256, 128 -> 29,
//             Eigen float): an untrained network whose last layer is zero, so it holds the
//             default pose (it falls early on moving references; the cost per simulated second
//             does not depend on the weights). Goal (issue 21): <= 1.3x bare physics
// Counters (per simulated second of the rollout): bare_ms and track_ms (CPU ms), ratio =
// track_ms / bare_ms, ratio_wall (the same on the wall clock), sim_s (simulated seconds per
// rollout: a rollout that falls stops early), to_end (1: tracked to the end) and drift_mm (how
// far the replay's pelvis ends from the rollout's: ~0 when the yardstick simulated the same
// motion). Every benchmark runs 5 repetitions and reports mean, median, stddev and cv; read the
// medians.
//
// BM_WorkerMemory/<tracker>/<reference>: allocated and resident memory held per rollout worker
// (scene + tracker after its Reset + one finished rollout), 8 held at once.
// BM_FilterDemo: the dynamics filter on the shared demo (items = frames).
//
//   build/release/benchmarks/rollout_bench
//   build/release/benchmarks/rollout_bench --benchmark_filter='BM_Track/walk'
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <malloc.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bench_references.h"
#include "dart/core/config.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/tracking/playback_tracker.h"
#include "dart/tracking/policy_tracker.h"
#include "dart/tracking/rollout.h"
#include "dart/tracking/wbc_tracker.h"

namespace {

using dart::bench::Reference;

// The tracker of a variant for a reference.
std::unique_ptr<dart::tracking::Tracker> MakeVariant(const std::string& variant,
                                                     const Reference& ref) {
  if (variant == "playback") {
    dart::tracking::PlaybackOptions o;
    if (ref.name == "standing") {
      o.kp_scale = 10.0;
    }
    return std::make_unique<dart::tracking::PlaybackTracker>(o);
  }
  if (variant == "wbc") {
    return std::make_unique<dart::tracking::WbcTracker>(
        dart::tracking::WbcTrackerOptions::FromConfig(
            dart::Config::Parse("filter: false\n", "<bench>")));
  }
  if (variant == "policy") {
    dart::policy::MlpPolicy p =
        dart::policy::MlpPolicy::Init(dart::policy::ObservationSet::kBeyondMimic, {512, 256, 128},
                                      dart::sim::Scene(ref.scene).joints(), 1);
    p.layers().back().weight.setZero();
    p.layers().back().bias.setZero();
    return std::make_unique<dart::tracking::PolicyTracker>(std::move(p));
  }
  return dart::tracking::MakeTracker("wbc");  // wbc_eval: the evaluator's defaults
}

// The reference the evaluator's wbc tracks (its dynamics filter's output), made once.
const dart::motion::Clip& FilteredClip(const Reference& ref) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<dart::motion::Clip>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[ref.name];
  if (!slot) {
    dart::sim::Scene scene(ref.scene);
    scene.SetState(ref.clip, 0);
    dart::tracking::WbcTracker tracker;
    tracker.Reset(ref.clip, 0, scene);
    slot = std::make_unique<dart::motion::Clip>(tracker.tracked_reference());
  }
  return *slot;
}

// The named reference, or nullptr with the benchmark skipped (e.g. the shared data missing).
const Reference* ReferenceOrSkip(benchmark::State& state, const std::string& name) {
  try {
    return &dart::bench::GetReference(name);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void BM_Track(benchmark::State& state, const std::string& ref_name, const std::string& variant) {
  const Reference* ref = ReferenceOrSkip(state, ref_name);
  if (ref == nullptr) {
    return;
  }
  const dart::motion::Clip& clip = variant == "wbc" ? FilteredClip(*ref) : ref->clip;
  dart::sim::Scene scene(ref->scene);
  const std::unique_ptr<dart::tracking::Tracker> tracker = MakeVariant(variant, *ref);

  // One recorded rollout (also the warm-up): the commands the bare replay sends.
  dart::bench::RecordingTracker recorder(*tracker);
  const dart::tracking::RolloutResult recorded = dart::tracking::RunRollout(scene, recorder, clip);
  const double sim_s = recorded.tracked_duration;
  if (recorded.frames < 2) {
    state.SkipWithError(
        fmt::format("the rollout ended at its first step: {}", recorded.reason).c_str());
    return;
  }

  double bare_cpu = 0, bare_wall = 0, track_cpu = 0, track_wall = 0, drift = 0;
  DART_CALLGRIND_START();
  for (auto _ : state) {
    const double c0 = dart::bench::ThreadSeconds(), w0 = dart::bench::WallSeconds();
    dart::bench::BareReplay(scene, recorder.start(), recorder.start_frame(), recorder.commands());
    const double c1 = dart::bench::ThreadSeconds(), w1 = dart::bench::WallSeconds();
    const int pelvis = scene.ids().root_qpos;
    const Eigen::Vector3d replay_end(scene.data()->qpos[pelvis], scene.data()->qpos[pelvis + 1],
                                     scene.data()->qpos[pelvis + 2]);
    const dart::tracking::RolloutResult r = dart::tracking::RunRollout(scene, *tracker, clip);
    const double c2 = dart::bench::ThreadSeconds(), w2 = dart::bench::WallSeconds();
    if (r.frames != recorded.frames) {
      state.SkipWithError("the rollout is not deterministic (frame counts differ)");
      break;
    }
    drift = std::max(drift, (replay_end - r.rollout.root_pos.row(r.frames - 1).transpose()).norm());
    bare_cpu += c1 - c0;
    bare_wall += w1 - w0;
    track_cpu += c2 - c1;
    track_wall += w2 - w1;
  }
  DART_CALLGRIND_STOP();
  const double n = static_cast<double>(state.iterations());
  state.counters["sim_s"] = sim_s;
  state.counters["to_end"] = recorded.completed ? 1.0 : 0.0;
  state.counters["bare_ms"] = 1e3 * bare_cpu / n / sim_s;
  state.counters["track_ms"] = 1e3 * track_cpu / n / sim_s;
  state.counters["ratio"] = track_cpu / bare_cpu;
  state.counters["ratio_wall"] = track_wall / bare_wall;
  state.counters["drift_mm"] = 1e3 * drift;
}

// The dynamics filter on the shared demo (325 frames, 6.5 s): items = reference frames.
void BM_FilterDemo(benchmark::State& state) {
  const Reference* ref = ReferenceOrSkip(state, "demo");
  if (ref == nullptr) {
    return;
  }
  const dart::motion::Clip& demo = ref->clip;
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

// Resident memory of this process (bytes), from /proc/self/statm.
double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// Bytes in live allocations (every malloc arena plus mmapped chunks), touched or not.
double HeapBytes() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks) + static_cast<double>(mi.hblkhd);
}

struct Worker {
  std::unique_ptr<dart::sim::Scene> scene;
  std::unique_ptr<dart::tracking::Tracker> tracker;
  dart::tracking::RolloutResult result;
};

// Memory per rollout worker: what one more scene + tracker (after its Reset, with what it keeps
// for the reference: the filtered clip, the per-frame references, the step log) + a finished
// rollout (its recorded clip) adds, averaged over 8 workers held at once. `alloc_MB`: bytes in
// live allocations (malloc's count; it includes the parts of MuJoCo's mjData arenas never
// touched), `scene_alloc_MB` the scenes' share (created first); `rss_MB`: the resident set's
// growth, measured after malloc_trim (pages actually in use).
void BM_WorkerMemory(benchmark::State& state, const std::string& ref_name,
                     const std::string& variant) {
  const Reference* found = ReferenceOrSkip(state, ref_name);
  if (found == nullptr) {
    return;
  }
  const Reference& ref = *found;
  constexpr int kWorkers = 8;
  auto make = [&](Worker& w) {
    w.tracker = MakeVariant(variant, ref);
    w.result = dart::tracking::RunRollout(*w.scene, *w.tracker, ref.clip);
  };
  {
    // Warm-up: one worker made and dropped, so one-time statics (the robot model, the filter's
    // options, MuJoCo's plugin tables) are not counted as per-worker memory.
    Worker w;
    w.scene = std::make_unique<dart::sim::Scene>(ref.scene);
    make(w);
  }
  double heap = 0, scene_heap = 0, rss = 0;
  for (auto _ : state) {
    malloc_trim(0);  // free pages go back first: RSS then counts pages in use
    const double heap0 = HeapBytes(), rss0 = ResidentBytes();
    std::vector<Worker> workers(kWorkers);
    for (Worker& w : workers) {
      w.scene = std::make_unique<dart::sim::Scene>(ref.scene);
    }
    const double heap1 = HeapBytes();
    for (Worker& w : workers) {
      make(w);
    }
    benchmark::DoNotOptimize(workers.data());
    heap = (HeapBytes() - heap0) / kWorkers;
    scene_heap = (heap1 - heap0) / kWorkers;
    malloc_trim(0);  // the filter's and the rollout's temporaries are freed by now
    rss = (ResidentBytes() - rss0) / kWorkers;
  }
  state.counters["alloc_MB"] = heap / 1e6;
  state.counters["scene_alloc_MB"] = scene_heap / 1e6;
  state.counters["rss_MB"] = rss / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string& ref : dart::bench::ReferenceNames()) {
    for (const char* variant : {"playback", "wbc", "wbc_eval", "policy"}) {
      benchmark::RegisterBenchmark(fmt::format("BM_Track/{}/{}", ref, variant).c_str(), BM_Track,
                                   ref, std::string(variant))
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const auto& [ref, variant] : std::vector<std::pair<std::string, std::string>>{
           {"standing", "playback"}, {"standing", "wbc_eval"}, {"demo", "wbc_eval"}}) {
    benchmark::RegisterBenchmark(fmt::format("BM_WorkerMemory/{}/{}", variant, ref).c_str(),
                                 BM_WorkerMemory, ref, variant)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(1);
  }
  benchmark::RegisterBenchmark("BM_FilterDemo", BM_FilterDemo)->Unit(benchmark::kMillisecond);

  return dart::bench::RunBenchmarks(argc, argv);
}
