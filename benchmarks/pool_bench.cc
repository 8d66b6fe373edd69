// The evaluator pool of the loop on the same jobs, in one run (docs/benchmarks.md): the kinematic
// seeds of configs/pipeline/default.yaml (pick-and-place, the wbc tracker; each seed `copies`
// times under its own job id) dispatched by a DispatcherNode to evaluator services of one worker
// thread each, with the real archive service acknowledging every result, the three ways in turn
// inside each iteration:
//   embedded  the evaluator in this process, on the dispatcher's and the archive's participant
//             (as `dart run` runs it);
//   1 process one `dart serve evaluator --workers 1` process (the DDS between processes);
//   2 proc    two of them.
// Counters: `rs_*` rollout seconds per wall second (simulated seconds tracked over the wall time
// from the first job's submission to the last job's retirement), `ratio_1p` = 1 process /
// embedded (goal >= 0.95), `ratio_2p` = 2 processes / 1 process (goal >= 1.8, 0.9 x 2). All on
// the wall clock: the work runs in other processes. Start-up (until the workers are live and
// their job readers matched) is not timed.
// BM_GeneratorService: the generator service's candidates per second for one goal batch of
// `candidates` goals (the seeds' goals in turn), from the GoalBatch to the last EvalJob on
// dart/eval/candidates, with default.yaml's network and max_frames (the checkpoint: below); on
// every core (libtorch). `frames`: mean frames per candidate.
//
//   build/release/benchmarks/pool_bench   (3 repetitions unless --benchmark_repetitions=N)
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench_clock.h"
#include "dart/core/child_process.h"
#include "dart/core/error.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/service_runner.h"
#include "dart/dds/topics.h"
#include "dart/dispatch/dispatcher_node.h"
#include "dart/generator/generator.h"
#include "dart/generator_service/generator_service.h"
#include "dart/motion/clip_io.h"
#include "dart/orchestrator/pipeline_options.h"
#include "dart/orchestrator/pipeline_services.h"
#include "dart/orchestrator/seed_jobs.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/model_message.h"

namespace {

namespace fs = std::filesystem;
namespace orch = dart::orchestrator;
using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kConfig = std::string(DART_SOURCE_DIR) + "/configs/pipeline/default.yaml";

// What every benchmark starts from: the configuration (one worker per evaluator, this process's
// own domain), its seed jobs, a scratch folder.
struct Inputs {
  fs::path dir;
  std::vector<std::string> overrides;
  orch::PipelineOptions options;
  std::vector<dart::msg::EvalJob> seeds;
};

const Inputs& GetInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    in.dir = fs::temp_directory_path() / fmt::format("dart_pool_bench_{}", getpid());
    fs::create_directories(in.dir);
    const int domain = static_cast<int>(getpid() % 100) + 130;
    in.overrides = {"run.dir=" + in.dir.string(), "run.name=pool",
                    "dds.domain=" + std::to_string(domain), "eval.workers=1"};
    // The children read the domain from the overrides; $DART_DOMAIN would override both.
    unsetenv("DART_DOMAIN");
    in.options = orch::PipelineOptions::Load(kConfig, in.overrides);
    in.seeds = orch::LoadSeeds(in.options, 0).kinematic;
    return in;
  }();
  return inputs;
}

struct PoolRun {
  double wall_s = 0, rollout_s = 0;
  int results = 0, errors = 0;
};

// The jobs on `evaluators` evaluator services, embedded or each its own process.
PoolRun RunPool(const Inputs& in, int copies, int evaluators, bool processes,
                const std::string& label) {
  orch::PipelineOptions o = in.options;
  o.run_dir = in.dir / label;
  fs::create_directories(o.run_dir);
  dart::dds::ServiceRunner runner(
      {.domain_id = o.domain, .profile = o.profile, .name = "pool_bench " + label});
  runner.Add(orch::MakePipelineService(o, "archive"));
  for (int i = 0; i < evaluators && !processes; ++i) {
    runner.Add(orch::MakePipelineService(o, "evaluator", i));
  }
  runner.Start();
  std::vector<dart::ChildProcess> children;
  for (int i = 0; i < evaluators && processes; ++i) {
    std::vector<std::string> argv = {DART_BIN, "serve", "evaluator", "--config", kConfig};
    for (const std::string& v : in.overrides) {
      argv.push_back("--set");
      argv.push_back(v);
    }
    argv.push_back("--index");
    argv.push_back(std::to_string(i));
    children.emplace_back(argv, o.run_dir / fmt::format("evaluator-{}.log", i));
  }
  std::mutex mutex;
  std::map<std::string, double> tracked;  // the first result of each job
  int errors = 0;
  dart::dispatch::DispatcherNode::Callbacks callbacks;
  callbacks.on_result = [&](const dart::msg::EvalResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!tracked.emplace(r.job_id().to_string(), r.tracked_duration_s()).second) return;
    errors += !r.error().empty();
  };
  PoolRun run;
  {
    dart::dispatch::DispatcherNode node(runner.participant(),
                                        {.dispatch = o.dispatch, .owner_id = "pool_bench/" + label},
                                        callbacks);
    // Live (their status says active) and their job readers discovered: a job written to a
    // worker whose reader this participant has not matched yet is lost to it until the
    // dispatcher's deadline reassigns it (minutes), which is not what is measured here.
    dart::dds::Publisher<dart::msg::EvalJobPubSubType> probe(
        runner.participant(), dart::dds::topics::kEvalJobs, dart::dds::TopicClass::kWork);
    if (!node.WaitForWorkers(evaluators, seconds(120)) ||
        !probe.WaitForReaders(evaluators, milliseconds(60000))) {
      dart::Fail("pool_bench {}: {} evaluators not live within 120 s", label, evaluators);
    }
    const double start = dart::bench::WallSeconds();
    for (int c = 0; c < copies; ++c) {
      for (dart::msg::EvalJob job : in.seeds) {
        job.job_id(fmt::format("{}#{}", job.job_id(), c));
        node.Submit(std::move(job));
      }
    }
    if (!node.WaitUntilDone(std::chrono::minutes(30))) {
      dart::Fail("pool_bench {}: the jobs were not done within 30 minutes", label);
    }
    run.wall_s = dart::bench::WallSeconds() - start;
  }
  for (dart::ChildProcess& child : children) child.Terminate(seconds(15));
  runner.Stop();
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [id, s] : tracked) run.rollout_s += s;
  run.results = static_cast<int>(tracked.size());
  run.errors = errors;
  return run;
}

void BM_Pool(benchmark::State& state) {
  const Inputs& in = GetInputs();
  const int copies = static_cast<int>(state.range(0));
  static int round = 0;  // over repetitions: each run its own folder and archive
  double rs_e = 0, rs_1 = 0, rs_2 = 0, wall_e = 0, wall_1 = 0, wall_2 = 0, sim_s = 0, errors = 0;
  for (auto _ : state) {
    const PoolRun e = RunPool(in, copies, 1, false, fmt::format("embedded_{}", round));
    const PoolRun p1 = RunPool(in, copies, 1, true, fmt::format("proc1_{}", round));
    const PoolRun p2 = RunPool(in, copies, 2, true, fmt::format("proc2_{}", round));
    ++round;
    rs_e = e.rollout_s / e.wall_s;
    rs_1 = p1.rollout_s / p1.wall_s;
    rs_2 = p2.rollout_s / p2.wall_s;
    wall_e = e.wall_s;
    wall_1 = p1.wall_s;
    wall_2 = p2.wall_s;
    sim_s = e.rollout_s;
    errors = e.errors + p1.errors + p2.errors;
    const int jobs = copies * static_cast<int>(in.seeds.size());
    if (e.results != jobs || p1.results != jobs || p2.results != jobs) {
      state.SkipWithError(
          fmt::format("results {} / {} / {} of {} jobs", e.results, p1.results, p2.results, jobs)
              .c_str());
      return;
    }
  }
  state.counters["jobs"] = static_cast<double>(copies * static_cast<int>(in.seeds.size()));
  state.counters["sim_s"] = sim_s;
  state.counters["errors"] = errors;
  state.counters["rs_embedded"] = rs_e;
  state.counters["rs_1proc"] = rs_1;
  state.counters["rs_2proc"] = rs_2;
  state.counters["wall_embedded_s"] = wall_e;
  state.counters["wall_1proc_s"] = wall_1;
  state.counters["wall_2proc_s"] = wall_2;
  state.counters["ratio_1p"] = rs_1 / rs_e;
  state.counters["ratio_2p"] = rs_2 / rs_1;
}
BENCHMARK(BM_Pool)->Arg(3)->Arg(8)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The generator checkpoint the service loads: $DART_POOL_BENCH_GENERATOR (e.g. a run's
// checkpoints/generator_v1.pt, its pretraining), else the configuration's network trained here
// on the seed clips for kTrainSteps steps (sampling costs the same per segment; a less trained
// model reaches its goals later, so its candidates run longer).
constexpr int kTrainSteps = 50;

fs::path GeneratorCheckpoint(const Inputs& in) {
  static const fs::path file = [&] {
    if (const char* given = std::getenv("DART_POOL_BENCH_GENERATOR")) return fs::path(given);
    const std::unique_ptr<dart::tasks::Task> task = dart::tasks::LoadTask(in.options.task);
    std::vector<dart::motion::Clip> clips;
    for (const auto& job : in.seeds) clips.push_back(dart::wire::FromMessage(job.clip(), "seed"));
    dart::generator::GeneratorOptions o = in.options.generator;
    o.train.steps = kTrainSteps;
    const dart::robot::RobotModel robot = dart::robot::RobotModel::Load();
    dart::generator::Generator gen(
        o, dart::motion::FrameFeatures::FromJointTable(robot.joints(), task->has_box()), *task);
    gen.Train(clips, *task);
    const fs::path f = in.dir / "generator.pt";
    gen.Save(f);
    return f;
  }();
  return file;
}

void BM_GeneratorService(benchmark::State& state) {
  const Inputs& in = GetInputs();
  const int count = static_cast<int>(state.range(0));
  const fs::path checkpoint = GeneratorCheckpoint(in);
  orch::PipelineOptions o = in.options;
  o.run_dir = in.dir / "generator";
  dart::dds::ServiceRunner runner(
      {.domain_id = o.domain, .profile = o.profile, .name = "pool_bench generator"});
  auto* service = dynamic_cast<dart::generator_service::GeneratorService*>(
      &runner.Add(orch::MakePipelineService(o, "generator")));
  runner.Start();
  auto participant = runner.participant();
  std::mutex mutex;
  std::condition_variable cv;
  int candidates = 0, empty = 0;
  double frames = 0;
  dart::dds::Subscriber<dart::msg::EvalJobPubSubType>::Callbacks cb;
  cb.on_sample = [&](const dart::msg::EvalJob& job, const dart::dds::fdds::SampleInfo&) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++candidates;
      empty += job.clip().num_frames() == 0;
      frames += job.clip().num_frames();
    }
    cv.notify_all();
  };
  dart::dds::Subscriber<dart::msg::EvalJobPubSubType> jobs(
      participant, dart::dds::topics::kCandidates, dart::dds::TopicClass::kWork, cb);
  dart::dds::Publisher<dart::msg::ModelUpdatePubSubType> models(
      participant, dart::dds::topics::kModels, dart::dds::TopicClass::kModels);
  dart::dds::Publisher<dart::msg::GoalBatchPubSubType> goals(participant, dart::dds::topics::kGoals,
                                                             dart::dds::TopicClass::kGoals);
  dart::msg::ModelUpdate update;
  update.kind(dart::msg::ModelKind::MODEL_GENERATOR);
  update.version(1);
  update.format("dart-generator");
  update.run_name(o.run_name);
  dart::wire::SetModelBytes(checkpoint, update);
  models.Write(update);
  const auto loaded_by = std::chrono::steady_clock::now() + seconds(60);
  while (service->model_version() < 1 && std::chrono::steady_clock::now() < loaded_by) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  if (service->model_version() < 1) {
    state.SkipWithError("the generator service did not load the model within 60 s");
    return;
  }
  int round = 0;
  for (auto _ : state) {
    dart::msg::GoalBatch batch;
    batch.batch_id(static_cast<uint64_t>(round + 1));
    batch.run_name(o.run_name);
    batch.task(o.task);
    batch.job_prefix(fmt::format("{}/bench/r{}", o.run_name, round++));
    batch.generator_version(1);
    for (int i = 0; i < count; ++i) {
      dart::msg::Goal g;
      g.goal(in.seeds[static_cast<size_t>(i) % in.seeds.size()].goal());
      g.bin_id(-1);
      g.zone(dart::msg::GoalZone::ZONE_EXPLORE);
      batch.goals().push_back(g);
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      candidates = 0;
      empty = 0;
      frames = 0;
    }
    goals.Write(batch);
    std::unique_lock<std::mutex> lock(mutex);
    if (!cv.wait_for(lock, std::chrono::minutes(20), [&] { return candidates >= count; })) {
      state.SkipWithError("not every candidate within 20 minutes");
      return;
    }
  }
  state.counters["candidates_per_s"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["empty"] = empty;
  state.counters["frames"] = frames / count;  // per candidate
  state.counters["max_frames"] = o.generator.sample.max_frames;
  state.counters["batch"] = o.generator_batch;
  runner.Stop();
}
BENCHMARK(BM_GeneratorService)->Arg(8)->Arg(64)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  // 3 repetitions unless the command line says otherwise (later flags win).
  std::string reps = "--benchmark_repetitions=3";
  std::vector<char*> args = {argv[0], reps.data()};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  const int code = dart::bench::RunBenchmarks(static_cast<int>(args.size()), args.data());
  std::error_code ec;
  fs::remove_all(fs::temp_directory_path() / fmt::format("dart_pool_bench_{}", getpid()), ec);
  return code;
}
